#pragma once
// Text of the comparison outputs: metrics.json (one object per estimator name),
// report.md (Markdown tables) and compare_run.json (what the plot script needs:
// time origin, outages, estimators and their colours, file names).
//
// metrics.json, per estimator (SI, lengths in m, angles in deg, times in s on
// the input's time scale; NaN is written as null):
//   run_time_s, outages_scored, outage_max_h_rms_m, aided_pos_rms_h_m,
//   outages: [{t0, t1, covered, epochs, max_h_m}],
//   whole / aided / each outage: {epochs, pos_rms_ned_m, pos_max_ned_m, h_rms_m, h_max_m,
//     vel_rms_ned_m_s (truth reference), rpy_rms_deg (truth), nees_mean, nees_position_mean,
//     nees_fraction_inside_95}.
#include <string>
#include <vector>

#include "tandem/eval/metrics.h"

namespace tandem::eval {

struct ReportEstimator {
  EstimatorMetrics metrics;
  std::string description;   // one line: what the estimator is
  std::string summary;       // one line: what happened in its run
  std::string color;         // "#rrggbb", shared by the plots and the KML
  bool has_std = false;      // covariance (series carry 1-sigma columns)
  bool has_sensors = false;  // estimated sensor errors
  bool at_antenna = false;
  bool causal = true;        // uses past measurements only (a real-time estimator)
};

struct ReportContext {
  std::string title;
  std::string config_path;
  std::vector<std::string> inputs;          // files read
  std::string reference;                     // Reference::description
  bool reference_is_truth = false;
  double time_origin_s = 0.0;                // first GNSS epoch (outage schedule origin)
  std::vector<Interval> outages;
  std::string outage_spec;                   // as the user gave it
  std::size_t gnss_total = 0, gnss_withheld = 0;
  std::vector<ReportEstimator> estimators;   // in registry order
  std::vector<std::pair<std::string, std::string>> unavailable;  // name, reason
  std::vector<std::string> plots;            // file names relative to the report
  std::string kml;                           // file name relative to the report ("" = none)
  std::string plot_note;                     // e.g. why the plots are missing
  std::vector<std::string> warnings;         // input plausibility (also printed on stderr)
};

std::string metricsJson(const ReportContext& context);
std::string reportMarkdown(const ReportContext& context);
std::string runJson(const ReportContext& context);

}  // namespace tandem::eval
