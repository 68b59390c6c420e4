#pragma once
// `tandem outage --merge DIR...`: the N directories of `tandem outage --shard
// K/N` runs (K = 1..N, each once, all of the same study) become the outputs of
// the whole study (outage_study_outputs.h), with the numbers a single run
// writes. Everything is read and checked before anything is written: a missing
// or repeated shard, shards of different studies, a missing or malformed file
// are errors naming the directory, and no output is created.
#include <iosfwd>

#include "commands/outage_study_command.h"

namespace tandem::app {

// Uses options.merge_dirs, out_dir (required), plots; the study's parameters come from the shards.
int outageMergeCommand(const OutageStudyOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tandem::app
