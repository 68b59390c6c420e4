#include "commands/compare_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "commands/compare_outputs.h"
#include "commands/output_paths.h"
#include "tandem/eval/report.h"
#include "tandem/io/gnss_reader.h"
#include "tandem/io/text_file.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<GnssEpoch> fixedOnly(const std::vector<GnssEpoch>& epochs) {
  std::vector<GnssEpoch> out;
  for (const GnssEpoch& e : epochs) {
    if (e.quality <= 1) out.push_back(e);  // RTK fixed, or unflagged (i2Nav)
  }
  return out;
}

std::string leverText(const Eigen::Vector3d& l) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f, %.3f] m", l.x(), l.y(), l.z());
  return buf;
}

void printTable(const std::vector<ScoredEstimator>& scored, std::ostream& out) {
  char line[200];
  std::snprintf(line, sizeof line, "%-10s %9s %22s %18s %14s\n", "estimator", "outages", "RMS of outage max h [m]",
                "aided h RMS [m]", "run time [s]");
  out << line;
  for (const ScoredEstimator& s : scored) {
    const eval::EstimatorMetrics& m = s.metrics;
    const std::string n = std::to_string(m.outages_scored) + "/" + std::to_string(m.outages.size());
    std::snprintf(line, sizeof line, "%-10s %9s %22.3f %18.3f %14.2f\n", m.name.c_str(), n.c_str(),
                  m.outage_max_h_rms_m, m.aided_pos_rms_h_m, m.run_time_s);
    out << line;
  }
}

std::string outageSpecText(const CompareOptions& o) {
  std::string s = o.periodic_outages.empty() ? "" : "--outages " + o.periodic_outages;
  for (const std::string& a : o.outages_at) s += (s.empty() ? "" : " ") + std::string("--outage-at ") + a;
  return s;
}

}  // namespace

Result<CompareCase> loadCompareCase(const std::string& config_path, const std::string& periodic_outages,
                                    const std::vector<std::string>& outages_at) {
  auto config = config::loadRunConfig(config_path);
  if (!config) return config.error();
  if (!config.value().gnss) return fileError(config_path, 0, "compare needs a gnss section");
  auto inputs = loadInputs(config.value());
  if (!inputs) return inputs.error();
  CompareCase c{std::move(config).value(), std::move(inputs).value(), {}, {}, {}};
  c.all_gnss = c.inputs.gnss;
  auto outages = eval::outageIntervals(periodic_outages, outages_at, c.inputs.gnss);
  if (!outages) return outages.error();
  c.outages = std::move(outages).value();
  c.withheld = withholdGnss(c.outages, c.inputs);
  return c;
}

Result<eval::Reference> loadReference(const std::string& path, const CompareCase& c) {
  eval::Reference ref;
  ref.p_b_a_b = c.config.gnss->p_b_a_b;
  const std::string lever = "lever arm " + leverText(ref.p_b_a_b) + " applied to the estimates";
  if (path.empty()) {
    ref.kind = eval::Reference::Kind::kAntenna;
    ref.antenna = fixedOnly(c.all_gnss);
    ref.description = "the fixed GNSS epochs of the input `" + c.config.gnss->file + "` (" +
                      std::to_string(ref.antenna.size()) + "), at the antenna, " + lever +
                      "; the withheld ones score the outages, the others are what the estimators used (a residual, "
                      "not an independent error)";
    return ref;
  }
  if (endsWith(path, ".pos")) {
    auto epochs = io::readRtklibPos(path);
    if (!epochs) return epochs.error();
    ref.kind = eval::Reference::Kind::kAntenna;
    ref.antenna = fixedOnly(epochs.value());
    ref.description = "RTK-fixed (Q=1) epochs of `" + path + "` (" + std::to_string(ref.antenna.size()) + " of " +
                      std::to_string(epochs.value().size()) + "), at the antenna, " + lever;
    if (ref.antenna.empty()) return fileError(path, 0, "no fixed (Q=1) epoch to use as a reference");
    return ref;
  }
  auto truth = io::readReference(path);
  if (truth) {
    ref.kind = eval::Reference::Kind::kTruth;
    for (const io::TrajectoryRow& row : truth.value().rows) ref.states.push_back(row.state);
    ref.description = "truth `" + path + "` (" + std::to_string(ref.states.size()) + " states at the IMU)";
    return ref;
  }
  auto gnss = io::readGnssI2nav(path);
  if (!gnss) return Error{truth.error().message + " (nor is it i2Nav GNSS text: " + gnss.error().message + ")"};
  ref.kind = eval::Reference::Kind::kAntenna;
  ref.antenna = gnss.value();
  ref.description = "GNSS epochs of `" + path + "` (" + std::to_string(ref.antenna.size()) + "), at the antenna, " + lever;
  return ref;
}

Result<std::vector<EstimatorOutput>> runComparison(const CompareCase& c, const std::vector<std::string>& names,
                                                   bool keep_covariance, std::ostream* progress,
                                                   const std::string& progress_label, std::string* start_note) {
  auto setup = filterSetup(c.config, c.inputs);
  if (!setup) return setup.error();
  if (start_note != nullptr) {
    *start_note = "start at " + std::to_string(setup.value().state.nav.t.seconds()) + " s: " + setup.value().how;
  }
  EstimatorContext context{c.config, c.inputs, setup.value(), keep_covariance, progress, progress_label};
  return runEstimators(context, names);
}

namespace {

eval::ReportContext reportContext(const CompareOptions& options, const CompareCase& cc, const eval::Reference& ref,
                                  const std::vector<ScoredEstimator>& scored) {
  eval::ReportContext ctx;
  ctx.title = "tandem compare: " + options.config_path;
  ctx.config_path = options.config_path;
  ctx.inputs = {cc.config.imu.file, cc.config.gnss->file};
  ctx.reference = ref.description;
  ctx.reference_is_truth = ref.kind == eval::Reference::Kind::kTruth;
  ctx.time_origin_s = cc.all_gnss.empty() ? 0.0 : cc.all_gnss.front().t.seconds();
  ctx.outages = cc.outages;
  ctx.outage_spec = outageSpecText(options);
  ctx.gnss_total = cc.all_gnss.size();
  ctx.gnss_withheld = cc.withheld.size();
  for (const ScoredEstimator& s : scored) {
    const eval::EstimatedTrajectory& t = s.output->trajectory;
    ctx.estimators.push_back({s.metrics, s.info->description, s.output->summary, s.info->color, t.hasCovariance(),
                              t.hasSensors(), t.at_antenna, s.info->causal});
  }
  ctx.unavailable = unavailableEstimators();
  ctx.kml = "tracks.kml";
  return ctx;
}

// Everything but the plots and the report (which lists the plots).
Status writeNumbers(const std::string& dir, const std::vector<std::string>& inputs, const eval::ReportContext& ctx,
                    const std::vector<ScoredEstimator>& scored, const eval::Reference& ref, const CompareCase& cc,
                    double rate_hz) {
  std::vector<std::string> paths;
  for (const std::string& name : {std::string("metrics.json"), std::string("compare_run.json"), ctx.kml}) {
    auto p = outputPath(dir, name, inputs);
    if (!p) return p.error();
    paths.push_back(p.value());
  }
  if (Status st = writePlotData(dir, scored, ref, cc, rate_hz, inputs); !st) return st;
  if (Status st = io::writeTextFile(paths[0], eval::metricsJson(ctx)); !st) return st;
  if (Status st = io::writeTextFile(paths[1], eval::runJson(ctx)); !st) return st;
  return io::writeTextFile(paths[2], eval::kmlText(compareKml(ctx.title, scored, ref, cc, ctx.time_origin_s)));
}

}  // namespace

int compareCommand(const CompareOptions& options, std::ostream& out, std::ostream& err) {
  const std::string tag = "tandem compare";
  const auto fail = [&](int code, const std::string& message) {
    err << tag << ": " << message << "\n";
    return code;
  };
  auto names = resolveEstimators(options.estimators);
  if (!names) return fail(2, names.error().message);
  if (!std::isfinite(options.series_rate_hz) || options.series_rate_hz < 0.0) {
    return fail(2, "--series-rate " + std::to_string(options.series_rate_hz) +
                       ": expected a finite rate >= 0 Hz (0 = every epoch)");
  }
  if (Status st = eval::checkOutageSpecs(options.periodic_outages, options.outages_at); !st) return fail(2, st.error().message);
  auto c = loadCompareCase(options.config_path, options.periodic_outages, options.outages_at);
  if (!c) return fail(1, c.error().message);
  const CompareCase& cc = c.value();
  auto reference = loadReference(options.reference_path, cc);
  if (!reference) return fail(1, reference.error().message);
  std::string out_dir = options.out_dir;
  if (out_dir.empty()) {
    out_dir = (fs::path(cc.config.output_dir.empty() ? "out" : cc.config.output_dir) / "compare").string();
  }
  std::vector<std::string> inputs = {options.config_path, cc.config.imu.file, cc.config.gnss->file};
  if (!options.reference_path.empty()) inputs.push_back(options.reference_path);
  auto report_path = outputPath(out_dir, "report.md", inputs);
  if (!report_path) return fail(1, report_path.error().message);
  for (const std::string& name : {std::string("metrics.json"), std::string("compare_run.json"), std::string("tracks.kml")}) {
    if (auto p = outputPath(out_dir, name, inputs); !p) return fail(1, p.error().message);
  }
  if (auto p = plotDataPaths(out_dir, names.value(), inputs); !p) return fail(1, p.error().message);
  out << "compare: " << names.value().size() << " estimators, " << cc.outages.size() << " outages, "
      << cc.withheld.size() << " of " << cc.all_gnss.size() << " GNSS epochs withheld from all\n";

  std::string start_note;
  auto outputs = runComparison(cc, names.value(), true, options.quiet ? nullptr : &err, tag + ":", &start_note);
  if (!outputs) return fail(1, outputs.error().message);
  out << start_note << "\n";
  std::vector<ScoredEstimator> scored;
  for (const EstimatorOutput& o : outputs.value()) {
    ScoredEstimator s;
    s.output = &o;
    s.info = findEstimator(o.trajectory.name);
    s.series = eval::errorSeries(o.trajectory, reference.value());
    s.metrics = eval::computeMetrics(o.trajectory, s.series, cc.outages);
    s.metrics.run_time_s = o.run_time_s;
    if (!options.quiet) err << tag << ": " << o.trajectory.name << ": " << o.summary << "\n";
    scored.push_back(std::move(s));
  }
  printTable(scored, out);
  bool any_scored = false;
  for (const ScoredEstimator& s : scored) any_scored = any_scored || s.metrics.whole.stats.count > 0;
  std::vector<std::string> warnings = cc.inputs.warnings;
  if (start_note.find("NOT observed") != std::string::npos) warnings.push_back(start_note);
  if (!any_scored && !scored.empty()) {
    if (!options.reference_path.empty()) {
      return fail(1, options.reference_path + ": no epoch of any estimate is covered by the reference (another "
                     "dataset or another time scale?); nothing written");
    }
    warnings.push_back("nothing scored: the input GNSS has no fixed epoch to use as the reference (give --reference)");
  }
  for (const std::string& w : warnings) err << tag << ": warning: " << w << "\n";

  eval::ReportContext ctx = reportContext(options, cc, reference.value(), scored);
  ctx.warnings = warnings;
  if (Status st = writeNumbers(out_dir, inputs, ctx, scored, reference.value(), cc, options.series_rate_hz); !st) {
    return fail(1, st.error().message);
  }
  if (options.plots) {
    const PlotOutcome plots = runPlotScript("plot_compare.py", out_dir);
    ctx.plots = plots.files;
    if (!plots.ok) ctx.plot_note = plots.note;
    (plots.ok ? out : err) << tag << ": " << plots.note << "\n";
  } else {
    ctx.plot_note = "Plots not made (--no-plots).";
  }
  if (Status st = io::writeTextFile(report_path.value(), eval::reportMarkdown(ctx)); !st) {
    return fail(1, st.error().message);
  }
  out << "report:  " << report_path.value() << "\n";
  out << "metrics: " << (fs::path(out_dir) / "metrics.json").string() << "\n";
  if (!ctx.plots.empty()) {
    out << "plots:   " << (fs::path(out_dir) / "plots").string() << "/ (" << ctx.plots.size() << " PNG files)\n";
  }
  out << "kml:     " << (fs::path(out_dir) / ctx.kml).string() << "\n";
  return 0;
}

}  // namespace tandem::app
