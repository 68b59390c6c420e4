#include "tandem/io/text_writer.h"

#include <pthread.h>
#include <unistd.h>

#include <csignal>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>

#include "pending_files_registry.h"

namespace tandem::io::detail {

Result<AtomicTextFile> AtomicTextFile::open(const std::string& path) {
  AtomicTextFile out;
  out.path_ = path;
  // The termination signals wait while the temporary is created and recorded: a handler that runs
  // in between would miss it (a left-over temporary).
  sigset_t termination, previous;
  sigemptyset(&termination);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&termination, s);
  pthread_sigmask(SIG_BLOCK, &termination, &previous);
  // "x": created exclusively (C11 / glibc), so no existing file is ever replaced by the temporary.
  int open_errno = 0;
  for (int k = 0; k < 100 && out.file_ == nullptr; ++k) {
    out.tmp_path_ = k == 0 ? path + ".tmp" : path + "." + std::to_string(::getpid()) + "-" + std::to_string(k) + ".tmp";
    out.file_ = std::fopen(out.tmp_path_.c_str(), "wbx");
    open_errno = errno;
    if (out.file_ == nullptr && open_errno != EEXIST) break;
  }
  if (out.file_ != nullptr) out.pending_slot_ = registerPendingTemporary(out.tmp_path_);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (out.file_ == nullptr) {
    return fileError(path, 0, std::string("cannot open for writing (") + std::strerror(open_errno) + ")");
  }
  out.buffer_.reset(new char[kCapacity]);  // not zeroed: every byte is written before it is read
  return out;
}

AtomicTextFile::AtomicTextFile(AtomicTextFile&& other) noexcept
    : path_(std::move(other.path_)),
      tmp_path_(std::move(other.tmp_path_)),
      file_(std::exchange(other.file_, nullptr)),
      buffer_(std::move(other.buffer_)),
      size_(std::exchange(other.size_, 0)),
      failed_(other.failed_),
      pending_slot_(std::exchange(other.pending_slot_, -1)) {}

AtomicTextFile& AtomicTextFile::operator=(AtomicTextFile&& other) noexcept {
  if (this != &other) {
    discard();
    path_ = std::move(other.path_);
    tmp_path_ = std::move(other.tmp_path_);
    file_ = std::exchange(other.file_, nullptr);
    buffer_ = std::move(other.buffer_);
    size_ = std::exchange(other.size_, 0);
    failed_ = other.failed_;
    pending_slot_ = std::exchange(other.pending_slot_, -1);
  }
  return *this;
}

AtomicTextFile::~AtomicTextFile() { discard(); }

void AtomicTextFile::discard() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  file_ = nullptr;
  std::remove(tmp_path_.c_str());
  releasePendingTemporary(std::exchange(pending_slot_, -1));
}

void AtomicTextFile::flush() {
  if (size_ == 0) return;
  if (file_ == nullptr || std::fwrite(buffer_.get(), 1, size_, file_) != size_) failed_ = true;
  size_ = 0;
}

void AtomicTextFile::append(std::string_view text) {
  if (text.size() > kCapacity - size_) flush();
  if (text.size() > kCapacity) {  // a block of its own
    if (file_ == nullptr || std::fwrite(text.data(), 1, text.size(), file_) != text.size()) failed_ = true;
    return;
  }
  std::memcpy(buffer_.get() + size_, text.data(), text.size());
  size_ += text.size();
  if (size_ >= kFlushBytes) flush();
}

void AtomicTextFile::appendExact(double value) {
  constexpr std::size_t kMax = 32;  // the shortest round-trip text of a double is at most 24 characters
  reserve(kMax);
  char* out = buffer_.get() + size_;
  size_ += static_cast<std::size_t>(std::to_chars(out, out + kMax, value).ptr - out);
}

namespace {

// Two digits per division (the classic 00..99 table).
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

template <typename Digits>
constexpr Digits pow100(std::size_t n) {
  Digits p = 1;
  for (std::size_t i = 0; i < n; ++i) p *= 100;
  return p;
}

// The last 2 * sizeof...(I) digits of `fraction` before `end`, each pair from the fraction itself
// (fraction / 100^i % 100, constant divisors): no chain of divisions, the pairs computed side by side.
template <typename Digits, std::size_t... I>
void writeFractionPairs([[maybe_unused]] Digits fraction, [[maybe_unused]] char* end, std::index_sequence<I...>) {
  (std::memcpy(end - 2 * (I + 1), kDigitPairs + 2 * (fraction / pow100<Digits>(I) % 100), 2), ...);
}

// Writes the sign, the whole part of |scaled| / 10^kDecimals and its kDecimals digits after the point
// (zero-padded: "0.000123") to out; returns the end. out must have 48 bytes of room. The divisor is a
// constant per instantiation (a multiply, not a division), the decimals are a fixed-width field.
template <int kDecimals>
char* writeScaled(long long scaled, char* out) {
  constexpr unsigned long long kScale = [] {
    unsigned long long p = 1;
    for (int i = 0; i < kDecimals; ++i) p *= 10;
    return p;
  }();
  const unsigned long long magnitude = scaled < 0 ? 0ULL - static_cast<unsigned long long>(scaled)
                                                  : static_cast<unsigned long long>(scaled);
  if (scaled < 0) *out++ = '-';
  const unsigned long long whole = magnitude / kScale;
  if (whole < 10) {  // the common cases without to_chars' length computation
    *out++ = static_cast<char>('0' + whole);
  } else if (whole < 100) {
    std::memcpy(out, kDigitPairs + 2 * whole, 2);
    out += 2;
  } else if (whole < 1000) {
    *out = static_cast<char>('0' + whole / 100);
    std::memcpy(out + 1, kDigitPairs + 2 * (whole % 100), 2);
    out += 3;
  } else {
    out = std::to_chars(out, out + 24, whole).ptr;
  }
  if constexpr (kDecimals == 0) {
    return out;
  } else {
    // Below 10^9 the digits fit 32 bits (cheaper divisions by 100).
    using Digits = std::conditional_t<(kDecimals <= 9), unsigned, unsigned long long>;
    const Digits fraction = static_cast<Digits>(magnitude % kScale);
    *out = '.';
    char* const end = out + 1 + kDecimals;
    writeFractionPairs(fraction, end, std::make_index_sequence<kDecimals / 2>{});
    if constexpr (kDecimals % 2 == 1) *(out + 1) = static_cast<char>('0' + fraction / pow100<Digits>(kDecimals / 2));
    return end;
  }
}

using ScaledWriter = char* (*)(long long, char*);
template <int... kDecimals>
constexpr std::array<ScaledWriter, sizeof...(kDecimals)> scaledWriters(std::integer_sequence<int, kDecimals...>) {
  return {&writeScaled<kDecimals>...};
}
constexpr auto kScaledWriters = scaledWriters(std::make_integer_sequence<int, 17>{});  // 0 to 16 decimals

}  // namespace

void AtomicTextFile::appendFixed(double value, int decimals) {
  constexpr std::size_t kMax = 64;
  reserve(kMax);
  char* out = buffer_.get() + size_;
  // Fast path: scale to an integer and print its digits (libstdc++ 12's fixed to_chars costs ~10x
  // more). Exact to the last printed digit up to one ulp of value * 10^decimals, far below the printed
  // resolution.
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9,
                                      1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16};
  if (decimals >= 0 && decimals <= 16 && std::isfinite(value) &&
      std::abs(value) * kPow10[decimals] < 9e15) {
    const double scaled_value = value * kPow10[decimals];
    // Round half away from zero without the libm call.
    const long long scaled = static_cast<long long>(scaled_value < 0 ? scaled_value - 0.5 : scaled_value + 0.5);
    size_ += static_cast<std::size_t>(kScaledWriters[decimals](scaled, out) - out);
    return;
  }
  const auto result = std::to_chars(out, out + kMax, value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) {  // |value| too large for the buffer: not a navigation value
    appendExact(value);
    return;
  }
  size_ += static_cast<std::size_t>(result.ptr - out);
}

void AtomicTextFile::appendSeconds(Timestamp t) {
  reserve(48);
  std::int64_t ns = t.ns();
  if (ns < 0) {
    buffer_[size_++] = '-';
    ns = -ns;
  }
  appendInt(static_cast<long long>(ns / kNanosecondsPerSecond));
  char frac[10];
  std::int64_t rest = ns % kNanosecondsPerSecond;
  for (int k = 8; k >= 0; --k) {
    frac[k] = static_cast<char>('0' + rest % 10);
    rest /= 10;
  }
  int keep = 9;
  while (keep > 3 && frac[keep - 1] == '0') --keep;
  buffer_[size_++] = '.';
  std::memcpy(buffer_.get() + size_, frac, static_cast<std::size_t>(keep));
  size_ += static_cast<std::size_t>(keep);
}

void AtomicTextFile::appendInt(long long value) {
  constexpr std::size_t kMax = 24;
  reserve(kMax);
  char* out = buffer_.get() + size_;
  size_ += static_cast<std::size_t>(std::to_chars(out, out + kMax, value).ptr - out);
}

Status AtomicTextFile::commit() {
  if (file_ == nullptr) return fileError(path_, 0, "already committed or never opened");
  flush();
  if (std::fflush(file_) != 0) failed_ = true;
  if (std::ferror(file_) != 0) failed_ = true;
  const int close_result = std::fclose(file_);
  file_ = nullptr;
  if (close_result != 0) failed_ = true;
  if (failed_) {
    std::remove(tmp_path_.c_str());
    releasePendingTemporary(std::exchange(pending_slot_, -1));
    return fileError(path_, 0, "write failed (disk full?); nothing written");
  }
  const bool renamed = std::rename(tmp_path_.c_str(), path_.c_str()) == 0;
  const std::string reason = renamed ? "" : std::strerror(errno);
  if (!renamed) std::remove(tmp_path_.c_str());
  releasePendingTemporary(std::exchange(pending_slot_, -1));
  if (!renamed) return fileError(path_, 0, "cannot replace the file (" + reason + "); nothing written");
  return Ok{};
}

std::string exactText(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

std::string unitText(double value_si, double si_per_unit) {
  if (si_per_unit == 1.0) return exactText(value_si);
  char text[40];
  const auto result =
      std::to_chars(text, text + sizeof(text), value_si / si_per_unit, std::chars_format::general, 15);
  return std::string(text, result.ptr);
}

}  // namespace tandem::io::detail
