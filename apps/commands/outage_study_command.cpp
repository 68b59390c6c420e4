#include "commands/outage_study_command.h"

#include <cmath>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <thread>

#include "commands/compare_outputs.h"
#include "commands/compare_progress.h"
#include "commands/output_paths.h"
#include "tandem/io/text_file.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

// One placement: its own copy of the inputs with the interval withheld, every
// estimator, the maximum horizontal error inside the outage.
Status runPlacement(const CompareCase& base, const eval::Reference& reference,
                    const std::vector<std::string>& estimators, const eval::Placement& placement,
                    eval::PlacementResult* results) {
  RunInputs inputs = base.inputs;
  withholdGnss({placement.interval}, inputs);
  auto setup = filterSetup(base.config, inputs);
  if (!setup) return setup.error();
  const EstimatorContext context{base.config, inputs, setup.value(), false, nullptr, ""};
  auto outputs = runEstimators(context, estimators);
  if (!outputs) return outputs.error();
  for (std::size_t e = 0; e < outputs.value().size(); ++e) {
    const eval::EstimatedTrajectory& t = outputs.value()[e].trajectory;
    const eval::EstimatorMetrics m = eval::computeMetrics(t, eval::errorSeries(t, reference), {placement.interval});
    eval::PlacementResult& r = results[e];
    r.placement = placement;
    r.estimator = t.name;
    r.covered = m.outages.front().covered;
    r.max_h_m = m.outages.front().max_h_m();
  }
  return Ok{};
}

std::string jsonString(const std::string& text) {
  std::string s = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') s += '\\';
    s += ch;
  }
  return s + "\"";
}

std::string runJsonText(const std::string& title, const std::vector<std::string>& estimators) {
  std::string s = "{\n  \"title\": " + jsonString(title) + ",\n  \"estimators\": [";
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    const EstimatorInfo* info = findEstimator(estimators[i]);
    s += std::string(i ? ", " : "") + "{\"name\": \"" + estimators[i] + "\", \"color\": \"" +
         (info ? info->color : "#000000") + "\"}";
  }
  return s + "]\n}\n";
}

}  // namespace

Result<StudyResult> runOutageStudy(const CompareCase& base, const eval::Reference& reference,
                                   const std::vector<std::string>& estimators, const OutageStudyOptions& options,
                                   std::ostream* progress) {
  if (base.inputs.gnss.empty()) return Error{"no GNSS epochs"};
  auto setup = filterSetup(base.config, base.inputs);
  if (!setup) return setup.error();
  StudyResult study;
  study.first_usable = setup.value().state.nav.t.plusSeconds(options.margin_start_s);
  study.last_usable = base.inputs.gnss.back().t.plusSeconds(-options.margin_end_s);
  study.placements = eval::studyPlacements(options.lengths_s, options.runs, study.first_usable, study.last_usable);
  if (study.placements.empty()) return Error{"no outage length fits in the usable span of the run"};
  const std::size_t n_est = estimators.size();
  study.results.resize(study.placements.size() * n_est);
  std::vector<Status> status(study.placements.size(), Ok{});
  std::atomic<std::size_t> next{0}, done{0};
  Progress bar(progress, "tandem outage: placements", 1.0, 5.0);
  const auto worker = [&]() {
    for (std::size_t j = next++; j < study.placements.size(); j = next++) {
      status[j] = runPlacement(base, reference, estimators, study.placements[j], &study.results[j * n_est]);
      bar.update(static_cast<double>(++done) / static_cast<double>(study.placements.size()));
    }
  };
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(study.placements.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (std::size_t j = 0; j < status.size(); ++j) {
    if (!status[j]) {
      char at[64];
      std::snprintf(at, sizeof at, "%.3f", study.placements[j].interval.t0.seconds());
      return Error{"placement at " + std::string(at) + " s: " + status[j].error().message};
    }
  }
  study.summary = eval::summarizeStudy(study.results);
  return study;
}

int outageStudyCommand(const OutageStudyOptions& options, std::ostream& out, std::ostream& err) {
  const std::string tag = "tandem outage";
  const auto fail = [&](int code, const std::string& message) {
    err << tag << ": " << message << "\n";
    return code;
  };
  auto names = resolveEstimators(options.estimators, {"ins"});
  if (!names) return fail(2, names.error().message + " (ins has no GNSS to lose: leave it out)");
  // Each placement is a whole run of every estimator: beyond 10000 a typo, not a study.
  if (options.runs < 1 || options.runs > 10000) return fail(2, "--runs must be in [1, 10000]");
  if (options.threads < 0 || options.threads > 1024) return fail(2, "--threads must be in [0, 1024] (0 = one per core)");
  for (double l : options.lengths_s) {
    if (!std::isfinite(l) || !(l > 0.0)) return fail(2, "--lengths must be positive, finite seconds");
  }
  for (double m : {options.margin_start_s, options.margin_end_s}) {
    if (!std::isfinite(m) || m < 0.0) return fail(2, "--margin-start/--margin-end must be finite seconds >= 0");
  }
  auto c = loadCompareCase(options.config_path, "", {});
  if (!c) return fail(1, c.error().message);
  auto reference = loadReference(options.reference_path, c.value());
  if (!reference) return fail(1, reference.error().message);
  std::string dir = options.out_dir;
  if (dir.empty()) dir = (fs::path(c.value().config.output_dir.empty() ? "out" : c.value().config.output_dir) / "outage").string();
  std::vector<std::string> inputs = {options.config_path, c.value().config.imu.file, c.value().config.gnss->file};
  std::vector<std::string> paths;
  for (const char* name : {"outage_study.csv", "outage_study.md", "outage_placements.csv", "outage_run.json"}) {
    auto p = outputPath(dir, name, inputs);
    if (!p) return fail(1, p.error().message);
    paths.push_back(p.value());
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto study = runOutageStudy(c.value(), reference.value(), names.value(), options, options.quiet ? nullptr : &err);
  if (!study) return fail(1, study.error().message);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StudyResult& s = study.value();
  char notes[600];
  std::snprintf(notes, sizeof notes,
                "Config `%s`; reference: %s. %zu placements (%d per length), each one run of every estimator with "
                "one outage withheld, t0 spread evenly over %.1f-%.1f s (GPS s of week): from %.0f s after the "
                "filter's start to %.0f s before the last GNSS epoch. Wall time %.1f s.",
                options.config_path.c_str(), reference.value().description.c_str(), s.placements.size(), options.runs,
                s.first_usable.seconds(), s.last_usable.seconds(), options.margin_start_s, options.margin_end_s,
                elapsed);
  const std::string md = eval::studySummaryMarkdown(s.summary, "tandem outage: bridging study", notes);
  Status st = io::writeTextFile(paths[0], eval::studySummaryCsv(s.summary));
  if (st) st = io::writeTextFile(paths[1], md);
  if (st) st = io::writeTextFile(paths[2], eval::studyPlacementsCsv(s.results));
  if (st) st = io::writeTextFile(paths[3], runJsonText("bridging study: " + options.config_path, names.value()));
  if (!st) return fail(1, st.error().message);
  out << md.substr(md.find("| outage length")) << "\n";
  if (options.plots) {
    const PlotOutcome plots = runPlotScript("plot_outage.py", dir);
    (plots.ok ? out : err) << tag << ": " << plots.note << "\n";
    for (const std::string& f : plots.files) out << "plot:    " << (fs::path(dir) / f).string() << "\n";
  }
  out << "table:   " << paths[1] << " (and " << paths[0] << ", every placement in " << paths[2] << ")\n";
  return 0;
}

}  // namespace tandem::app
