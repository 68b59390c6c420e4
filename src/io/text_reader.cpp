#include "text_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

namespace tandem::io::detail {

namespace {

constexpr std::size_t kBlockBytes = 1 << 18;
constexpr std::size_t kMinBlockBytes = 1 << 12;
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

}  // namespace

Result<LineReader> LineReader::open(const std::string& path) {
  std::error_code dir_ec;
  if (std::filesystem::is_directory(path, dir_ec)) return fileError(path, 0, "is a directory, expected a text file");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return fileError(path, 0, std::string("cannot open (") + std::strerror(errno) + ")");
  LineReader reader;
  reader.path_ = path;
  reader.file_.reset(file);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  reader.size_bytes_ = ec ? 0 : static_cast<std::size_t>(size);
  // A small file gets a block of its size, not 256 KiB to zero (refill() grows it if needed).
  reader.buffer_.resize(ec || size >= kBlockBytes ? kBlockBytes
                                                  : std::max(kMinBlockBytes, static_cast<std::size_t>(size) + 1));
  return reader;
}

bool LineReader::refill() {
  if (eof_) return false;
  // Keep the unconsumed tail (a partial line), grow if a line fills the block.
  std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
  buffer_offset_ += begin_;
  end_ -= begin_;
  begin_ = 0;
  if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
  const std::size_t n = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
  if (n == 0) {
    eof_ = true;
    read_failed_ = std::ferror(file_.get()) != 0;
    return false;
  }
  end_ += n;
  if (at_file_start_) {
    // A UTF-8 byte-order mark is not part of the first field.
    if (end_ >= kUtf8Bom.size() && std::string_view(buffer_.data(), kUtf8Bom.size()) == kUtf8Bom) {
      begin_ = kUtf8Bom.size();
    }
    // Classic Mac line ends (CR only): a first block with a CR and no LF.
    terminator_ = std::memchr(buffer_.data(), '\n', end_) == nullptr && std::memchr(buffer_.data(), '\r', end_) != nullptr
                      ? '\r'
                      : '\n';
    at_file_start_ = false;
  }
  return true;
}

bool LineReader::next(std::string_view& line) {
  while (true) {
    const char* data = buffer_.data();
    const void* newline = std::memchr(data + begin_, terminator_, end_ - begin_);
    if (newline != nullptr || (eof_ && begin_ < end_)) {
      const std::size_t stop =
          newline != nullptr ? static_cast<std::size_t>(static_cast<const char*>(newline) - data) : end_;
      line = std::string_view(data + begin_, stop - begin_);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      line_start_ = begin_;
      begin_ = newline != nullptr ? stop + 1 : end_;
      can_unread_ = true;
      ++line_number_;
      return true;
    }
    if (!refill()) {
      if (begin_ < end_) continue;  // the last line has no newline
      can_unread_ = false;
      return false;
    }
  }
}

void LineReader::unread() {
  TANDEM_ASSERT(can_unread_, "LineReader::unread twice or before next");
  begin_ = line_start_;
  can_unread_ = false;
  --line_number_;
}

bool LineReader::seek(std::size_t offset, long lines_before) {
  if (std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) != 0) return false;
  begin_ = end_ = line_start_ = 0;
  buffer_offset_ = offset;
  can_unread_ = false;
  at_file_start_ = false;
  eof_ = false;
  read_failed_ = false;
  line_number_ = lines_before;
  return true;
}

void LineReader::rewind() {
  std::rewind(file_.get());
  begin_ = end_ = line_start_ = buffer_offset_ = 0;
  can_unread_ = false;
  at_file_start_ = true;
  eof_ = false;
  read_failed_ = false;
  line_number_ = 0;
}

namespace {

// Byte classes for the splitter: one table load per byte instead of six comparisons.
enum CharClass : unsigned char { kOther = 0, kSpace = 1, kComma = 2 };
struct CharClasses {
  unsigned char of[256] = {};
  constexpr CharClasses() {
    for (const char c : {' ', '\t', '\r', '\v', '\f'}) of[static_cast<unsigned char>(c)] = kSpace;
    of[static_cast<unsigned char>(',')] = kComma;
  }
};
constexpr CharClasses kClasses;

inline unsigned char classOf(char c) { return kClasses.of[static_cast<unsigned char>(c)]; }
inline bool isSpace(char c) { return classOf(c) == kSpace; }

}  // namespace

bool isBlank(std::string_view line) {
  for (char c : line) {
    if (!isSpace(c)) return false;
  }
  return true;
}

bool isComment(std::string_view line) {
  for (char c : line) {
    if (isSpace(c)) continue;
    return c == '#' || c == '%';
  }
  return false;
}

void splitFields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  enum class State { kStart, kAfterField, kAfterComma };
  State state = State::kStart;
  const char* p = line.data();
  const char* const end = p + line.size();
  while (true) {
    while (p < end && isSpace(*p)) ++p;
    if (p == end) {
      if (state == State::kAfterComma) fields.emplace_back();  // trailing empty field
      return;
    }
    if (*p == ',') {
      if (state != State::kAfterField) fields.emplace_back();  // ",," or a leading comma
      state = State::kAfterComma;
      ++p;
      continue;
    }
    const char* start = p;
    while (p < end && classOf(*p) == kOther) ++p;
    fields.emplace_back(start, static_cast<std::size_t>(p - start));
    state = State::kAfterField;
  }
}

std::optional<double> parseDouble(std::string_view field) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec == std::errc::result_out_of_range) {
    // Denormal underflow is a value (zero-ish), overflow is not.
    const std::optional<double> strtod_value = [&]() -> std::optional<double> {
      const std::string copy(field);
      char* stop = nullptr;
      const double v = std::strtod(copy.c_str(), &stop);
      if (stop != copy.c_str() + copy.size()) return std::nullopt;
      return v;
    }();
    return strtod_value;
  }
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parseTimeNs(std::string_view field) {
  // Exact decimal path: [sign] digits [. digits]; exponents fall back to double.
  std::string_view text = field;
  bool negative = false;
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) {
    negative = text.front() == '-';
    text.remove_prefix(1);
  }
  std::int64_t whole = 0;
  std::int64_t frac_ns = 0;
  std::size_t i = 0;
  std::size_t int_digits = 0;
  bool exact = true;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++int_digits) {
    if (int_digits >= 10) return std::nullopt;  // beyond ~3e9 s: not a time we handle
    whole = whole * 10 + (text[i] - '0');
  }
  if (whole > 9000000000) return std::nullopt;  // the limit of the double path below: ns fit in 64 bits
  std::size_t frac_digits = 0;
  if (i < text.size() && text[i] == '.') {
    ++i;
    std::int64_t scale = 100000000;  // the first fractional digit is 1e8 ns
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++frac_digits) {
      if (frac_digits < 9) {
        frac_ns += (text[i] - '0') * scale;
        scale /= 10;
      } else if (frac_digits == 9 && text[i] >= '5') {
        ++frac_ns;  // round half up on the tenth digit
      }
    }
  }
  if (i != text.size() || int_digits + frac_digits == 0) exact = false;
  if (exact) {
    const std::int64_t ns = whole * kNanosecondsPerSecond + frac_ns;
    return negative ? -ns : ns;
  }
  const std::optional<double> seconds = parseDouble(field);
  if (!seconds || !std::isfinite(*seconds) || std::fabs(*seconds) > 9.0e9) return std::nullopt;
  return std::llround(*seconds * 1e9);
}

bool parseTimeAndFiniteNumbers(std::string_view line, std::size_t count, std::int64_t& t_ns, double* values) {
  const char* p = line.data();
  const char* const end = p + line.size();
  while (p < end && isSpace(*p)) ++p;
  const char* const time_start = p;
  while (p < end && classOf(*p) == kOther) ++p;
  if (p == time_start) return false;  // blank, or a leading comma
  const std::optional<std::int64_t> t = parseTimeNs(std::string_view(time_start, static_cast<std::size_t>(p - time_start)));
  if (!t) return false;
  for (std::size_t k = 0; k < count; ++k) {
    if (p == end || !isSpace(*p)) return false;  // a comma, or too few fields
    while (p < end && isSpace(*p)) ++p;
    // from_chars stops where parseDouble's field would end only if a separator or the end follows.
    const auto [stop, ec] = std::from_chars(p, end, values[k]);
    if (ec != std::errc() || stop == p || (stop < end && classOf(*stop) != kSpace) || !std::isfinite(values[k])) {
      return false;
    }
    p = stop;
  }
  while (p < end && isSpace(*p)) ++p;
  t_ns = *t;
  return p == end;
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7F) {
      out.push_back(c);
    } else {  // control and non-ASCII bytes are shown, never echoed raw to a terminal
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", byte);
      out += hex;
    }
  }
  return out;
}

std::string quoted(std::string_view field) {
  if (field.empty()) return "an empty field";
  constexpr std::size_t kMax = 40;
  if (field.size() > kMax) return "'" + printable(field.substr(0, kMax)) + "...'";
  return "'" + printable(field) + "'";
}

std::optional<std::string> parseFiniteColumns(const std::vector<std::string_view>& fields,
                                              std::size_t first, std::size_t count,
                                              const char* const* names, double* out) {
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t column = first + k;
    const std::optional<double> value = parseDouble(fields[column]);
    if (!value || !std::isfinite(*value)) {
      std::string what = "expected a finite number in column " + std::to_string(column + 1);
      if (names != nullptr) what += std::string(" (") + names[k] + ")";
      return what + ", found " + quoted(fields[column]);
    }
    out[k] = *value;
  }
  return std::nullopt;
}

std::optional<std::string> checkPositive(const double* values, std::size_t first_column,
                                         std::size_t count, const char* const* names,
                                         const char* what) {
  for (std::size_t k = 0; k < count; ++k) {
    if (values[k] > 0.0) continue;
    char number[32];
    std::snprintf(number, sizeof(number), "%g", values[k]);
    std::string message = std::string("expected a positive ") + what + " in column " +
                          std::to_string(first_column + k);
    if (names != nullptr) message += std::string(" (") + names[k] + ")";
    return message + ", found " + number;
  }
  return std::nullopt;
}

std::string formatSeconds(Timestamp t) {
  const std::int64_t ns = t.ns();
  const std::int64_t abs_ns = ns < 0 ? -ns : ns;
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%s%lld.%09lld", ns < 0 ? "-" : "",
                static_cast<long long>(abs_ns / kNanosecondsPerSecond),
                static_cast<long long>(abs_ns % kNanosecondsPerSecond));
  std::string text(buffer);
  // Trim trailing zeros but keep three decimals ("243261.854").
  const std::size_t dot = text.find('.');
  std::size_t keep = text.size();
  while (keep > dot + 4 && text[keep - 1] == '0') --keep;
  text.resize(keep);
  return text;
}

TimeSequenceChecker::TimeSequenceChecker(const LineReader& reader, double nominal_rate_hz,
                                         ReadReport& report)
    : reader_(reader),
      report_(report),
      gap_threshold_ns_(nominal_rate_hz > 0.0 ? std::llround(1.5e9 / nominal_rate_hz)
                                              : std::numeric_limits<std::int64_t>::max()),
      nominal_period_s_(nominal_rate_hz > 0.0 ? 1.0 / nominal_rate_hz : 0.0) {}

std::optional<Error> TimeSequenceChecker::check(Timestamp t) {
  if (last_) {
    if (t <= *last_) {
      const char* kind = t == *last_ ? "a duplicate time" : "a time going backwards";
      return reader_.error("expected the time to increase after " + formatSeconds(*last_) +
                           " s (line " + std::to_string(last_line_) + "), found " + kind + " " +
                           formatSeconds(t) + " s");
    }
    const std::int64_t interval_ns = t.ns() - last_->ns();
    if (interval_ns > gap_threshold_ns_) {
      ++report_.gaps;
      if (report_.gaps <= kMaxGapNotes) {
        char buffer[160];
        std::snprintf(buffer, sizeof(buffer), ": gap of %.6g s before this sample (nominal %.6g s)",
                      static_cast<double>(interval_ns) * 1e-9, nominal_period_s_);
        report_.notes.push_back(reader_.where() + buffer);
      }
    }
  }
  last_ = t;
  last_line_ = reader_.lineNumber();
  return std::nullopt;
}

void TimeSequenceChecker::finish() {
  if (report_.gaps > kMaxGapNotes) {
    report_.notes.push_back(reader_.path() + ": " + std::to_string(report_.gaps - kMaxGapNotes) +
                            " more gaps not listed (" + std::to_string(report_.gaps) + " in total)");
  }
}

}  // namespace tandem::io::detail
