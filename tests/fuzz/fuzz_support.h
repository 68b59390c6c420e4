#pragma once
// libFuzzer helpers shared by the io fuzz targets (tests/fuzz/*_fuzz.cpp).
//
// The readers take paths, so each input is written to a file in a directory of
// this process (/tmp/tandem_fuzz_<pid>/; several fuzzing jobs may run side by
// side) under the name the reader is meant to see, then read back.
// expect() is the oracle beyond the sanitizers: what a reader promises about a
// successful read (finite values, increasing times). A broken promise aborts,
// so libFuzzer saves the input as a crash.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace tandem::fuzz {

class InputDir {
 public:
  InputDir()
      : path_(std::filesystem::temp_directory_path() /
              ("tandem_fuzz_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~InputDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  InputDir(const InputDir&) = delete;
  InputDir& operator=(const InputDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline const InputDir& inputDir() {
  static const InputDir dir;
  return dir;
}

// Writes the fuzz input to <dir>/<name> and returns the path.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const char* name) {
  const std::string path = (inputDir().path() / name).string();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  std::fclose(file);
  return path;
}

inline void expect(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz oracle: %s\n", what);
    std::abort();
  }
}

}  // namespace tandem::fuzz
