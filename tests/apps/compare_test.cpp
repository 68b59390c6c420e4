// `tandem compare` and `tandem outage` on a small simulated drive: end to end
// (report, metrics.json and KML produced and parsed), no withheld GNSS epoch
// ever reaches an estimator, the study does not depend on the thread count, and
// the usage errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../eval/python_check.h"
#include "commands/compare_command.h"
#include "commands/outage_study_command.h"
#include "commands/sim_command.h"
#include "tandem/io/gnss_reader.h"

#include "../io/io_test_support.h"
#include "app_test_support.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

using io::testing::readAll;
using io::testing::TempDir;

// 100 s automotive-grade drive (100 Hz IMU, 1 Hz GNSS with velocity), turns at 40-50 s and 70-78 s.
fs::path simulatedCase(const fs::path& dir) {
  return testing::simulateInto(dir, "name: compare\nseed: 7\nstart_time_s: 5000.0\n"
                                       "initial: {lat_deg: 30.5, lon_deg: 114.3, h_m: 20.0, yaw_deg: 10.0, speed_m_s: 0.0}\n"
                                       "imu: {rate_hz: 100, grade: automotive}\n"
                                       "gnss: {rate_hz: 1, lever_arm_m: [1.0, 0.2, -1.2]}\n"
                                       "segments:\n  - {type: static, duration_s: 10}\n"
                                       "  - {type: accelerate, duration_s: 10, speed_m_s: 12}\n"
                                       "  - {type: cruise, duration_s: 20}\n  - {type: turn, duration_s: 10, angle_deg: 90}\n"
                                       "  - {type: cruise, duration_s: 20}\n  - {type: turn, duration_s: 8, angle_deg: -60}\n"
                                       "  - {type: cruise, duration_s: 22}\n");
}

const std::vector<std::string> kOutages = {"5040:5055", "5068:5080"};

bool insideAny(Timestamp t, const std::vector<eval::Interval>& outages) {
  for (const eval::Interval& o : outages) {
    if (o.contains(t)) return true;
  }
  return false;
}

TEST(Compare, EndToEndOnASimulatedDrive) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  const fs::path data = simulatedCase(dir);
  CompareOptions o;
  o.config_path = (data / "config.yaml").string();
  o.reference_path = (data / "truth.csv").string();
  o.outages_at = kOutages;
  o.out_dir = (dir / "out").string();
  o.quiet = true;
  std::ostringstream out, err;
  ASSERT_EQ(compareCommand(o, out, err), 0) << err.str();
  for (const char* f : {"report.md", "metrics.json", "compare_run.json", "tracks.kml", "reference.csv",
                        "gnss_used.csv", "series/ekf.csv", "series/rts.csv", "series/gnss.csv", "series/ins.csv",
                        "errors/rts.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir / "out")) {
    EXPECT_NE(entry.path().extension(), ".tmp") << "left-over temporary " << entry.path();
  }
  const std::string report = readAll(dir / "out" / "report.md");
  EXPECT_NE(report.find("| rts | 2/2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("## Consistency (NEES)"), std::string::npos);
  EXPECT_NE(report.find("| ekf | "), std::string::npos);
  if (estimatorRunnable("batch")) {
    EXPECT_NE(report.find("| batch | 2/2 |"), std::string::npos) << report;
  } else {
    EXPECT_NE(report.find("**batch**: not available yet"), std::string::npos);
  }
  EXPECT_NE(out.str().find("report:  "), std::string::npos) << out.str();
  if (!test::havePython()) GTEST_SKIP() << "/usr/bin/python3 not available: KML/JSON parse checks skipped";
  std::string check;
  EXPECT_EQ(test::checkOutputs("kml '" + (dir / "out" / "tracks.kml").string() + "'", &check), 0) << check;
  EXPECT_NE(check.find("ok placemarks="), std::string::npos) << check;
  EXPECT_EQ(test::checkOutputs("json '" + (dir / "out" / "metrics.json").string() +
                                   "' outage_max_h_rms_m,aided_pos_rms_h_m,outages,run_time_s,whole,aided",
                               &check),
            0)
      << check;
  EXPECT_NE(check.find("ok objects=gnss,ins,ekf,rts"), std::string::npos) << check;
  // With matplotlib the plots are made and listed in the report; without it the CLI says so.
  const bool plotted = fs::exists(dir / "out" / "plots" / "index.txt");
  if (plotted) {
    EXPECT_TRUE(fs::exists(dir / "out" / "plots" / "map.png"));
    EXPECT_TRUE(fs::exists(dir / "out" / "plots" / "outage_errors.png"));
    EXPECT_NE(report.find("![plots/errors_rts.png]"), std::string::npos);
  } else {
    EXPECT_NE(err.str().find("plots skipped"), std::string::npos) << err.str();
  }
}

// The withheld epochs are altered (500 m north, velocity off by 3 m/s): with the
// outages withheld every trajectory is bit-identical to the unaltered run, and
// no estimator reports having used an epoch inside an outage.
TEST(Compare, WithheldEpochsNeverReachAnyEstimator) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  const fs::path data = simulatedCase(dir);
  auto original = io::readGnssI2nav((data / "gnss.txt").string());
  ASSERT_TRUE(original.ok());
  std::vector<eval::Interval> outages;
  for (const std::string& s : kOutages) outages.push_back(eval::parseAbsoluteOutage(s).value());
  std::vector<GnssEpoch> altered = original.value();
  std::size_t changed = 0;
  for (GnssEpoch& e : altered) {
    if (!insideAny(e.t, outages)) continue;
    e.p_llh.x() += 500.0 / 6.4e6;
    e.v_n.x() += 3.0;
    ++changed;
  }
  ASSERT_GT(changed, 20u);
  ASSERT_TRUE(io::writeGnssI2nav((data / "gnss_altered.txt").string(), altered).ok());
  std::string config = readAll(data / "config.yaml");
  config.replace(config.find("gnss.txt"), 8, "gnss_altered.txt");
  std::ofstream(data / "config_altered.yaml") << config;

  const std::vector<std::string> names = resolveEstimators({"all"}).value();
  const auto run = [&](const std::string& cfg, const std::vector<std::string>& at) {
    auto c = loadCompareCase((data / cfg).string(), "", at);
    EXPECT_TRUE(c.ok());
    auto outputs = runComparison(c.value(), names, true, nullptr, "");
    EXPECT_TRUE(outputs.ok()) << outputs.error().message;
    return std::make_pair(std::move(c).value(), std::move(outputs).value());
  };
  const auto [case_a, a] = run("config.yaml", kOutages);
  const auto [case_b, b] = run("config_altered.yaml", kOutages);
  EXPECT_EQ(case_a.withheld.size(), changed);
  ASSERT_EQ(a.size(), names.size());
  ASSERT_EQ(b.size(), names.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const eval::EstimatedTrajectory& ta = a[k].trajectory;
    const eval::EstimatedTrajectory& tb = b[k].trajectory;
    ASSERT_EQ(ta.states.size(), tb.states.size()) << ta.name;
    // The filter family, ins and gnss are bit-identical; the Ceres smoothers are
    // reproducible only to rounding (their last bits follow the heap layout, which
    // the other file name changes), so the bound is 1 um, 1 um/s, 1 nrad: far
    // below what one leaked epoch 500 m off does (the check further down).
    double dp = 0.0, dv = 0.0, dq = 0.0;
    for (std::size_t i = 0; i < ta.states.size(); ++i) {
      ASSERT_EQ(ta.states[i].t, tb.states[i].t);
      dp = std::max(dp, (ta.states[i].p_llh - tb.states[i].p_llh).head<2>().norm() * 6.4e6);
      dp = std::max(dp, std::abs(ta.states[i].p_llh.z() - tb.states[i].p_llh.z()));
      dv = std::max(dv, (ta.states[i].v_eb_n - tb.states[i].v_eb_n).norm());
      dq = std::max(dq, ta.states[i].q_n_b.angularDistance(tb.states[i].q_n_b));
    }
    EXPECT_LT(dp, 1e-6) << ta.name << ": a withheld epoch leaked";
    EXPECT_LT(dv, 1e-6) << ta.name;
    EXPECT_LT(dq, 1e-9) << ta.name;
    const bool ceres = ta.name == "window" || ta.name == "window_rt" || ta.name == "batch";
    if (!ceres) {
      EXPECT_EQ(dp + dv + dq, 0.0) << ta.name << " should be bit-identical";
    }
    for (const Timestamp t : a[k].gnss_used) EXPECT_FALSE(insideAny(t, outages)) << ta.name << " used " << t.seconds();
    if (ta.name != "ins") {
      EXPECT_GT(a[k].gnss_used.size(), 50u) << ta.name;
    }
  }
  // The alteration matters when the epochs are not withheld (the check above is not vacuous).
  const auto [case_c, c] = run("config_altered.yaml", {});
  const auto [case_d, d] = run("config.yaml", {});
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c[k].trajectory.name == "ins") continue;
    double largest = 0.0;
    for (std::size_t i = 0; i < c[k].trajectory.states.size(); ++i) {
      largest = std::max(largest, (c[k].trajectory.states[i].p_llh - d[k].trajectory.states[i].p_llh).norm());
    }
    EXPECT_GT(largest * 6.4e6, 10.0) << c[k].trajectory.name << ": the altered epochs should move it when used";
  }
}

TEST(Compare, OutageStudyDoesNotDependOnTheThreadCount) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  const fs::path data = simulatedCase(dir);
  auto c = loadCompareCase((data / "config.yaml").string(), "", {});
  ASSERT_TRUE(c.ok()) << c.error().message;
  auto ref = loadReference("", c.value());
  ASSERT_TRUE(ref.ok());
  OutageStudyOptions o;
  o.lengths_s = {5.0, 15.0};
  o.runs = 3;
  o.margin_start_s = 15.0;
  std::vector<std::string> names = {"gnss", "ekf", "rts"};
  if (estimatorRunnable("batch")) names.push_back("batch");
  o.threads = 1;
  auto one = runOutageStudy(c.value(), ref.value(), names, o, nullptr);
  o.threads = 3;
  auto three = runOutageStudy(c.value(), ref.value(), names, o, nullptr);
  ASSERT_TRUE(one.ok() && three.ok());
  ASSERT_EQ(one.value().results.size(), 2u * 3u * names.size());
  ASSERT_EQ(one.value().results.size(), three.value().results.size());
  for (std::size_t k = 0; k < one.value().results.size(); ++k) {
    const eval::PlacementResult& r1 = one.value().results[k];
    const eval::PlacementResult& r3 = three.value().results[k];
    EXPECT_EQ(r1.estimator, r3.estimator);
    EXPECT_EQ(r1.placement.interval.t0, r3.placement.interval.t0);
    EXPECT_EQ(r1.covered, r3.covered);
    if (r1.estimator == "batch") {
      EXPECT_NEAR(r1.max_h_m, r3.max_h_m, 1e-6) << "placement " << k;  // Ceres: to rounding
    } else {
      EXPECT_EQ(r1.max_h_m, r3.max_h_m) << "placement " << k;  // bit-identical
    }
    EXPECT_TRUE(r1.covered) << r1.estimator << " at " << r1.placement.interval.t0.seconds();
  }
  const auto& s = one.value().summary;
  ASSERT_EQ(s.size(), 2u * names.size());
  // Longer outages bridge worse, and the smoother beats the filter at the median.
  const std::size_t n = names.size();
  EXPECT_GT(s[n].median_m, s[0].median_m);          // gnss 15 s vs 5 s
  EXPECT_LT(s[n + 2].median_m, s[n + 1].median_m);  // rts < ekf at 15 s
}

TEST(Compare, UsageErrors) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  const fs::path data = simulatedCase(dir);
  CompareOptions o;
  o.config_path = (data / "config.yaml").string();
  o.out_dir = (dir / "out").string();
  o.quiet = true;
  std::ostringstream out, err;
  o.estimators = {"kalman"};
  EXPECT_EQ(compareCommand(o, out, err), 2);
  EXPECT_NE(err.str().find("unknown estimator 'kalman'"), std::string::npos) << err.str();
  if (!estimatorRunnable("batch")) {
    o.estimators = {"batch"};
    EXPECT_EQ(compareCommand(o, out, err), 2);
    EXPECT_NE(err.str().find("'batch' is not available yet"), std::string::npos) << err.str();
  }
  o.estimators = {"ekf"};
  o.periodic_outages = "10:20";
  EXPECT_EQ(compareCommand(o, out, err), 2);
  EXPECT_NE(err.str().find("START:LENGTH:PERIOD"), std::string::npos) << err.str();
  OutageStudyOptions s;
  s.config_path = o.config_path;
  s.estimators = {"ins"};
  EXPECT_EQ(outageStudyCommand(s, out, err), 2);
  EXPECT_NE(err.str().find("ins has no GNSS to lose"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
}

TEST(Compare, WithoutPythonTheNumbersAreStillWritten) {
  const TempDir tmp;
  const fs::path& dir = tmp.path();
  const fs::path data = simulatedCase(dir);
  ::setenv("TANDEM_PYTHON", "/nonexistent/python3", 1);
  CompareOptions o;
  o.config_path = (data / "config.yaml").string();
  o.estimators = {"ekf", "rts"};
  o.outages_at = kOutages;
  o.out_dir = (dir / "out").string();
  o.quiet = true;
  std::ostringstream out, err;
  const int code = compareCommand(o, out, err);
  ::unsetenv("TANDEM_PYTHON");
  ASSERT_EQ(code, 0) << err.str();
  EXPECT_NE(err.str().find("plots skipped"), std::string::npos) << err.str();
  EXPECT_TRUE(fs::exists(dir / "out" / "metrics.json"));
  const std::string report = readAll(dir / "out" / "report.md");
  EXPECT_NE(report.find("plots skipped"), std::string::npos);
  // Without --reference the input's own GNSS epochs are the reference (withheld ones score the outages).
  EXPECT_NE(report.find("the fixed GNSS epochs of the input"), std::string::npos);
  EXPECT_NE(report.find("| rts | 2/2 |"), std::string::npos) << report;
}

}  // namespace
}  // namespace tandem::app
