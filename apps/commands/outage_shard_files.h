#pragma once
// The files of one `tandem outage --shard K/N` run, in its output directory:
//   outage_shard.csv   its rows, exactly: placement index, times in integer
//                      nanoseconds, lengths and errors as the shortest text that
//                      reads back to the same double (so a merge recomputes the
//                      medians bit for bit; outage_placements.csv rounds to 0.1 mm);
//   outage_shard.json  the study it belongs to (config and a hash of its bytes,
//                      reference, lengths, runs, margins, estimators, usable span,
//                      placements) and K, N; written last, so a shard without it
//                      did not finish.
#include <cstdint>
#include <string>
#include <vector>

#include "commands/outage_study_command.h"
#include "tandem/core/result.h"
#include "tandem/eval/outage_study.h"

namespace tandem::app {

inline constexpr const char* kShardManifestName = "outage_shard.json";
inline constexpr const char* kShardRowsName = "outage_shard.csv";

// "K/N" with 1 <= K <= N <= 100000 (decimal digits only).
Result<Shard> parseShard(const std::string& text);

struct ShardManifest {
  std::string config_path;     // as given on the command line
  std::string config_fnv1a64;  // FNV-1a 64 of the config file's bytes, hex
  std::string reference_path;  // --reference as given ("" = the input's GNSS epochs)
  std::string reference_description;
  std::vector<double> lengths_s;
  int runs = 0;
  double margin_start_s = 0.0, margin_end_s = 0.0;
  std::vector<std::string> estimators;
  Timestamp first_usable, last_usable;
  std::size_t placements = 0;  // of the whole study
  Shard shard;
  double wall_s = 0.0;         // this shard's wall time
};

struct ShardRow {
  std::size_t placement = 0;  // index in studyPlacements order
  eval::PlacementResult result;
};

struct ShardFiles {
  ShardManifest manifest;
  std::vector<ShardRow> rows;  // as written: placement-major, estimators in the order run
};

// FNV-1a 64 of a file's bytes as 16 hex digits.
Result<std::string> fileFingerprint(const std::string& path);

std::string shardManifestJson(const ShardManifest& manifest);
// Rows of a study run: results placement-major over `indices`, `estimators` per placement.
std::string shardRowsCsv(const std::vector<std::size_t>& indices, const std::vector<eval::PlacementResult>& results,
                         std::size_t estimators);

// dir/outage_shard.csv and dir/outage_shard.json (dir created), neither one of `inputs`.
Result<std::vector<std::string>> shardOutputPaths(const std::string& dir, const std::vector<std::string>& inputs);
// Writes the rows of `study`, then the manifest (an older manifest is removed first).
Status writeShardFiles(const std::vector<std::string>& paths, const ShardManifest& manifest,
                       const StudyResult& study);

// Reads dir/outage_shard.json and dir/outage_shard.csv; errors name the file (and line).
Result<ShardFiles> readShardDirectory(const std::string& dir);

}  // namespace tandem::app
