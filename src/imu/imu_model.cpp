#include "tandem/imu/imu_model.h"

#include <algorithm>

#include "tandem/core/units.h"

namespace tandem::imu {
namespace {

using units::kDegPerHourToRadPerSec;
using units::kDegPerSqrtHourToRadPerSqrtSec;
using units::kDegToRad;
using units::kMicroGToMPerSec2;
using units::kMPerSecPerSqrtHourToMPerSecPerSqrtSec;
using units::kPpm;

// One row of docs/imu-grades.md, in datasheet units.
struct GradeFigures {
  double arw_deg_sqrt_h;
  double vrw_m_s_sqrt_h;
  double gyro_turn_on_deg_h;
  double accel_turn_on_ug;
  double gyro_instability_deg_h;
  double accel_instability_ug;
  double corr_time_s;
  double gyro_rrw_deg_h_sqrt_h;
  double accel_rrw_ug_sqrt_s;
  double gyro_scale_ppm;
  double accel_scale_ppm;
  double misalignment_deg;
};

GradeFigures figures(ImuGrade grade) {
  switch (grade) {
    case ImuGrade::kConsumer:
      return {0.30, 0.14, 1080.0, 15000.0, 10.0, 100.0, 300.0, 8.0, 7.0, 5000.0, 5000.0, 0.5};
    case ImuGrade::kLegacyConsumer:
      return {3.0, 0.12, 1800.0, 50000.0, 200.0, 2000.0, 300.0, 60.0, 20.0, 5000.0, 5000.0, 0.5};
    case ImuGrade::kAutomotive:
      return {0.15, 0.037, 50.0, 5000.0, 2.0, 30.0, 1000.0, 2.0, 2.0, 1000.0, 1000.0, 0.05};
    case ImuGrade::kTactical:
    default:
      return {0.07, 0.03, 1.0, 300.0, 0.35, 50.0, 3600.0, 0.05, 0.5, 100.0, 300.0, 0.005};
  }
}

constexpr double kEstimatorCorrTime = 36000.0;  // [s]: 10 h

}  // namespace

std::optional<ImuGrade> gradeFromString(const std::string& name) {
  if (name == "consumer" || name == "mems_consumer") return ImuGrade::kConsumer;
  if (name == "legacy_consumer") return ImuGrade::kLegacyConsumer;
  if (name == "automotive" || name == "industrial" || name == "mems") return ImuGrade::kAutomotive;
  if (name == "tactical") return ImuGrade::kTactical;
  return std::nullopt;
}

const char* gradeName(ImuGrade grade) {
  switch (grade) {
    case ImuGrade::kConsumer: return "consumer";
    case ImuGrade::kLegacyConsumer: return "legacy_consumer";
    case ImuGrade::kAutomotive: return "automotive";
    case ImuGrade::kTactical: return "tactical";
  }
  return "unknown";
}

ImuErrorModel errorModelPreset(ImuGrade grade) {
  const GradeFigures f = figures(grade);
  const Eigen::Vector3d one = Eigen::Vector3d::Ones();
  ImuErrorModel m;
  m.arw = one * f.arw_deg_sqrt_h * kDegPerSqrtHourToRadPerSqrtSec;
  m.vrw = one * f.vrw_m_s_sqrt_h * kMPerSecPerSqrtHourToMPerSecPerSqrtSec;
  m.gyro_turn_on_std = one * f.gyro_turn_on_deg_h * kDegPerHourToRadPerSec;
  m.accel_turn_on_std = one * f.accel_turn_on_ug * kMicroGToMPerSec2;
  m.gyro_gm_std = one * f.gyro_instability_deg_h * kDegPerHourToRadPerSec;
  m.accel_gm_std = one * f.accel_instability_ug * kMicroGToMPerSec2;
  m.gm_corr_time = f.corr_time_s;
  m.gyro_rrw = one * f.gyro_rrw_deg_h_sqrt_h * kDegPerHourToRadPerSec / units::kSqrtSecondsPerHour;
  m.accel_rrw = one * f.accel_rrw_ug_sqrt_s * kMicroGToMPerSec2;
  m.gyro_scale_std = one * f.gyro_scale_ppm * kPpm;
  m.accel_scale_std = one * f.accel_scale_ppm * kPpm;
  m.gyro_misalignment_std = f.misalignment_deg * kDegToRad;
  m.accel_misalignment_std = f.misalignment_deg * kDegToRad;
  return m;
}

ImuNoise noisePreset(ImuGrade grade) { return noiseFromErrorModel(errorModelPreset(grade)); }

ImuNoise noiseFromErrorModel(const ImuErrorModel& m) {
  ImuNoise n;
  n.arw = m.arw;
  n.vrw = m.vrw;
  n.corr_time = driftCorrTime(m.gm_corr_time);
  // One state per bias: constant turn-on part + Gauss-Markov instability + random walk. The prior is
  // the sum of the first two; the drift is a Gauss-Markov process of correlation time tau whose
  // driving density matches the truth's short-term drift (driftNoise); its stationary std
  // sqrt(q tau / 2) overstates the long-term wander (conservative).
  const Eigen::Vector3d gm_tau = Eigen::Vector3d::Constant(m.gm_corr_time);
  n.gyro_bias_std = driftNoise(m.gyro_gm_std, gm_tau, m.gyro_rrw, n.corr_time);
  n.accel_bias_std = driftNoise(m.accel_gm_std, gm_tau, m.accel_rrw, n.corr_time);
  n.gyro_bias_initial_std = (m.gyro_turn_on_std.array().square() + m.gyro_gm_std.array().square()).sqrt();
  n.accel_bias_initial_std = (m.accel_turn_on_std.array().square() + m.accel_gm_std.array().square()).sqrt();
  // Scale factors are constants in the error model: prior std as given, and a drift of a tenth of it
  // per sqrt(tau) (a random constant up to a small floor, so that both estimators keep a finite weight).
  n.gyro_scale_initial_std = m.gyro_scale_std;
  n.accel_scale_initial_std = m.accel_scale_std;
  n.gyro_scale_std = kScaleDriftFraction * m.gyro_scale_std;
  n.accel_scale_std = kScaleDriftFraction * m.accel_scale_std;
  return n;
}

double driftCorrTime(double gm_corr_time) { return std::max(gm_corr_time, kEstimatorCorrTime); }

Eigen::Vector3d driftNoise(const Eigen::Vector3d& gm_std, const Eigen::Vector3d& gm_corr_time,
                           const Eigen::Vector3d& rrw, double corr_time) {
  const Eigen::Array3d q = 2.0 * gm_std.array().square() / gm_corr_time.array() + rrw.array().square();
  return Eigen::Vector3d((q * corr_time / 2.0).sqrt());
}

Eigen::Matrix<double, 12, 1> initialSensorStd(const ImuNoise& n) {
  Eigen::Matrix<double, 12, 1> s;
  s << n.gyro_bias_initial_std.value_or(n.gyro_bias_std), n.accel_bias_initial_std.value_or(n.accel_bias_std),
      n.gyro_scale_initial_std.value_or(n.gyro_scale_std), n.accel_scale_initial_std.value_or(n.accel_scale_std);
  return s;
}

}  // namespace tandem::imu
