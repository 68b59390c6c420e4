#pragma once
// IMU logs of calibration experiments with known errors: a long static log,
// single-axis rate-table sequences and multi-position static tests, at a site
// fixed on the Earth (latitude, height).
//
// Truth: the body attitude R_n_b(t) is piecewise R_n_b(t0) Exp(a_b theta(t))
// (rotation about a fixed body axis a_b, theta quadratic: constant rate or a
// constant-acceleration ramp). The increments are the integrals over each
// sample interval of
//   w_ib_b = a_b dtheta/dt + R_b_n(t) w_ie_n      (table rate + Earth rate,
//                                                 Groves 2013, eq. 2.123)
//   f_ib_b = -R_b_n(t) g_n                        (normal gravity, geodesy)
// the first term in closed form, the others by 5-point Gauss-Legendre per
// sample (the integrand turns by < 1 deg per sample: exact to rounding).
//
// Errors: imu::ImuErrorModel through sim::ImuErrorInjector (its seed), plus an
// optional flicker (1/f) bias: the bias instability B of IEEE Std 952-1997,
// realised as a bank of first-order Gauss-Markov processes with correlation
// times T_k = tau_lo 2^k <= tau_hi, each of std B sqrt(ln 2 / pi). Their
// one-sided PSD sums to B^2 / (pi f) (the flicker PSD of IEEE 952, two-sided
// B^2 / (2 pi f)), whose Allan deviation is flat at sqrt(2 ln 2 / pi) B = 0.664 B
// within 5 % for tau in [10 tau_lo, tau_hi / 10] (tested against the exact
// Gauss-Markov Allan variance). Draw order per sample: component k
// = 0.., gyro x y z then accel x y z, on its own random stream (seed, "FLK").
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "tandem/core/time.h"
#include "tandem/imu/imu_model.h"
#include "tandem/imu/imu_sample.h"

namespace tandem::sim {

struct FlickerBias {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // B [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // B [m/s^2]
  double tau_lo = 1.0;                              // [s]
  double tau_hi = 1.0e5;                            // [s]
};

struct CalibrationErrors {
  imu::ImuErrorModel model;  // all zero: the exact increments
  FlickerBias flicker;
  std::uint64_t seed = 1;
};

struct CalibrationSite {
  double lat = 0.7853981633974483;  // [rad] (45 deg)
  double h = 0.0;                   // ellipsoidal [m]
};

struct LogCommon {
  double rate_hz = 200.0;
  Timestamp start = Timestamp::fromSeconds(1000.0);
  CalibrationSite site;
  CalibrationErrors errors;
};

// What happened when, for tests: steady = static or at constant table rate.
struct LogSegmentTruth {
  Timestamp t0, t1;
  std::string label;
  int axis = -1;      // sensor axis on the table (rate table), else -1
  double rate = 0.0;  // commanded table rate [rad/s]
  bool steady = false;
  Eigen::Matrix3d R_n_b = Eigen::Matrix3d::Identity();  // at t0
};

struct CalibrationLog {
  imu::ImuLog measured;
  std::vector<LogSegmentTruth> segments;
  // The injected constant errors (drawn or exact, from the injector).
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_misalignment = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();
  // Mean over all samples of the total injected bias (turn-on + Gauss-Markov +
  // random walk + flicker): what a calibration over the whole log estimates.
  Eigen::Vector3d gyro_bias_mean = Eigen::Vector3d::Zero();   // [rad/s]
  Eigen::Vector3d accel_bias_mean = Eigen::Vector3d::Zero();  // [m/s^2]
};

// R_n_b with body axis `axis` pointing up (up = true) or down and the next
// axis (cyclically) horizontal at heading `yaw` [rad].
Eigen::Matrix3d attitudeWithAxisVertical(int axis, bool up, double yaw = 0.0);
// The classic six positions: x up, x down, y up, y down, z up, z down.
std::vector<Eigen::Matrix3d> sixPositionAttitudes(double yaw = 0.0);

struct StaticLogOptions {
  LogCommon common;
  double duration_s = 3600.0;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // ZYX of R_n_b [rad]
};
CalibrationLog staticLog(const StaticLogOptions& options);

// For each axis in turn: mounted with that sensor axis along the vertical
// table axis (down or up), lead_s static, then every commanded rate for
// segment_s (the first ramp_s of it a constant-acceleration ramp from the
// previous rate), then a ramp to rest and lead_s static; between axes a
// remount_s re-orientation at constant body rate.
struct RateTableLogOptions {
  LogCommon common;
  std::vector<int> axes = {2};
  std::vector<double> rates;  // commanded [rad/s], the same for every axis
  bool axis_down = true;
  double yaw = 0.0;  // heading of the next axis when mounted [rad]
  double segment_s = 60.0;
  double ramp_s = 2.0;
  double lead_s = 10.0;
  double remount_s = 10.0;
};
CalibrationLog rateTableLog(const RateTableLogOptions& options);

// hold_s static in each attitude, transition_s rotations between them.
struct MultiPositionLogOptions {
  LogCommon common;
  std::vector<Eigen::Matrix3d> attitudes = sixPositionAttitudes();  // R_n_b
  double hold_s = 30.0;
  double transition_s = 5.0;
};
CalibrationLog multiPositionLog(const MultiPositionLogOptions& options);

}  // namespace tandem::sim
