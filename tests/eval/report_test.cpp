// metrics.json (parsed with Python's json module), report.md tables, compare_run.json.
#include "tandem/eval/report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "python_check.h"

namespace tandem::eval {
namespace {

ReportContext sampleContext() {
  ReportContext c;
  c.title = "unit \"test\"";
  c.config_path = "cfg.yaml";
  c.reference = "truth";
  c.reference_is_truth = true;
  c.time_origin_s = 1000.0;
  c.outages = {{Timestamp::fromSeconds(1010.0), Timestamp::fromSeconds(1020.0)},
               {Timestamp::fromSeconds(1030.0), Timestamp::fromSeconds(1040.0)}};
  c.gnss_total = 100;
  c.gnss_withheld = 20;
  EstimatorMetrics ekf;
  ekf.name = "ekf";
  ekf.has_velocity = ekf.has_attitude = ekf.has_nees = true;
  ekf.run_time_s = 1.5;
  ekf.whole.stats.count = 10;
  ekf.whole.stats.horizontal_rms = 0.5;
  ekf.whole.nees_mean = 9.5;
  ekf.whole.nees_epochs = 10;
  ekf.outages.resize(2);
  ekf.outages[0].interval = c.outages[0];
  ekf.outages[0].covered = true;
  ekf.outages[0].part.stats.count = 3;
  ekf.outages[0].part.stats.horizontal_max = 3.25;
  ekf.outages[1].interval = c.outages[1];  // not covered
  ekf.outages_scored = 1;
  ekf.outage_max_h_rms_m = 3.25;
  ekf.aided_pos_rms_h_m = 0.02;
  EstimatorMetrics gnss = ekf;
  gnss.name = "gnss";
  gnss.has_nees = gnss.has_attitude = gnss.has_velocity = false;
  gnss.outage_max_h_rms_m = kNaN;
  gnss.outages_scored = 0;
  gnss.outages[0].covered = false;
  c.estimators = {{gnss, "GNSS only", "", "#7f7f7f", false, false, true}, {ekf, "filter", "ran", "#1f77b4", true, true, false}};
  c.unavailable = {{"batch", "not built"}};
  c.plots = {"plots/map.png"};
  c.kml = "tracks.kml";
  return c;
}

TEST(Report, MetricsJsonHasOneObjectPerEstimatorWithTheRequiredKeys) {
  const ReportContext c = sampleContext();
  const std::string json = metricsJson(c);
  EXPECT_NE(json.find("\"outage_max_h_rms_m\": null"), std::string::npos) << json;  // NaN -> null
  EXPECT_NE(json.find("\"max_h_m\": 3.25"), std::string::npos) << json;
  EXPECT_NE(json.find("\"t0\": 1010"), std::string::npos) << json;
  if (!test::havePython()) GTEST_SKIP() << "/usr/bin/python3 not available";
  const auto path = std::filesystem::temp_directory_path() / ("tandem_metrics_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << json;
  std::string out;
  EXPECT_EQ(test::checkOutputs("json '" + path.string() +
                                   "' outage_max_h_rms_m,aided_pos_rms_h_m,outages,run_time_s,whole,aided,in_outages",
                               &out),
            0)
      << out;
  EXPECT_NE(out.find("ok objects=gnss,ekf"), std::string::npos) << out;
  std::ofstream(path) << runJson(c);
  EXPECT_EQ(test::checkOutputs("json '" + path.string() + "' ''", &out), 1) << out;  // valid JSON, arrays inside
  EXPECT_EQ(out.find("Expecting"), std::string::npos) << out;                      // ... but it parsed
  std::filesystem::remove(path);
}

TEST(Report, MarkdownHasTheTables) {
  const std::string md = reportMarkdown(sampleContext());
  EXPECT_NE(md.find("| ekf | 1/2 | 3.250 | 0.020 | 0.500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gnss | 0/2 | – |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 10.0–20.0 | not covered | 3.250 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | 30.0–40.0 | not covered | not covered |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ekf | 10 | 9.500 |"), std::string::npos) << md;  // NEES row, truth reference
  EXPECT_NE(md.find("**batch**: not available yet — not built"), std::string::npos) << md;
  EXPECT_NE(md.find("![plots/map.png](plots/map.png)"), std::string::npos) << md;
  EXPECT_NE(md.find("20 of 100 GNSS epochs withheld"), std::string::npos) << md;
}

}  // namespace
}  // namespace tandem::eval

namespace tandem::eval {
namespace {

// Nothing scored (no fixed GNSS epoch, no reference): the report shows "–" where metrics.json has null,
// never "0.000" (issue 13, item 11); the warnings are listed.
TEST(Report, NothingScoredShowsDashesAsTheJsonHasNulls) {
  ReportContext c;
  c.title = "t";
  ReportEstimator e;
  e.metrics.name = "ekf";
  c.estimators.push_back(e);
  c.warnings = {"nothing scored: no fixed epoch"};
  const std::string md = reportMarkdown(c);
  const std::size_t row = md.find("| ekf | 0/0 |");
  ASSERT_NE(row, std::string::npos) << md;
  const std::string line = md.substr(row, md.find('\n', row) - row);
  EXPECT_EQ(line.find("0.000"), std::string::npos) << line;
  EXPECT_NE(line.find("| – | – | – | – |"), std::string::npos) << line;
  EXPECT_NE(md.find("## Warnings\n\n- nothing scored: no fixed epoch"), std::string::npos) << md;
  const std::string json = metricsJson(c);
  EXPECT_NE(json.find("\"h_rms_m\": null"), std::string::npos) << json;
  EXPECT_NE(runJson(c).find("nothing scored"), std::string::npos);
}

}  // namespace
}  // namespace tandem::eval
