#include "commands/outage_study_command.h"

#include <cmath>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "commands/compare_progress.h"
#include "commands/outage_merge.h"
#include "commands/outage_shard_files.h"
#include "commands/outage_study_outputs.h"
#include "tandem/core/parallel_for.h"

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

}  // namespace

Result<StudyResult> runOutageStudy(const CompareCase& base, const eval::Reference& reference,
                                   const std::vector<std::string>& estimators, const OutageStudyOptions& options,
                                   std::ostream* progress, const Shard& shard) {
  if (base.inputs.gnss.empty()) return Error{"no GNSS epochs"};
  auto setup = filterSetup(base.config, base.inputs);
  if (!setup) return setup.error();
  StudyResult study;
  study.first_usable = setup.value().state.nav.t.plusSeconds(options.margin_start_s);
  study.last_usable = base.inputs.gnss.back().t.plusSeconds(-options.margin_end_s);
  study.placements = eval::studyPlacements(options.lengths_s, options.runs, study.first_usable, study.last_usable);
  if (study.placements.empty()) return Error{"no outage length fits in the usable span of the run"};
  for (std::size_t i = 0; i < study.placements.size(); ++i) {
    if (shard.holds(i)) study.run_indices.push_back(i);
  }
  const std::vector<std::size_t>& todo = study.run_indices;
  const std::size_t n_est = estimators.size();
  study.results.resize(todo.size() * n_est);
  std::vector<Status> status(todo.size(), Ok{});
  std::atomic<std::size_t> done{0};
  Progress bar(progress, "tandem outage: placements", 1.0, 5.0);
  parallelFor(todo.size(), options.threads, [&](std::size_t j) {
    status[j] = runPlacement(base, reference, estimators, study.placements[todo[j]], &study.results[j * n_est]);
    bar.update(static_cast<double>(++done) / static_cast<double>(todo.size()));
  });
  for (std::size_t j = 0; j < status.size(); ++j) {
    if (!status[j]) {
      char at[64];
      std::snprintf(at, sizeof at, "%.3f", study.placements[todo[j]].interval.t0.seconds());
      return Error{"placement at " + std::string(at) + " s: " + status[j].error().message};
    }
  }
  study.summary = eval::summarizeStudy(study.results);
  return study;
}

namespace {

// The shard's manifest: the study's parameters, K/N, and this run's wall time.
Result<ShardManifest> shardManifest(const OutageStudyOptions& options, const eval::Reference& reference,
                                    const std::vector<std::string>& estimators, const StudyResult& study,
                                    const Shard& shard, double wall_s) {
  auto fingerprint = fileFingerprint(options.config_path);
  if (!fingerprint) return fingerprint.error();
  return ShardManifest{options.config_path, fingerprint.value(), options.reference_path, reference.description,
                       options.lengths_s, options.runs, options.margin_start_s, options.margin_end_s, estimators,
                       study.first_usable, study.last_usable, study.placements.size(), shard, wall_s};
}

}  // namespace

int outageStudyCommand(const OutageStudyOptions& options, std::ostream& out, std::ostream& err) {
  if (!options.merge_dirs.empty()) return outageMergeCommand(options, out, err);
  const std::string tag = "tandem outage";
  const auto fail = [&](int code, const std::string& message) {
    err << tag << ": " << message << "\n";
    return code;
  };
  if (options.config_path.empty()) return fail(2, "a config is required (or --merge DIR... to merge shards)");
  Shard shard;
  if (!options.shard.empty()) {
    auto parsed = parseShard(options.shard);
    if (!parsed) return fail(2, parsed.error().message);
    shard = parsed.value();
  }
  const bool sharded = !options.shard.empty();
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
  if (dir.empty()) {
    dir = (fs::path(c.value().config.output_dir.empty() ? "out" : c.value().config.output_dir) / "outage").string();
    if (sharded) dir += "/shard_" + std::to_string(shard.index) + "_of_" + std::to_string(shard.count);
  }
  std::vector<std::string> inputs = {options.config_path, c.value().config.imu.file, c.value().config.gnss->file};
  auto paths = sharded ? shardOutputPaths(dir, inputs) : studyOutputPaths(dir, inputs);
  if (!paths) return fail(1, paths.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  auto study =
      runOutageStudy(c.value(), reference.value(), names.value(), options, options.quiet ? nullptr : &err, shard);
  if (!study) return fail(1, study.error().message);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StudyResult& s = study.value();
  if (sharded) {
    auto manifest = shardManifest(options, reference.value(), names.value(), s, shard, elapsed);
    const Status written = manifest ? writeShardFiles(paths.value(), manifest.value(), s) : Status(manifest.error());
    if (!written) return fail(1, written.error().message);
    out << tag << ": shard " << options.shard << ": " << s.run_indices.size() << " of " << s.placements.size()
        << " placements in " << paths.value()[0] << " (merge with tandem outage --merge)\n";
    return 0;
  }
  const StudyRecord record{options.config_path, reference.value().description, options.runs, options.margin_start_s,
                           options.margin_end_s, names.value(), s.first_usable, s.last_usable, s.placements.size(),
                           s.results, elapsed, 1};
  return writeStudyOutputs(record, paths.value(), options.plots, out, err);
}

}  // namespace tandem::app
