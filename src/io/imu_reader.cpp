#include "tandem/io/imu_reader.h"

#include <cmath>
#include <thread>

#include "tandem/core/huge_pages.h"
#include "tandem/imu/plausibility.h"
#include "text_reader.h"
#include "tandem/io/text_writer.h"

namespace tandem::io {

namespace {

using detail::LineReader;

constexpr const char* kIncrementLayout = "t dtheta_x dtheta_y dtheta_z dv_x dv_y dv_z";
constexpr const char* kRatesLayout = "t, gyro_x, gyro_y, gyro_z, accel_x, accel_y, accel_z";
constexpr const char* kIncrementNames[] = {"dtheta_x", "dtheta_y", "dtheta_z",
                                           "dv_x",     "dv_y",     "dv_z"};
constexpr const char* kRateNames[] = {"gyro_x",  "gyro_y",  "gyro_z",
                                      "accel_x", "accel_y", "accel_z"};

std::optional<Error> checkRate(const std::string& path, double nominal_rate_hz) {
  if (std::isfinite(nominal_rate_hz) && nominal_rate_hz > 0.0) return std::nullopt;
  return fileError(path, 0, "expected a positive nominal IMU rate, got " +
                                std::to_string(nominal_rate_hz) + " Hz");
}

// Parses "t a b c d e f" (t exact, six finite numbers) from the first 7 fields.
std::optional<Error> parseSixAfterTime(const LineReader& reader,
                                       const std::vector<std::string_view>& fields,
                                       const char* const* names, Timestamp& t, double* values) {
  const std::optional<std::int64_t> t_ns = detail::parseTimeNs(fields[0]);
  if (!t_ns) {
    return reader.error("expected a finite time [s] in column 1, found " +
                        detail::quoted(fields[0]));
  }
  t = Timestamp::fromNanoseconds(*t_ns);
  if (std::optional<std::string> what = detail::parseFiniteColumns(fields, 1, 6, names, values)) {
    return reader.error(*what);
  }
  return std::nullopt;
}

// A corrupt record, not a measurement: rates far beyond any sensor's range (imu/plausibility.h).
std::optional<Error> checkPhysical(const LineReader& reader, const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
  if (w.cwiseAbs().maxCoeff() <= imu::kImpossibleRate && f.cwiseAbs().maxCoeff() <= imu::kImpossibleForce) {
    return std::nullopt;
  }
  return reader.error("not a physical IMU value: gyro " + detail::exactText(w.cwiseAbs().maxCoeff()) +
                      " rad/s, accel " + detail::exactText(f.cwiseAbs().maxCoeff()) +
                      " m/s^2 (expected below 1e4 rad/s and 1e6 m/s^2): a corrupt record or a wrong unit");
}

// Files from which a second thread reads the tail, and how much of it at most (its rows are held
// until the first thread gets there: ~56 bytes each).
constexpr std::size_t kTailMinBytes = std::size_t{4} << 20;
constexpr std::size_t kTailMaxBytes = std::size_t{256} << 20;

// The tail's rows through `accept`, as if `reader` had read them (the first is the line it holds,
// counted by the caller), then `reader` continues after them.
template <typename Accept>
std::optional<Error> acceptTail(const detail::TailRows& tail, LineReader& reader, ReadReport& report,
                                Accept& accept) {
  const long first_line = reader.lineNumber();
  for (std::size_t i = 0; i < tail.rows(); ++i) {
    if (i > 0) reader.countLine();
    if (auto e = accept(Timestamp::fromNanoseconds(tail.timeNs(i)), tail.values(i))) return e;
    if (i > 0) ++report.rows;
  }
  if (!reader.seek(tail.stopOffset(), first_line + static_cast<long>(tail.rows()) - 1)) {
    return reader.error("cannot position the file after this line");
  }
  return std::nullopt;
}

Error noData(const LineReader& reader, const char* layout) {
  return reader.errorAt(0, std::string("no data rows (expected lines of ") + layout + ")");
}

}  // namespace

Result<imu::ImuLog> readImuIncrements(const std::string& path, double nominal_rate_hz,
                                      ReadReport* report) {
  if (std::optional<Error> error = checkRate(path, nominal_rate_hz)) return *error;
  Result<LineReader> opened = LineReader::open(path);
  if (!opened) return opened.error();
  LineReader& reader = opened.value();
  ReadReport local;
  ReadReport& rep = report != nullptr ? *report : local;
  rep = ReadReport{};

  imu::ImuLog log;
  log.reserve(reader.sizeBytes() / 64);
  adviseHugePages(log);
  detail::TimeSequenceChecker times(reader, nominal_rate_hz, rep);
  const double first_dt = 1.0 / nominal_rate_hz;
  // One row's checks and sample, for both the fast and the general parse.
  const auto accept = [&](Timestamp t, const double* values) -> std::optional<Error> {
    imu::ImuSample sample;
    sample.t = t;
    if (auto e = times.check(sample.t)) return e;
    sample.dt = log.empty() ? first_dt : secondsBetween(log.back().t, sample.t);
    sample.dtheta_b = Eigen::Vector3d(values[0], values[1], values[2]);
    sample.dv_b = Eigen::Vector3d(values[3], values[4], values[5]);
    if (sample.dt > 0.0) {
      if (auto e = checkPhysical(reader, sample.dtheta_b / sample.dt, sample.dv_b / sample.dt)) return e;
    }
    log.push_back(sample);
    return std::nullopt;
  };
  // A large log's last half (up to kTailMaxBytes) is parsed on a second thread meanwhile.
  std::optional<detail::TailRows> tail;
  if (reader.sizeBytes() >= kTailMinBytes && std::thread::hardware_concurrency() >= 2) {
    tail.emplace(path, reader.sizeBytes(), 6, kTailMaxBytes);
  }
  const std::optional<Error> error = detail::forEachDataRow(
      reader, rep, 7, kIncrementLayout, 7,
      [&](std::string_view line, std::optional<Error>& row_error) {
        if (tail && !log.empty() && reader.lineOffset() == tail->startOffset() && tail->wait() && tail->rows() > 0) {
          row_error = acceptTail(*tail, reader, rep, accept);
          tail.reset();
          return true;
        }
        std::int64_t t_ns = 0;
        double values[6];
        if (!detail::parseTimeAndFiniteNumbers(line, 6, t_ns, values)) return false;
        row_error = accept(Timestamp::fromNanoseconds(t_ns), values);
        return true;
      },
      [&](const std::vector<std::string_view>& fields) -> std::optional<Error> {
        Timestamp t;
        double values[6];
        if (auto e = parseSixAfterTime(reader, fields, kIncrementNames, t, values)) return e;
        return accept(t, values);
      });
  if (error) return *error;
  if (log.empty()) return noData(reader, kIncrementLayout);
  times.finish();
  return log;
}

Result<std::vector<imu::ImuRateSample>> readImuRatesCsv(const std::string& path,
                                                        double nominal_rate_hz,
                                                        ReadReport* report) {
  if (std::optional<Error> error = checkRate(path, nominal_rate_hz)) return *error;
  Result<LineReader> opened = LineReader::open(path);
  if (!opened) return opened.error();
  LineReader& reader = opened.value();
  ReadReport local;
  ReadReport& rep = report != nullptr ? *report : local;
  rep = ReadReport{};

  // The header: the first line that is neither blank nor a comment. A first
  // line that is entirely numeric is data (noted), not a header.
  std::string_view line;
  std::vector<std::string_view> fields;
  while (reader.next(line)) {
    if (detail::isBlank(line)) continue;
    if (detail::isComment(line)) {
      ++rep.comment_lines;
      continue;
    }
    detail::splitFields(line, fields);
    bool numeric = fields.size() >= 7;
    for (std::size_t k = 0; numeric && k < fields.size(); ++k) {
      numeric = detail::parseDouble(fields[k]).has_value();
    }
    if (numeric) {
      rep.notes.push_back(reader.where() + ": no header line; the first line is read as data");
      reader.unread();
    } else {
      ++rep.comment_lines;
    }
    break;
  }

  std::vector<imu::ImuRateSample> samples;
  samples.reserve(reader.sizeBytes() / 64);
  detail::TimeSequenceChecker times(reader, nominal_rate_hz, rep);
  const std::optional<Error> error = detail::forEachDataRow(
      reader, rep, 7, kRatesLayout,
      [&](const std::vector<std::string_view>& row) -> std::optional<Error> {
        imu::ImuRateSample sample;
        double values[6];
        if (auto e = parseSixAfterTime(reader, row, kRateNames, sample.t, values)) return e;
        if (auto e = times.check(sample.t)) return e;
        sample.w_ib = Eigen::Vector3d(values[0], values[1], values[2]);
        sample.f_ib = Eigen::Vector3d(values[3], values[4], values[5]);
        if (auto e = checkPhysical(reader, sample.w_ib, sample.f_ib)) return e;
        samples.push_back(sample);
        return std::nullopt;
      });
  if (error) return *error;
  if (samples.empty()) return noData(reader, kRatesLayout);
  times.finish();
  return samples;
}

Status writeImuIncrements(const std::string& path, const imu::ImuLog& log) {
  Result<detail::AtomicTextFile> opened = detail::AtomicTextFile::open(path);
  if (!opened) return opened.error();
  detail::AtomicTextFile& out = opened.value();
  for (const imu::ImuSample& s : log) {
    out.appendSeconds(s.t);
    for (int k = 0; k < 3; ++k) {
      out.appendChar(' ');
      out.appendExact(s.dtheta_b[k]);
    }
    for (int k = 0; k < 3; ++k) {
      out.appendChar(' ');
      out.appendExact(s.dv_b[k]);
    }
    out.endLine();
  }
  return out.commit();
}

}  // namespace tandem::io
