#pragma once
// `tandem outage`: the GNSS-outage bridging study. For each outage length, N
// single-outage placements spread evenly over the usable span of the run (from
// the filter's start + margin_start_s to the last GNSS epoch - margin_end_s);
// each placement is one independent run of every estimator with that interval
// withheld; per length and estimator the median and 95th percentile of the
// maximum horizontal error inside the outage. Placements run in parallel
// (std::thread); each writes only its own slot, so the results do not depend
// on the number of threads.
//
// --shard K/N runs only the placements whose index i (in studyPlacements
// order) has i mod N == K - 1 and writes them exactly (outage_shards.h);
// --merge DIR... turns N such directories into the outputs of the whole study.
#include <iosfwd>
#include <string>
#include <vector>

#include "commands/compare_command.h"
#include "tandem/eval/metrics.h"
#include "tandem/eval/outage_study.h"

namespace tandem::app {

struct OutageStudyOptions {
  std::string config_path;
  std::vector<double> lengths_s{10.0, 30.0, 60.0, 120.0};
  int runs = 10;                          // placements per length
  int threads = 0;                        // 0 = std::thread::hardware_concurrency()
  std::vector<std::string> estimators{"all"};  // "all" = every available one except ins
  std::string reference_path;             // as `tandem compare` ("" = the input's fixed GNSS epochs)
  std::string out_dir;                    // "" = <config output_dir>/outage, else out/outage
  double margin_start_s = 30.0;           // no outage earlier than this after the filter's start
  double margin_end_s = 10.0;             // nor ending later than this before the last GNSS epoch
  bool quiet = false;
  bool plots = true;
  std::string shard;                      // "K/N": only the K-th of N slices of the placements ("" = all)
  std::vector<std::string> merge_dirs;    // shard directories to merge (no config then)
};

// The K-th (1-based) of N disjoint slices of the placements: index i belongs to it when i mod N == K - 1.
struct Shard {
  int index = 1;
  int count = 1;
  bool holds(std::size_t placement) const {
    return placement % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1);
  }
};

int outageStudyCommand(const OutageStudyOptions& options, std::ostream& out, std::ostream& err);

struct StudyResult {
  std::vector<eval::Placement> placements;     // every placement of the study
  std::vector<std::size_t> run_indices;        // those run (the shard's; all without one), ascending
  std::vector<eval::PlacementResult> results;  // placement-major over run_indices, estimators in the given order
  std::vector<eval::LengthSummary> summary;
  Timestamp first_usable, last_usable;
};

// The study (or one shard of it) in memory on a case loaded without outages.
Result<StudyResult> runOutageStudy(const CompareCase& base, const eval::Reference& reference,
                                   const std::vector<std::string>& estimators, const OutageStudyOptions& options,
                                   std::ostream* progress, const Shard& shard = {});

}  // namespace tandem::app
