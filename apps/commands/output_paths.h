#pragma once
// Output locations: never one of the user's inputs.
#include <string>
#include <vector>

#include "tandem/core/result.h"

namespace tandem::app {

// Creates `dir` if needed and returns dir/name, refusing a path that is one of
// `inputs` (same file after resolving).
Result<std::string> outputPath(const std::string& dir, const std::string& name,
                               const std::vector<std::string>& inputs);

// The output directory of a command, checked before any input is read: an
// existing non-directory there is an error. If the command created it and
// leaves it without a file (it failed), the directory is removed again.
class OutputDirectory {
 public:
  static Result<OutputDirectory> check(const std::string& dir);
  OutputDirectory(OutputDirectory&& other) noexcept;
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;
  OutputDirectory& operator=(OutputDirectory&&) = delete;
  ~OutputDirectory();
  const std::string& path() const { return dir_; }

 private:
  OutputDirectory(std::string dir, bool existed) : dir_(std::move(dir)), existed_(existed) {}
  std::string dir_;
  bool existed_ = true;
};

}  // namespace tandem::app
