// Slow (label `slow`): `tandem sim data/scenarios/calib_static_1h.yaml` ->
// `tandem calib allan`: white noise within 10 % of the truth on a 1 h, 100 Hz
// log of the automotive preset with a flicker bias; the bias-instability and
// Gauss-Markov readings are printed next to the injected figures.
#include <cstdio>

#include "sim_calib_support.h"

namespace tandem::testing {
namespace {

TEST(SimCalibSlow, StaticHourAllan) {
  const TempDir dir;
  const SimCalibRun run = simThenCalib(
      dir, std::string(TANDEM_SOURCE_DIR) + "/data/scenarios/calib_static_1h.yaml", "allan.yaml",
      " --no-plot");
  ASSERT_TRUE(run.report.IsDefined());
  const YAML::Node& n = run.truth["noise"];
  for (int a = 0; a < 3; ++a) {
    const double arw = at(run.report["arw_deg_sqrt_h"], a), arw_true = at(n["arw_deg_sqrt_h"], a);
    const double vrw = at(run.report["vrw_m_s_sqrt_h"], a), vrw_true = at(n["vrw_m_s_sqrt_h"], a);
    std::printf("[figure] static 1 h automotive axis %c: ARW %.4f vs %.4f deg/sqrt(h) (%+.1f %%), "
                "VRW %.5f vs %.5f m/s/sqrt(h) (%+.1f %%); gyro BI %.3f deg/h (%s; injected flicker "
                "B %.3f, GM %.3f), accel BI %.2f mGal (%s; flicker %.2f, GM %.2f)\n",
                "xyz"[a], arw, arw_true, 100 * (arw / arw_true - 1), vrw, vrw_true,
                100 * (vrw / vrw_true - 1), at(run.report["gyro_bias_instability_deg_h"], a),
                run.report["status"]["gyro_bias_instability"][a].as<std::string>().c_str(),
                at(n["gyro_bias_instability_deg_h"], a), at(n["gyro_gauss_markov_std_deg_h"], a),
                at(run.report["accel_bias_instability_mgal"], a),
                run.report["status"]["accel_bias_instability"][a].as<std::string>().c_str(),
                at(n["accel_bias_instability_mgal"], a), at(n["accel_gauss_markov_std_mgal"], a));
    EXPECT_NEAR(arw / arw_true, 1.0, 0.10);
    EXPECT_NEAR(vrw / vrw_true, 1.0, 0.10);
  }
}

}  // namespace
}  // namespace tandem::testing
