#include "commands/output_paths.h"

#include <filesystem>
#include <system_error>
#include <utility>

namespace tandem::app {

Result<std::string> outputPath(const std::string& dir, const std::string& name,
                               const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fileError(dir, 0, "cannot create output directory: " + ec.message());
  const fs::path path = fs::path(dir) / name;
  for (const std::string& input : inputs) {
    if (fs::exists(path) && fs::exists(input) && fs::equivalent(path, input, ec)) {
      return fileError(path.string(), 0, "refusing to overwrite an input file");
    }
  }
  return path.string();
}

namespace {

// Removes `dir` and its sub-directories if none of them holds a file (never removes a file).
void removeEmptyTree(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || fs::is_symlink(dir, ec)) return;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory(ec) && !e.is_symlink(ec)) removeEmptyTree(e.path());
  }
  if (fs::is_empty(dir, ec) && !ec) fs::remove(dir, ec);
}

}  // namespace

Result<OutputDirectory> OutputDirectory::check(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (exists && !fs::is_directory(dir, ec)) {
    return fileError(dir, 0, "the output directory is an existing file (give --out a directory)");
  }
  return OutputDirectory(dir, exists);
}

OutputDirectory::OutputDirectory(OutputDirectory&& other) noexcept
    : dir_(std::move(other.dir_)), existed_(std::exchange(other.existed_, true)) {}

OutputDirectory::~OutputDirectory() {
  if (!existed_) removeEmptyTree(dir_);
}

}  // namespace tandem::app
