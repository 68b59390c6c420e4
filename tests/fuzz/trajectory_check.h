#pragma once
// The promises of a successful trajectory read (trajectory_io.h), for the fuzz targets.
#include "fuzz_support.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::fuzz {

inline void checkTrajectory(const io::Trajectory& trajectory) {
  for (std::size_t k = 0; k < trajectory.rows.size(); ++k) {
    const NavState& s = trajectory.rows[k].state;
    expect(s.p_llh.allFinite() && s.v_eb_n.allFinite() && s.q_n_b.coeffs().allFinite(),
           "non-finite trajectory state");
    expect(trajectory.rows[k].extra.size() == trajectory.extra_names.size(),
           "extra values do not match the extra columns");
    if (k > 0) expect(trajectory.rows[k - 1].state.t < s.t, "trajectory times not increasing");
  }
}

}  // namespace tandem::fuzz
