// RTKLIB .pos solution files (lat/lon/height in degrees), see gnss_reader.h.
//
// The '%' column-label line decides the layout: its first label is the time
// system (GPST or UTC; the time itself is two fields, either a calendar date
// "yyyy/mm/dd hh:mm:ss.sss" or "week seconds-of-week"), the other labels are
// matched by name (unit suffix stripped), so extra or reordered columns work.
#include <charconv>
#include <cmath>

#include "gps_time.h"
#include "tandem/core/units.h"
#include "tandem/io/gnss_reader.h"
#include "text_reader.h"

namespace tandem::io {

namespace {

using detail::LineReader;

constexpr const char* kLayout =
    "time lat lon height Q ns sdn sde sdu sdne sdeu sdun age ratio [vn ve vu sdvn sdve sdvu]";

enum Column { kLat, kLon, kHeight, kQ, kNs, kSdn, kSde, kSdu, kVn, kVe, kVu, kSdvn, kSdve, kSdvu, kCount };
constexpr const char* kColumnNames[kCount] = {"latitude", "longitude", "height", "Q",  "ns",
                                              "sdn",      "sde",       "sdu",    "vn", "ve",
                                              "vu",       "sdvn",      "sdve",   "sdvu"};
constexpr int kRequiredColumns = kVn;  // lat .. sdu are required, velocity is optional

struct PosLayout {
  bool utc = false;
  int field[kCount];  // 0-based data field of each column, -1 if absent
  bool has_velocity = false;
  std::size_t min_fields = 0;
};

std::string_view stripUnit(std::string_view label) {
  const std::size_t paren = label.find('(');
  return paren == std::string_view::npos ? label : label.substr(0, paren);
}

bool startsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

// Is this '%' line the column-label line? (Its second label names a coordinate.)
bool isLabelLine(const std::vector<std::string_view>& labels) {
  if (labels.size() < 3) return false;
  const std::string_view second = labels[1];
  return startsWith(second, "latitude") || startsWith(second, "x-ecef") ||
         startsWith(second, "e-baseline") || startsWith(second, "n-baseline");
}

Result<PosLayout> parseLabels(const LineReader& reader, const std::vector<std::string_view>& labels) {
  PosLayout layout;
  const std::string_view system = labels[0];
  if (system == "UTC") {
    layout.utc = true;
  } else if (system != "GPST") {
    return reader.error("expected the time system GPST or UTC as the first column label, found " +
                        detail::quoted(system) + " (not supported)");
  }
  if (startsWith(labels[1], "x-ecef")) {
    return reader.error("ECEF (x-ecef/y-ecef/z-ecef) solutions are not supported: expected "
                        "latitude(deg) longitude(deg) height(m) (RTKLIB out-solformat=llh)");
  }
  if (!startsWith(labels[1], "latitude(deg)")) {
    return reader.error("expected latitude(deg) as the first coordinate column, found " +
                        detail::quoted(labels[1]) + " (only lat/lon in decimal degrees is supported)");
  }
  for (int& f : layout.field) f = -1;
  for (std::size_t k = 1; k < labels.size(); ++k) {
    const std::string_view name = stripUnit(labels[k]);
    for (int c = 0; c < kCount; ++c) {
      if (name == kColumnNames[c] && layout.field[c] < 0) layout.field[c] = static_cast<int>(k) + 1;
    }
  }
  for (int c = 0; c < kRequiredColumns; ++c) {
    if (layout.field[c] < 0) {
      return reader.error(std::string("expected a column labelled '") + kColumnNames[c] +
                          "' in the column-label line");
    }
  }
  const bool any_velocity = layout.field[kVn] >= 0 || layout.field[kVe] >= 0 || layout.field[kVu] >= 0;
  if (any_velocity) {
    for (int c = kVn; c < kCount; ++c) {
      if (layout.field[c] < 0) {
        return reader.error(std::string("velocity columns need all of vn ve vu sdvn sdve sdvu; '") +
                            kColumnNames[c] + "' is missing in the column-label line");
      }
    }
    layout.has_velocity = true;
  }
  const int last = layout.has_velocity ? kCount : kRequiredColumns;
  for (int c = 0; c < last; ++c) {
    layout.min_fields = std::max(layout.min_fields, static_cast<std::size_t>(layout.field[c]) + 1);
  }
  return layout;
}

template <typename Int>
bool parseIntField(std::string_view text, Int& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

// "yyyy/mm/dd" "hh:mm:ss.sss" -> ns since the GPS epoch (on the file's scale).
std::optional<std::int64_t> parseCalendar(std::string_view date, std::string_view time) {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
  if (date.size() < 8 || time.size() < 7) return std::nullopt;
  const std::size_t s1 = date.find('/');
  const std::size_t s2 = date.find('/', s1 + 1);
  const std::size_t c1 = time.find(':');
  const std::size_t c2 = time.find(':', c1 + 1);
  if (s2 == std::string_view::npos || c2 == std::string_view::npos) return std::nullopt;
  if (!parseIntField(date.substr(0, s1), year) || !parseIntField(date.substr(s1 + 1, s2 - s1 - 1), month) ||
      !parseIntField(date.substr(s2 + 1), day) || !parseIntField(time.substr(0, c1), hour) ||
      !parseIntField(time.substr(c1 + 1, c2 - c1 - 1), minute)) {
    return std::nullopt;
  }
  const std::optional<std::int64_t> second_ns = detail::parseTimeNs(time.substr(c2 + 1));
  if (!second_ns || year < detail::kMinCalendarYear || year > detail::kMaxCalendarYear || month < 1 ||
      month > 12 || day < 1 || day > 31 || hour < 0 || hour > 23 || minute < 0 || minute > 59 ||
      *second_ns < 0 || *second_ns >= 61 * kNanosecondsPerSecond) {
    return std::nullopt;
  }
  const std::int64_t ns = detail::nanosecondsSinceGpsEpoch(year, month, day, hour, minute, *second_ns);
  if (ns < 0) return std::nullopt;  // before the GPS epoch (1980-01-06)
  return ns;
}

std::optional<std::int64_t> parseWeekSeconds(std::string_view week_text, std::string_view sow_text) {
  int week = 0;
  const std::optional<std::int64_t> sow_ns = detail::parseTimeNs(sow_text);
  if (!parseIntField(week_text, week) || week < 0 || !sow_ns || *sow_ns < 0 ||
      *sow_ns >= detail::kNanosecondsPerWeek) {
    return std::nullopt;
  }
  return detail::plusWeeks(*sow_ns, week);
}

// Reads the '%' header up to the first data row; the last label line wins.
Result<PosLayout> readHeader(LineReader& reader, ReadReport& rep) {
  std::optional<PosLayout> layout;
  std::string_view line;
  std::vector<std::string_view> labels;
  bool data_found = false;
  while (reader.next(line)) {
    if (detail::isBlank(line)) continue;
    if (!detail::isComment(line)) {
      reader.unread();
      data_found = true;
      break;
    }
    ++rep.comment_lines;
    const std::size_t first = line.find_first_not_of("%# \t");
    detail::splitFields(first == std::string_view::npos ? std::string_view() : line.substr(first), labels);
    if (!isLabelLine(labels)) continue;
    Result<PosLayout> parsed = parseLabels(reader, labels);
    if (!parsed) return parsed.error();
    layout = parsed.value();
  }
  if (layout) return *layout;
  if (!data_found) return reader.errorAt(0, std::string("no data rows (expected ") + kLayout + ")");
  return reader.errorAt(reader.lineNumber() + 1,
                        "expected the RTKLIB column-label line ('%  GPST  latitude(deg) "
                        "longitude(deg) height(m) Q ns sdn(m) ...') before the first data row");
}

// Turns data rows into epochs; keeps the time bookkeeping across rows.
class PosRowParser {
 public:
  PosRowParser(const LineReader& reader, const PosLayout& layout, ReadReport& report)
      : reader_(reader), layout_(layout), report_(report), times_(reader, 0.0, report) {}

  std::optional<Error> parse(const std::vector<std::string_view>& fields, GnssEpoch& epoch) {
    if (auto e = parseTime(fields, epoch.t)) return e;
    if (auto e = times_.check(epoch.t)) return e;
    return parseValues(fields, epoch);
  }

 private:
  // Time -> seconds of the first row's GPS week (GPST), exact in ns.
  std::optional<Error> parseTime(const std::vector<std::string_view>& fields, Timestamp& t) {
    const bool is_calendar = fields[0].find('/') != std::string_view::npos;
    if (!calendar_) calendar_ = is_calendar;
    const char* format = *calendar_ ? "'yyyy/mm/dd hh:mm:ss.sss'" : "'week seconds-of-week'";
    std::optional<std::int64_t> total_ns;
    if (*calendar_ == is_calendar) {
      total_ns = is_calendar ? parseCalendar(fields[0], fields[1]) : parseWeekSeconds(fields[0], fields[1]);
    }
    if (!total_ns) {
      return reader_.error(std::string("expected the time as ") + format + " (as on the first row), found " +
                           detail::quoted(std::string(fields[0]) + " " + std::string(fields[1])));
    }
    if (layout_.utc) {
      const int leap = detail::leapSecondsAtUtc(*total_ns);
      if (leap != last_leap_) {
        report_.notes.push_back(reader_.where() + ": times are UTC; converted to GPST by adding " +
                                std::to_string(leap) + " leap seconds");
        last_leap_ = leap;
      }
      *total_ns += leap * kNanosecondsPerSecond;
    }
    const std::int64_t week = *total_ns / detail::kNanosecondsPerWeek;
    if (report_.gps_week < 0) {
      week0_ = last_week_ = week;
      report_.gps_week = static_cast<int>(week);
    } else if (week != last_week_) {
      report_.notes.push_back(reader_.where() + ": crosses into GPS week " + std::to_string(week) +
                              "; times continue as seconds of week " + std::to_string(week0_));
      last_week_ = week;
    }
    t = Timestamp::fromNanoseconds(*total_ns - week0_ * detail::kNanosecondsPerWeek);
    return std::nullopt;
  }

  std::optional<Error> parseValues(const std::vector<std::string_view>& fields, GnssEpoch& epoch) const {
    double v[kCount];
    const int used = layout_.has_velocity ? kCount : kRequiredColumns;
    for (int c = 0; c < used; ++c) {
      const auto f = static_cast<std::size_t>(layout_.field[c]);
      if (auto what = detail::parseFiniteColumns(fields, f, 1, kColumnNames + c, v + c)) {
        return reader_.error(*what);
      }
      const bool is_std = (c >= kSdn && c <= kSdu) || c >= kSdvn;
      if (is_std) {
        if (auto what = detail::checkPositive(v + c, f + 1, 1, kColumnNames + c, "std")) {
          return reader_.error(*what);
        }
      }
    }
    // Bounded before the int conversion (out of range is UB); RTKLIB writes Q 1-6 and ns < 100.
    if (v[kQ] != std::floor(v[kQ]) || v[kQ] < 0 || v[kQ] > 999 || v[kNs] != std::floor(v[kNs]) || v[kNs] < 0 ||
        v[kNs] > 999) {
      return reader_.error("expected integer Q and ns in 0-999, found " + detail::quoted(fields[layout_.field[kQ]]) +
                           " and " + detail::quoted(fields[layout_.field[kNs]]));
    }
    epoch.p_llh = Eigen::Vector3d(v[kLat] * units::kDegToRad, v[kLon] * units::kDegToRad, v[kHeight]);
    epoch.pos_std_n = Eigen::Vector3d(v[kSdn], v[kSde], v[kSdu]);
    epoch.quality = static_cast<int>(v[kQ]);
    epoch.num_satellites = static_cast<int>(v[kNs]);
    if (layout_.has_velocity) {
      epoch.has_velocity = true;
      epoch.v_n = Eigen::Vector3d(v[kVn], v[kVe], -v[kVu]);  // RTKLIB's up -> down
      epoch.vel_std_n = Eigen::Vector3d(v[kSdvn], v[kSdve], v[kSdvu]);
    }
    return std::nullopt;
  }

  const LineReader& reader_;
  const PosLayout& layout_;
  ReadReport& report_;
  detail::TimeSequenceChecker times_;
  std::optional<bool> calendar_;  // the time format, fixed by the first row
  std::int64_t week0_ = 0;
  std::int64_t last_week_ = 0;
  int last_leap_ = -1;
};

}  // namespace

Result<std::vector<GnssEpoch>> readRtklibPos(const std::string& path, ReadReport* report) {
  Result<LineReader> opened = LineReader::open(path);
  if (!opened) return opened.error();
  LineReader& reader = opened.value();
  ReadReport local;
  ReadReport& rep = report != nullptr ? *report : local;
  rep = ReadReport{};

  const Result<PosLayout> layout = readHeader(reader, rep);
  if (!layout) return layout.error();
  std::vector<GnssEpoch> epochs;
  PosRowParser parser(reader, layout.value(), rep);
  const std::optional<Error> error = detail::forEachDataRow(
      reader, rep, layout.value().min_fields, kLayout,
      [&](const std::vector<std::string_view>& fields) -> std::optional<Error> {
        GnssEpoch epoch;
        if (auto e = parser.parse(fields, epoch)) return e;
        epochs.push_back(epoch);
        return std::nullopt;
      });
  if (error) return *error;
  if (epochs.empty()) return fileError(path, 0, std::string("no data rows (expected ") + kLayout + ")");
  return epochs;
}

}  // namespace tandem::io
