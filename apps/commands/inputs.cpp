#include "commands/inputs.h"

#include <algorithm>
#include <cstdio>

#include "tandem/core/rotation.h"
#include "tandem/imu/imu_conversion.h"
#include "tandem/imu/plausibility.h"
#include "tandem/io/gnss_reader.h"
#include "tandem/io/imu_reader.h"

namespace tandem::app {

namespace {

std::string seconds(Timestamp t) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3f", t.seconds());
  return text;
}

// The GNSS epochs inside the IMU log's span [first start, last end]; the others are dropped (warned).
Status keepOverlap(const config::RunConfig& config, RunInputs& in) {
  const Timestamp imu_start = in.imu.front().t.plusSeconds(-in.imu.front().dt);
  const Timestamp imu_end = in.imu.back().t;
  const std::string imu_span = "[" + seconds(imu_start) + ", " + seconds(imu_end) + "] s";
  if (in.gnss.front().t > imu_end || in.gnss.back().t < imu_start) {
    return fileError(config.gnss->file, 0,
                     "no GNSS epoch within the IMU log's time span " + imu_span + " (GNSS spans [" +
                         seconds(in.gnss.front().t) + ", " + seconds(in.gnss.back().t) +
                         "] s): check imu.time_offset_s, end_time_s and that both logs use the same time scale");
  }
  std::size_t before = 0, after = 0;
  for (const GnssEpoch& e : in.gnss) {
    before += e.t < imu_start ? 1 : 0;
    after += e.t > imu_end ? 1 : 0;
  }
  if (before + after > 0) {
    in.warnings.push_back(config.gnss->file + ": " + std::to_string(before) + " GNSS epochs before and " +
                          std::to_string(after) + " after the IMU log " + imu_span + " are not used");
  }
  return Ok{};
}

}  // namespace

Result<RunInputs> loadInputs(const config::RunConfig& config) {
  RunInputs in;
  if (config.imu.format == config::ImuConfig::Format::kRates) {
    auto rates = io::readImuRatesCsv(config.imu.file, config.imu.rate_hz, &in.imu_report);
    if (!rates) return rates.error();
    in.imu = imu::incrementsFromRates(rates.value());
  } else {
    auto log = io::readImuIncrements(config.imu.file, config.imu.rate_hz, &in.imu_report);
    if (!log) return log.error();
    in.imu = std::move(log).value();
  }
  imu::rotateToBody(quatFromEuler(config.imu.mounting_rpy), in.imu);
  if (config.imu.time_offset_s != 0.0) imu::shiftTime(config.imu.time_offset_s, in.imu);
  const Timestamp first_imu = in.imu.empty() ? Timestamp() : in.imu.front().t;
  if (config.end_time_s) {
    const Timestamp end = Timestamp::fromSeconds(*config.end_time_s);
    in.imu.erase(std::remove_if(in.imu.begin(), in.imu.end(),
                                [end](const imu::ImuSample& s) { return s.t > end; }),
                 in.imu.end());
  }
  if (in.imu.empty() && !config.end_time_s) return fileError(config.imu.file, 0, "no IMU samples");
  if (in.imu.empty()) {
    return fileError(config.source_path, 0,
                     "end_time_s " + seconds(Timestamp::fromSeconds(*config.end_time_s)) +
                         " s is before the first IMU sample (t = " + seconds(first_imu) + " s): no IMU data left");
  }
  if (in.imu.size() < 2) return fileError(config.imu.file, 0, "only one IMU sample: nothing to integrate");
  const imu::PlausibilityReport plausible = imu::checkPlausibility(in.imu, config.imu.rate_hz, config.imu.file);
  if (!plausible.error.empty()) return Error{plausible.error};
  in.warnings = plausible.warnings;

  if (config.gnss) {
    auto epochs = config.gnss->format == config::GnssConfig::Format::kRtklib
                      ? io::readRtklibPos(config.gnss->file, &in.gnss_report)
                      : io::readGnssI2nav(config.gnss->file, &in.gnss_report);
    if (!epochs) return epochs.error();
    in.gnss = std::move(epochs).value();
    if (Status st = keepOverlap(config, in); !st) return st.error();
  }
  return in;
}

Result<NavState> initialState(const config::RunConfig& config, const RunInputs& inputs) {
  const config::InitialConfig& ini = config.initial;
  const GnssEpoch* first_gnss = inputs.gnss.empty() ? nullptr : &inputs.gnss.front();
  NavState s;
  if (ini.time_s) {
    s.t = Timestamp::fromSeconds(*ini.time_s);
  } else if (first_gnss != nullptr && first_gnss->t > inputs.imu.front().t) {
    s.t = first_gnss->t;
  } else {
    s.t = inputs.imu.front().t.plusSeconds(-inputs.imu.front().dt);
  }
  if (ini.p_llh) {
    s.p_llh = *ini.p_llh;
  } else if (first_gnss != nullptr) {
    s.p_llh = first_gnss->p_llh;  // antenna position: off by the lever arm (< its length)
  } else {
    return fileError(config.source_path, 0, "initial position (initial.lat_deg/lon_deg/h_m) is required without GNSS");
  }
  if (ini.v_n) {
    s.v_eb_n = *ini.v_n;
  } else if (first_gnss != nullptr && first_gnss->has_velocity) {
    s.v_eb_n = first_gnss->v_n;
  }
  if (!ini.rpy) {
    return fileError(config.source_path, 0,
                     "initial.rpy_deg is required for the ins estimator without GNSS (the heading comes from GNSS otherwise)");
  }
  s.q_n_b = quatFromEuler(*ini.rpy);
  const Timestamp imu_start = inputs.imu.front().t.plusSeconds(-inputs.imu.front().dt);
  if (s.t < imu_start || s.t >= inputs.imu.back().t) {
    return fileError(config.source_path, 0,
                     "initial time " + seconds(s.t) + " s is outside the IMU log [" + seconds(imu_start) + ", " +
                         seconds(inputs.imu.back().t) + ") s");
  }
  return s;
}

std::vector<GnssEpoch> withholdGnss(const std::vector<eval::Interval>& outages, RunInputs& inputs) {
  if (outages.empty()) return {};
  std::vector<GnssEpoch> kept, withheld;
  eval::withhold(inputs.gnss, outages, &kept, &withheld);
  inputs.gnss = std::move(kept);
  return withheld;
}

}  // namespace tandem::app
