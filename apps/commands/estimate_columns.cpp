#include "commands/estimate_columns.h"

#include <cmath>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"

namespace tandem::app {

const std::vector<std::string>& estimateColumnNames() {
  static const std::vector<std::string> names = {
      "std_n_m", "std_e_m", "std_d_m", "std_vn_m_s", "std_ve_m_s", "std_vd_m_s",
      "std_roll_deg", "std_pitch_deg", "std_yaw_deg",
      "gyro_bias_x_deg_h", "gyro_bias_y_deg_h", "gyro_bias_z_deg_h",
      "accel_bias_x_mgal", "accel_bias_y_mgal", "accel_bias_z_mgal",
      "gyro_scale_x_ppm", "gyro_scale_y_ppm", "gyro_scale_z_ppm",
      "accel_scale_x_ppm", "accel_scale_y_ppm", "accel_scale_z_ppm"};
  return names;
}

namespace {

// The columns (`out` resized) with rpy = eulerFromQuat(state.nav.q_n_b).
void estimateColumns(const ins::FullState& state, const EstimateSpread& P, const Eigen::Vector3d& rpy,
                     std::vector<double>& out) {
  out.resize(estimateColumnNames().size());
  for (int i = 0; i < 6; ++i) out[i] = std::sqrt(P.pos_vel_var[i]);
  const Eigen::Matrix3d J = eulerJacobianLeft(state.nav.q_n_b, rpy);
  const Eigen::Matrix3d P_euler = J * P.P_att * J.transpose();
  for (int i = 0; i < 3; ++i) out[6 + i] = std::sqrt(P_euler(i, i)) * units::kRadToDeg;
  const ekf::SensorErrors& s = state.sensors;
  for (int i = 0; i < 3; ++i) {
    out[9 + i] = s.gyro_bias[i] / units::kDegPerHourToRadPerSec;
    out[12 + i] = s.accel_bias[i] / units::kMilliGalToMPerSec2;
    out[15 + i] = s.gyro_scale[i] / units::kPpm;
    out[18 + i] = s.accel_scale[i] / units::kPpm;
  }
}

}  // namespace

void writeEstimate(io::TrajectoryWriter& writer, const ins::FullState& state,
                   const Eigen::Matrix<double, ekf::kNavDim, ekf::kNavDim>& P_nav, std::vector<double>& extra) {
  writeEstimate(writer, state, EstimateSpread::of(P_nav), extra);
}

void writeEstimate(io::TrajectoryWriter& writer, const ins::FullState& state, const EstimateSpread& spread,
                   std::vector<double>& extra) {
  const Eigen::Vector3d rpy = eulerFromQuat(state.nav.q_n_b);
  estimateColumns(state, spread, rpy, extra);
  writer.write(state.nav, rpy, extra);
}

}  // namespace tandem::app
