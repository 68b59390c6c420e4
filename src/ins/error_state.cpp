#include "tandem/ins/error_state.h"

#include "tandem/core/perturbation.h"
#include "tandem/geodesy/earth.h"

namespace tandem::ins {

FullState applyCorrection(const FullState& nominal, const StateVector& dx) {
  FullState out = nominal;
  out.nav.p_llh = geodesy::llhPlusNed(nominal.nav.p_llh, dx.segment<3>(kPos));
  out.nav.v_eb_n += dx.segment<3>(kVel);
  out.nav.q_n_b = attitudePlus(nominal.nav.q_n_b, Eigen::Vector3d(dx.segment<3>(kAtt)));
  out.sensors.gyro_bias += dx.segment<3>(kBg);
  out.sensors.accel_bias += dx.segment<3>(kBa);
  out.sensors.gyro_scale += dx.segment<3>(kSg);
  out.sensors.accel_scale += dx.segment<3>(kSa);
  return out;
}

StateVector stateDifference(const FullState& a, const FullState& b) {
  StateVector dx;
  dx.segment<3>(kPos) = geodesy::nedFromLlhDelta(b.nav.p_llh, a.nav.p_llh);
  dx.segment<3>(kVel) = a.nav.v_eb_n - b.nav.v_eb_n;
  dx.segment<3>(kAtt) = attitudeMinus(a.nav.q_n_b, b.nav.q_n_b);
  dx.segment<3>(kBg) = a.sensors.gyro_bias - b.sensors.gyro_bias;
  dx.segment<3>(kBa) = a.sensors.accel_bias - b.sensors.accel_bias;
  dx.segment<3>(kSg) = a.sensors.gyro_scale - b.sensors.gyro_scale;
  dx.segment<3>(kSa) = a.sensors.accel_scale - b.sensors.accel_scale;
  return dx;
}

bool isFinite(const FullState& s) {
  const NavState& n = s.nav;
  const imu::SensorErrors& e = s.sensors;
  return n.p_llh.allFinite() && n.v_eb_n.allFinite() && n.q_n_b.coeffs().allFinite() && e.gyro_bias.allFinite() &&
         e.accel_bias.allFinite() && e.gyro_scale.allFinite() && e.accel_scale.allFinite();
}

}  // namespace tandem::ins
