#pragma once
// Trajectory files: Tandem's output CSV and i2Nav .nav (reference/truth).
//
// Tandem CSV: a header line, then one row per epoch:
//   time_s,lat_deg,lon_deg,h_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg[,extra...]
// yaw in (-180, 180]; extra columns (std, sensor errors) are named by the caller.
// i2Nav .nav: 11 columns  week t lat lon h vN vE vD roll pitch yaw  [-, s, deg, deg, m, m/s x3, deg x3].
//
// Both readers require strictly increasing times; Tandem CSV extras may be nan.
// Precision written: lat/lon 11 decimals of a degree (~1 um), h 5 decimals [m],
// velocity 6 decimals [m/s], angles 9 decimals [deg], time exact (integer ns),
// extras with 6 decimals of their unit (std in m, m/s, deg; sensor errors in deg/h, mGal, ppm).
// .nav rows past the end of the GPS week continue with week + 1.
//
// Writers stream rows into "<path>.tmp" and rename it to <path> in commit():
// a file is written completely or not at all (an uncommitted writer removes
// its temporary file).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tandem/core/nav_state.h"
#include "tandem/core/result.h"

namespace tandem::io {

struct TrajectoryRow {
  NavState state;
  std::vector<double> extra;  // values of the extra columns, if any
};

struct Trajectory {
  std::vector<std::string> extra_names;
  std::vector<TrajectoryRow> rows;
  // .nav: GPS week of the first row; times are seconds of that week (a file
  // crossing a week boundary continues past 604800 s). -1 for Tandem CSV.
  int gps_week = -1;
};

class TrajectoryWriter {
 public:
  enum class Format { kTandemCsv, kI2navNav };

  static Result<TrajectoryWriter> open(const std::string& path, Format format,
                                       std::vector<std::string> extra_names = {},
                                       int gps_week = 0);
  TrajectoryWriter(TrajectoryWriter&&) noexcept;
  TrajectoryWriter& operator=(TrajectoryWriter&&) noexcept;
  ~TrajectoryWriter();

  // extra.size() must equal the number of extra columns (asserted).
  void write(const NavState& state, const std::vector<double>& extra = {});
  // The same with rpy = eulerFromQuat(state.q_n_b) [rad] already at hand (the same text).
  void write(const NavState& state, const Eigen::Vector3d& rpy, const std::vector<double>& extra);
  Status commit();

 private:
  TrajectoryWriter() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a Tandem CSV (extra columns kept by name) or an i2Nav .nav file.
Result<Trajectory> readTandemCsv(const std::string& path);
Result<Trajectory> readI2navNav(const std::string& path);
// Dispatch on content: .nav (11 numeric columns) or Tandem CSV (header line).
Result<Trajectory> readReference(const std::string& path);

}  // namespace tandem::io
