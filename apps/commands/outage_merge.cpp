#include "commands/outage_merge.h"

#include <filesystem>
#include <ostream>

#include "commands/outage_shard_files.h"
#include "commands/outage_study_outputs.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string list(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ",") + i;
  return s;
}

// The first parameter in which two shards' studies differ ("" = the same study).
std::string studyDifference(const ShardManifest& a, const ShardManifest& b) {
  const auto differs = [](const std::string& what, const std::string& x, const std::string& y) {
    return what + " " + quoted(x) + " vs " + quoted(y);
  };
  if (a.config_path != b.config_path) return differs("config", a.config_path, b.config_path);
  if (a.config_fnv1a64 != b.config_fnv1a64) return "the config file's contents differ (same path, edited?)";
  if (a.reference_path != b.reference_path) return differs("reference", a.reference_path, b.reference_path);
  if (a.reference_description != b.reference_description) return "the reference differs";
  if (a.lengths_s != b.lengths_s) return "the outage lengths differ";
  if (a.runs != b.runs) return differs("runs", std::to_string(a.runs), std::to_string(b.runs));
  if (a.margin_start_s != b.margin_start_s || a.margin_end_s != b.margin_end_s) return "the margins differ";
  if (a.estimators != b.estimators) return differs("estimators", list(a.estimators), list(b.estimators));
  if (a.first_usable != b.first_usable || a.last_usable != b.last_usable) {
    return "the usable span differs (other data?)";
  }
  if (a.placements != b.placements) return "the number of placements differs";
  if (a.shard.count != b.shard.count) {
    return differs("N (shards)", std::to_string(a.shard.count), std::to_string(b.shard.count));
  }
  return "";
}

bool samePlacement(const eval::Placement& a, const eval::Placement& b) {
  return a.length_s == b.length_s && a.run == b.run && a.interval.t0 == b.interval.t0 && a.interval.t1 == b.interval.t1;
}

// Checks one shard's rows against the study's placements and puts them in their slots of `results`.
Status placeRows(const std::string& dir, const ShardFiles& shard, const std::vector<eval::Placement>& placements,
                 std::vector<eval::PlacementResult>& results) {
  const ShardManifest& m = shard.manifest;
  const std::size_t n_est = m.estimators.size();
  std::size_t expected = 0;
  for (std::size_t i = 0; i < placements.size(); ++i) expected += m.shard.holds(i) ? n_est : 0;
  const std::string file = (fs::path(dir) / kShardRowsName).string();
  if (shard.rows.size() != expected) {
    return fileError(file, 0, std::to_string(shard.rows.size()) + " rows, shard " + std::to_string(m.shard.index) +
                                  "/" + std::to_string(m.shard.count) + " of this study has " +
                                  std::to_string(expected));
  }
  for (std::size_t r = 0; r < shard.rows.size(); ++r) {
    const ShardRow& row = shard.rows[r];
    const std::size_t index = static_cast<std::size_t>(m.shard.index - 1) + (r / n_est) * m.shard.count;
    const std::string& name = m.estimators[r % n_est];
    if (row.placement != index || !samePlacement(row.result.placement, placements[index]) ||
        row.result.estimator != name) {
      return fileError(file, static_cast<long>(r) + 2,
                       "expected placement " + std::to_string(index) + " of the study, estimator " + name);
    }
    results[index * n_est + r % n_est] = row.result;
  }
  return Ok{};
}

// Every directory read and checked, the whole study assembled; nothing written.
Result<StudyRecord> assembleStudy(const std::vector<std::string>& dirs) {
  std::vector<ShardFiles> shards;
  for (const std::string& dir : dirs) {
    auto s = readShardDirectory(dir);
    if (!s) return s.error();
    shards.push_back(std::move(s.value()));
  }
  const ShardManifest& first = shards.front().manifest;
  const int n = first.shard.count;
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t d = 0; d < shards.size(); ++d) {
    const ShardManifest& m = shards[d].manifest;
    const std::string difference = studyDifference(first, m);
    if (!difference.empty()) return Error{dirs[d] + ": not the same study as " + dirs[0] + ": " + difference};
    int& slot = owner[static_cast<std::size_t>(m.shard.index - 1)];
    if (slot >= 0) {
      return Error{dirs[d] + ": shard " + std::to_string(m.shard.index) + "/" + std::to_string(n) + " again (" +
                   dirs[static_cast<std::size_t>(slot)] + " has it too)"};
    }
    slot = static_cast<int>(d);
  }
  for (int k = 0; k < n; ++k) {
    if (owner[static_cast<std::size_t>(k)] < 0) {
      return Error{"shard " + std::to_string(k + 1) + "/" + std::to_string(n) + " is missing: none of " + list(dirs) +
                   " holds it"};
    }
  }
  const std::vector<eval::Placement> placements =
      eval::studyPlacements(first.lengths_s, first.runs, first.first_usable, first.last_usable);
  if (placements.size() != first.placements) {
    return Error{dirs[0] + ": " + std::to_string(first.placements) +
                 " placements in the manifest, its parameters give " + std::to_string(placements.size())};
  }
  StudyRecord study{first.config_path, first.reference_description, first.runs, first.margin_start_s,
                    first.margin_end_s, first.estimators, first.first_usable, first.last_usable,
                    placements.size(), {}, 0.0, n};
  study.results.resize(placements.size() * first.estimators.size());
  for (std::size_t d = 0; d < shards.size(); ++d) {
    const Status placed = placeRows(dirs[d], shards[d], placements, study.results);
    if (!placed) return placed.error();
    study.wall_s += shards[d].manifest.wall_s;
  }
  return study;
}

}  // namespace

int outageMergeCommand(const OutageStudyOptions& options, std::ostream& out, std::ostream& err) {
  const auto fail = [&](int code, const std::string& message) {
    err << "tandem outage --merge: " << message << "\n";
    return code;
  };
  if (options.merge_dirs.empty()) return fail(2, "give the shard directories (--merge DIR...)");
  if (options.out_dir.empty()) return fail(2, "--merge needs --out DIR (where the merged study is written)");
  if (!options.config_path.empty() || !options.shard.empty()) {
    return fail(2, "--merge takes no config and no --shard: the study is read from the shards");
  }
  auto study = assembleStudy(options.merge_dirs);
  if (!study) return fail(1, study.error().message);
  std::vector<std::string> inputs;
  for (const std::string& dir : options.merge_dirs) {
    inputs.push_back((fs::path(dir) / kShardManifestName).string());
    inputs.push_back((fs::path(dir) / kShardRowsName).string());
  }
  auto paths = studyOutputPaths(options.out_dir, inputs);
  if (!paths) return fail(1, paths.error().message);
  out << "tandem outage: merged " << options.merge_dirs.size() << " shards, " << study.value().placements
      << " placements\n";
  return writeStudyOutputs(study.value(), paths.value(), options.plots, out, err);
}

}  // namespace tandem::app
