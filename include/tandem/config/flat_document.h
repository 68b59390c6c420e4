#pragma once
// A flat JSON (or YAML) document: one map whose values are scalars or lists of scalars, as
// Tandem's small machine-readable files are (the outage shard manifest). The caller interprets
// the texts; yaml-cpp stays inside io.
#include <map>
#include <string>
#include <vector>

#include "tandem/core/result.h"

namespace tandem::config {

struct FlatDocument {
  std::map<std::string, std::string> scalars;             // key -> its text
  std::map<std::string, std::vector<std::string>> lists;  // key -> its items' texts
};

// Errors name the file (and line): not parseable, not a map, or a value that is neither a
// scalar nor a list of scalars.
Result<FlatDocument> readFlatDocument(const std::string& path);

}  // namespace tandem::config
