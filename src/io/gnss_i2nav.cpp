// i2Nav GNSS text: t lat lon h sigN sigE sigD [vN vE vD sigvN sigvE sigvD].
#include "tandem/core/units.h"
#include "tandem/io/gnss_reader.h"
#include "text_reader.h"
#include "tandem/io/text_writer.h"

namespace tandem::io {

namespace {

constexpr const char* kLayout7 = "t lat lon h sigN sigE sigD";
constexpr const char* kNames[] = {"lat [deg]", "lon [deg]", "h [m]",  "sigN [m]",
                                  "sigE [m]",  "sigD [m]",  "vN [m/s]", "vE [m/s]",
                                  "vD [m/s]",  "sigvN [m/s]", "sigvE [m/s]", "sigvD [m/s]"};

}  // namespace


Result<std::vector<GnssEpoch>> readGnssI2nav(const std::string& path, ReadReport* report) {
  Result<detail::LineReader> opened = detail::LineReader::open(path);
  if (!opened) return opened.error();
  detail::LineReader& reader = opened.value();
  ReadReport local;
  ReadReport& rep = report != nullptr ? *report : local;
  rep = ReadReport{};

  std::vector<GnssEpoch> epochs;
  detail::TimeSequenceChecker times(reader, 0.0, rep);
  const std::optional<Error> error = detail::forEachDataRow(
      reader, rep, 7, kLayout7,
      [&](const std::vector<std::string_view>& fields) -> std::optional<Error> {
        if (fields.size() != 7 && fields.size() != 13) {
          return reader.error(
              "expected 7 columns (t lat lon h sigN sigE sigD) or 13 (plus vN vE vD sigvN sigvE "
              "sigvD), found " + std::to_string(fields.size()));
        }
        const std::optional<std::int64_t> t_ns = detail::parseTimeNs(fields[0]);
        if (!t_ns) {
          return reader.error("expected a finite time [s] in column 1, found " +
                              detail::quoted(fields[0]));
        }
        double values[12];
        const std::size_t count = fields.size() - 1;
        if (auto what = detail::parseFiniteColumns(fields, 1, count, kNames, values)) {
          return reader.error(*what);
        }
        GnssEpoch epoch;
        epoch.t = Timestamp::fromNanoseconds(*t_ns);
        if (auto e = times.check(epoch.t)) return e;
        epoch.p_llh = Eigen::Vector3d(values[0] * units::kDegToRad, values[1] * units::kDegToRad,
                                      values[2]);
        if (auto what = detail::checkPositive(values + 3, 5, 3, kNames + 3, "std")) {
          return reader.error(*what);
        }
        epoch.pos_std_n = Eigen::Vector3d(values[3], values[4], values[5]);
        if (count == 12) {
          epoch.has_velocity = true;
          epoch.v_n = Eigen::Vector3d(values[6], values[7], values[8]);
          if (auto what = detail::checkPositive(values + 9, 11, 3, kNames + 9, "std")) {
            return reader.error(*what);
          }
          epoch.vel_std_n = Eigen::Vector3d(values[9], values[10], values[11]);
        }
        epochs.push_back(epoch);
        return std::nullopt;
      });
  if (error) return *error;
  if (epochs.empty()) return fileError(path, 0, std::string("no data rows (expected lines of ") + kLayout7 + ")");
  return epochs;
}

Status writeGnssI2nav(const std::string& path, const std::vector<GnssEpoch>& epochs) {
  bool with_velocity = !epochs.empty();
  for (const GnssEpoch& epoch : epochs) with_velocity = with_velocity && epoch.has_velocity;
  Result<detail::AtomicTextFile> opened = detail::AtomicTextFile::open(path);
  if (!opened) return opened.error();
  detail::AtomicTextFile& out = opened.value();
  for (const GnssEpoch& epoch : epochs) {
    out.appendSeconds(epoch.t);
    out.appendChar(' ');
    out.appendFixed(epoch.p_llh.x() * units::kRadToDeg, 11);
    out.appendChar(' ');
    out.appendFixed(epoch.p_llh.y() * units::kRadToDeg, 11);
    out.appendChar(' ');
    out.appendFixed(epoch.p_llh.z(), 5);
    for (int k = 0; k < 3; ++k) {
      out.appendChar(' ');
      out.appendExact(epoch.pos_std_n[k]);
    }
    if (with_velocity) {
      for (int k = 0; k < 3; ++k) {
        out.appendChar(' ');
        out.appendFixed(epoch.v_n[k], 6);
      }
      for (int k = 0; k < 3; ++k) {
        out.appendChar(' ');
        out.appendExact(epoch.vel_std_n[k]);
      }
    }
    out.endLine();
  }
  return out.commit();
}

}  // namespace tandem::io
