#include "tandem/io/trajectory_io.h"

#include <cmath>
#include <set>

#include "gps_time.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "text_reader.h"
#include "tandem/io/text_writer.h"

namespace tandem::io {

namespace {

// Extras (std in m, m/s, deg; sensor errors in deg/h, mGal, ppm) to 1e-6 of their unit:
// fixed notation is ~6x cheaper to format than the shortest round-trip text.
constexpr int kExtraDecimals = 6;

using detail::LineReader;

constexpr const char* kCsvColumns[] = {"time_s",   "lat_deg",  "lon_deg",   "h_m",
                                       "vn_m_s",   "ve_m_s",   "vd_m_s",    "roll_deg",
                                       "pitch_deg", "yaw_deg"};
constexpr std::size_t kCsvFixed = 10;
constexpr const char* kNavLayout = "week t lat lon h vN vE vD roll pitch yaw";
constexpr const char* kNavNames[] = {"lat [deg]", "lon [deg]", "h [m]",       "vN [m/s]",
                                     "vE [m/s]",  "vD [m/s]",  "roll [deg]",  "pitch [deg]",
                                     "yaw [deg]"};

// Roll, pitch, yaw in degrees, yaw in (-180, 180] AFTER rounding to the
// printed precision (so -179.9999999999 prints as 180, never as -180).
Eigen::Vector3d eulerDegForPrint(const Eigen::Vector3d& rpy_rad, int decimals) {
  Eigen::Vector3d rpy = rpy_rad * units::kRadToDeg;
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  if (rpy.z() <= -180.0 + half_unit) rpy.z() += 360.0;
  return rpy;
}

constexpr int kLatLonDecimals = 11;
constexpr int kHeightDecimals = 5;
constexpr int kVelocityDecimals = 6;
constexpr int kAngleDecimals = 9;

void appendState(detail::AtomicTextFile& out, const NavState& s, const Eigen::Vector3d& rpy_rad, char sep) {
  out.appendFixed(s.p_llh.x() * units::kRadToDeg, kLatLonDecimals);
  out.appendChar(sep);
  // Longitude in (-180, 180] however far the integration has wound it (across the antimeridian);
  // remainder(x, 2 pi) is x itself for |x| <= pi (the quotient rounds to 0).
  const double lon = s.p_llh.y();
  const double lon_wrapped = std::abs(lon) <= units::kPi ? lon : std::remainder(lon, 2.0 * units::kPi);
  out.appendFixed(lon_wrapped * units::kRadToDeg, kLatLonDecimals);
  out.appendChar(sep);
  out.appendFixed(s.p_llh.z(), kHeightDecimals);
  for (int k = 0; k < 3; ++k) {
    out.appendChar(sep);
    out.appendFixed(s.v_eb_n[k], kVelocityDecimals);
  }
  const Eigen::Vector3d rpy_deg = eulerDegForPrint(rpy_rad, kAngleDecimals);
  for (int k = 0; k < 3; ++k) {
    out.appendChar(sep);
    out.appendFixed(rpy_deg[k], kAngleDecimals);
  }
}

// lat lon h vN vE vD roll pitch yaw (degrees, metres) -> state.
NavState stateFromValues(Timestamp t, const double* v) {
  NavState state;
  state.t = t;
  state.p_llh = Eigen::Vector3d(v[0] * units::kDegToRad, v[1] * units::kDegToRad, v[2]);
  state.v_eb_n = Eigen::Vector3d(v[3], v[4], v[5]);
  state.q_n_b = quatFromEuler(Eigen::Vector3d(v[6], v[7], v[8]) * units::kDegToRad);
  return state;
}

std::string expectedCsvHeader() {
  std::string header;
  for (std::size_t k = 0; k < kCsvFixed; ++k) header += (k ? "," : "") + std::string(kCsvColumns[k]);
  return header;
}

// The header line: the 10 fixed names in order, then the extras' names.
std::optional<Error> readCsvHeader(LineReader& reader, std::vector<std::string>& extra_names) {
  std::string_view line;
  std::vector<std::string_view> fields;
  while (reader.next(line)) {
    if (detail::isBlank(line) || detail::isComment(line)) continue;
    detail::splitFields(line, fields);
    for (std::size_t k = 0; k < kCsvFixed; ++k) {
      if (k >= fields.size() || fields[k] != kCsvColumns[k]) {
        return reader.error("expected the header '" + expectedCsvHeader() + "[,extra...]', found " +
                            detail::quoted(k < fields.size() ? fields[k] : std::string_view()) +
                            " in column " + std::to_string(k + 1));
      }
    }
    for (std::size_t k = kCsvFixed; k < fields.size(); ++k) {
      if (fields[k].empty()) return reader.error("expected a name for column " + std::to_string(k + 1));
      extra_names.emplace_back(fields[k]);
    }
    return std::nullopt;
  }
  return reader.errorAt(0, "no header line (expected '" + expectedCsvHeader() + "')");
}

Result<Trajectory> readTandemCsvFrom(LineReader& reader) {
  Trajectory trajectory;
  if (auto e = readCsvHeader(reader, trajectory.extra_names)) return *e;
  ReadReport report;
  const std::size_t columns = kCsvFixed + trajectory.extra_names.size();
  detail::TimeSequenceChecker times(reader, 0.0, report);
  const std::optional<Error> error = detail::forEachDataRow(
      reader, report, columns, "the header's columns",
      [&](const std::vector<std::string_view>& row) -> std::optional<Error> {
        if (row.size() != columns) {
          return reader.error("expected " + std::to_string(columns) +
                              " columns (as in the header), found " + std::to_string(row.size()));
        }
        const std::optional<std::int64_t> t_ns = detail::parseTimeNs(row[0]);
        if (!t_ns) return reader.error("expected a finite time_s in column 1, found " + detail::quoted(row[0]));
        double v[9];
        if (auto what = detail::parseFiniteColumns(row, 1, 9, kCsvColumns + 1, v)) return reader.error(*what);
        TrajectoryRow out;
        out.state = stateFromValues(Timestamp::fromNanoseconds(*t_ns), v);
        if (auto e = times.check(out.state.t)) return e;
        out.extra.reserve(trajectory.extra_names.size());
        for (std::size_t k = kCsvFixed; k < columns; ++k) {
          const std::optional<double> value = detail::parseDouble(row[k]);
          if (!value) {
            return reader.error("expected a number (or nan) in column " + std::to_string(k + 1) + " (" +
                                trajectory.extra_names[k - kCsvFixed] + "), found " +
                                detail::quoted(row[k]));
          }
          out.extra.push_back(*value);
        }
        trajectory.rows.push_back(std::move(out));
        return std::nullopt;
      });
  if (error) return *error;
  if (trajectory.rows.empty()) return reader.errorAt(0, "no data rows after the header");
  return trajectory;
}

Result<Trajectory> readNavFrom(LineReader& reader) {
  ReadReport report;
  Trajectory trajectory;
  std::int64_t week0 = 0;
  detail::TimeSequenceChecker times(reader, 0.0, report);
  const std::optional<Error> error = detail::forEachDataRow(
      reader, report, 11, kNavLayout,
      [&](const std::vector<std::string_view>& row) -> std::optional<Error> {
        if (row.size() != 11) {
          return reader.error(std::string("expected 11 columns (") + kNavLayout + "), found " +
                              std::to_string(row.size()));
        }
        const std::optional<double> week = detail::parseDouble(row[0]);
        if (!week || !std::isfinite(*week) || *week < 0 || *week != std::floor(*week) || *week > 1e6) {
          return reader.error("expected an integer GPS week in column 1, found " + detail::quoted(row[0]));
        }
        const std::optional<std::int64_t> sow_ns = detail::parseTimeNs(row[1]);
        if (!sow_ns) return reader.error("expected a finite time [s] in column 2, found " + detail::quoted(row[1]));
        double v[9];
        if (auto what = detail::parseFiniteColumns(row, 2, 9, kNavNames, v)) return reader.error(*what);
        const auto week_number = static_cast<std::int64_t>(*week);
        if (trajectory.rows.empty()) {
          week0 = week_number;
          trajectory.gps_week = static_cast<int>(week_number);
        }
        const std::optional<std::int64_t> t_ns = detail::plusWeeks(*sow_ns, week_number - week0);
        if (!t_ns) {
          return reader.error("expected a GPS week near the first row's " + std::to_string(week0) +
                              " and a time that fit in 64-bit ns, found week " + detail::quoted(row[0]));
        }
        const Timestamp t = Timestamp::fromNanoseconds(*t_ns);
        if (auto e = times.check(t)) return e;
        trajectory.rows.push_back(TrajectoryRow{stateFromValues(t, v), {}});
        return std::nullopt;
      });
  if (error) return *error;
  if (trajectory.rows.empty()) return reader.errorAt(0, std::string("no data rows (expected ") + kNavLayout + ")");
  return trajectory;
}

}  // namespace

struct TrajectoryWriter::Impl {
  detail::AtomicTextFile file;
  Format format;
  std::size_t extra_count;
  int gps_week;
  bool committed = false;
};

Result<TrajectoryWriter> TrajectoryWriter::open(const std::string& path, Format format,
                                                std::vector<std::string> extra_names, int gps_week) {
  if (format == Format::kI2navNav && !extra_names.empty()) {
    return fileError(path, 0, "the i2Nav .nav format has no extra columns");
  }
  std::set<std::string> seen(std::begin(kCsvColumns), std::end(kCsvColumns));
  for (const std::string& name : extra_names) {
    if (name.empty() || name.find_first_of(", \t\r\n") != std::string::npos || !seen.insert(name).second) {
      return fileError(path, 0, "invalid or duplicate extra column name '" + name + "'");
    }
  }
  Result<detail::AtomicTextFile> file = detail::AtomicTextFile::open(path);
  if (!file) return file.error();
  TrajectoryWriter writer;
  writer.impl_ = std::make_unique<Impl>(
      Impl{std::move(file.value()), format, extra_names.size(), gps_week, false});
  if (format == Format::kTandemCsv) {
    detail::AtomicTextFile& out = writer.impl_->file;
    out.append(expectedCsvHeader());
    for (const std::string& name : extra_names) {
      out.appendChar(',');
      out.append(name);
    }
    out.endLine();
  }
  return writer;
}

TrajectoryWriter::TrajectoryWriter(TrajectoryWriter&&) noexcept = default;
TrajectoryWriter& TrajectoryWriter::operator=(TrajectoryWriter&&) noexcept = default;
TrajectoryWriter::~TrajectoryWriter() = default;

void TrajectoryWriter::write(const NavState& state, const std::vector<double>& extra) {
  write(state, eulerFromQuat(state.q_n_b), extra);
}

void TrajectoryWriter::write(const NavState& state, const Eigen::Vector3d& rpy, const std::vector<double>& extra) {
  TANDEM_ASSERT(impl_ && !impl_->committed, "TrajectoryWriter::write after commit or move");
  TANDEM_ASSERT(extra.size() == impl_->extra_count, "TrajectoryWriter::write: wrong number of extra values");
  detail::AtomicTextFile& out = impl_->file;
  if (impl_->format == Format::kTandemCsv) {
    out.appendSeconds(state.t);
    out.appendChar(',');
    appendState(out, state, rpy, ',');
    for (double value : extra) {
      out.appendChar(',');
      out.appendFixed(value, kExtraDecimals);
    }
  } else {
    std::int64_t ns = state.t.ns();
    std::int64_t week = impl_->gps_week;
    while (ns >= detail::kNanosecondsPerWeek) {
      ns -= detail::kNanosecondsPerWeek;
      ++week;
    }
    out.appendInt(static_cast<long long>(week));
    out.appendChar(' ');
    out.appendSeconds(Timestamp::fromNanoseconds(ns));
    out.appendChar(' ');
    appendState(out, state, rpy, ' ');
  }
  out.endLine();
}

Status TrajectoryWriter::commit() {
  TANDEM_ASSERT(impl_ && !impl_->committed, "TrajectoryWriter::commit twice or after move");
  impl_->committed = true;
  return impl_->file.commit();
}

Result<Trajectory> readTandemCsv(const std::string& path) {
  Result<LineReader> reader = LineReader::open(path);
  if (!reader) return reader.error();
  return readTandemCsvFrom(reader.value());
}

Result<Trajectory> readI2navNav(const std::string& path) {
  Result<LineReader> reader = LineReader::open(path);
  if (!reader) return reader.error();
  return readNavFrom(reader.value());
}

Result<Trajectory> readReference(const std::string& path) {
  Result<LineReader> opened = LineReader::open(path);
  if (!opened) return opened.error();
  LineReader& reader = opened.value();
  std::string_view line;
  std::vector<std::string_view> fields;
  while (reader.next(line)) {
    if (detail::isBlank(line) || detail::isComment(line)) continue;
    detail::splitFields(line, fields);
    if (!fields.empty() && fields[0] == kCsvColumns[0]) {
      reader.rewind();
      return readTandemCsvFrom(reader);
    }
    bool numeric = fields.size() == 11;
    for (std::size_t k = 0; numeric && k < fields.size(); ++k) numeric = detail::parseDouble(fields[k]).has_value();
    if (numeric) {
      reader.rewind();
      return readNavFrom(reader);
    }
    return reader.error("expected a Tandem CSV header ('" + expectedCsvHeader() +
                        "') or an i2Nav .nav row (11 numbers: " + kNavLayout + "), found " +
                        std::to_string(fields.size()) + " fields starting with " + detail::quoted(fields.empty() ? std::string_view() : fields[0]));
  }
  return reader.errorAt(0, "empty file (expected a Tandem CSV or an i2Nav .nav trajectory)");
}

}  // namespace tandem::io
