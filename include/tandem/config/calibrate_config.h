#pragma once
// The `calibrate:` section of a Tandem run config (issue 12; all keys optional):
//   calibrate:
//     time_offset: false        # estimate imu.time_offset_s (batch and ekf)
//     lever_arm: false          # estimate gnss.lever_arm_m (batch and ekf)
//     mounting: false           # estimate ekf.nhc_mounting_rpy_deg (the frame the NHC holds in; ekf only)
//     time_offset_std_s: 0.2    # prior 1-sigma about imu.time_offset_s
//     lever_arm_std_m: 1.0      # prior 1-sigma per axis about gnss.lever_arm_m
//     mounting_std_deg: 5.0     # prior 1-sigma per axis about ekf.nhc_mounting_rpy_deg
// Each estimate starts from (and its prior is centred on) the config's own value.
// Read and checked by loadRunConfig (RunConfig::calibrate, io/config.h); errors
// name the config file and line. The KF-GINS dialect has no such section.

namespace tandem::config {

struct CalibrateConfig {
  bool time_offset = false;
  bool lever_arm = false;
  bool mounting = false;
  double time_offset_std = 0.2;                       // [s]
  double lever_arm_std = 1.0;                         // [m]
  double mounting_std = 5.0 * 0.017453292519943295;   // [rad]
  bool any() const { return time_offset || lever_arm || mounting; }
};

}  // namespace tandem::config
