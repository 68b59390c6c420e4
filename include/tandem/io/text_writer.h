#pragma once
// The io module's text output, used by every writer of io and config: complete-or-nothing text output and fast number
// formatting (std::to_chars, no locale, no iostreams) shared by every writer.
//
// AtomicTextFile writes "<path>.tmp" and renames it onto <path> in commit();
// until then an existing <path> is untouched. The temporary is created
// exclusively: an existing "<path>.tmp" (a user's file, a leftover) is never
// touched, another free name "<path>.<pid>-<k>.tmp" is used instead.
// Destroying an uncommitted file removes the temporary, and so does a signal
// handler that calls io::removePendingTemporaries(). Write errors are
// remembered and reported by commit().
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "tandem/core/result.h"
#include "tandem/core/time.h"

namespace tandem::io::detail {

class AtomicTextFile {
 public:
  static Result<AtomicTextFile> open(const std::string& path);
  AtomicTextFile(AtomicTextFile&& other) noexcept;
  AtomicTextFile& operator=(AtomicTextFile&& other) noexcept;
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;
  ~AtomicTextFile();

  // Appends to the buffer (flushed to disk in large blocks).
  void append(std::string_view text);
  void appendChar(char c) {
    reserve(1);
    buffer_[size_++] = c;
  }
  // Ends a row: '\n', then a block write when the buffer is full.
  void endLine() {
    appendChar('\n');
    if (size_ >= kFlushBytes) flush();
  }

  // Shortest text that reads back to exactly the same double.
  void appendExact(double value);
  // Fixed-point with `decimals` digits after the point.
  void appendFixed(double value, int decimals);
  // Integer nanoseconds as seconds with the decimals needed (>= 3), exact.
  void appendSeconds(Timestamp t);
  void appendInt(long long value);

  Status commit();
  const std::string& path() const { return path_; }

 private:
  AtomicTextFile() = default;
  void flush();
  void discard();
  // Room for n more bytes at buffer_ + size_ (flushes first when the block is full).
  void reserve(std::size_t n) {
    if (size_ + n > kCapacity) flush();
  }

  static constexpr std::size_t kFlushBytes = 1 << 20;
  // The block plus room for a row's last values: numbers are written straight into the buffer.
  static constexpr std::size_t kCapacity = kFlushBytes + 4096;
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> buffer_;
  std::size_t size_ = 0;
  bool failed_ = false;
  int pending_slot_ = -1;  // in the signal-cleanup table (pending_files.h)
};

// Text of one double, as appendExact / appendFixed write it (for YAML and tests).
std::string exactText(double value);
// value_si in the unit of a config key (si_per_unit SI per unit): exact when
// unconverted, else 15 significant digits (clean text for converted values,
// "30.88", not "30.880000000000003").
std::string unitText(double value_si, double si_per_unit);

}  // namespace tandem::io::detail
