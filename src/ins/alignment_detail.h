#pragma once
// Pieces shared by the alignment methods (alignment.cpp, heading_alignment.cpp).
#include <optional>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/core/result.h"
#include "tandem/imu/imu_sample.h"
#include "tandem/ins/alignment.h"

namespace tandem::ins::detail {

// GNSS velocity of epoch i (its own, or differenced from the neighbours within 3 s).
std::optional<Eigen::Vector3d> gnssVelocity(const std::vector<GnssEpoch>& gnss, std::size_t i);

struct MeanImu {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  double duration = 0.0;
};
// Mean specific force and rate of the samples ending in (t0, t1].
MeanImu meanOver(const imu::ImuLog& log, Timestamp t0, Timestamp t1);

// Heading from the Gaussian-sum yaw estimator (yaw_gsf.h), run from static_end
// over the GNSS epochs until its yaw std is below options.gsf_yaw_std; `partial`
// carries the levelling's results (gyro bias, static duration).
Result<AlignmentResult> alignByYawGsf(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                                      const AlignmentOptions& options, Timestamp static_end,
                                      const Eigen::Vector2d& level, bool levelled, AlignmentResult partial);

}  // namespace tandem::ins::detail
