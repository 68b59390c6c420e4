// TailRows (text_reader.h): a file's last fast rows parsed on a second thread.
#include <cstdio>
#include <cstring>
#include <thread>

#include "text_reader.h"

namespace tandem::io::detail {

struct TailRows::Thread {
  std::thread thread;
};

TailRows::TailRows(const std::string& path, std::size_t size_bytes, std::size_t count, std::size_t max_bytes)
    : count_(count), split_(size_bytes - std::min(size_bytes / 2, max_bytes)) {
  // The first line starting after the split, found here so that the caller can compare offsets at once.
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return;
  char block[1 << 16];
  std::size_t offset = split_;
  bool found = false;
  if (split_ > 0 && std::fseek(file, static_cast<long>(split_), SEEK_SET) == 0) {
    while (!found) {
      const std::size_t n = std::fread(block, 1, sizeof block, file);
      if (n == 0) break;
      if (const void* newline = std::memchr(block, '\n', n)) {
        offset += static_cast<std::size_t>(static_cast<const char*>(newline) - block) + 1;
        found = true;
      } else {
        offset += n;
      }
    }
  }
  std::fclose(file);
  if (!found || offset >= size_bytes) return;
  start_ = offset;
  thread_ = std::make_unique<Thread>();
  thread_->thread = std::thread([this, path] { run(path); });
}

TailRows::~TailRows() {
  if (thread_ && thread_->thread.joinable()) thread_->thread.join();
}

bool TailRows::wait() {
  if (!thread_) return false;
  if (thread_->thread.joinable()) thread_->thread.join();
  return ok_;
}

void TailRows::run(const std::string& path) {
  Result<LineReader> opened = LineReader::open(path);
  if (!opened) return;
  LineReader& reader = opened.value();
  if (!reader.seek(start_, 0)) return;
  t_ns_.reserve((reader.sizeBytes() - start_) / 48);
  values_.reserve(t_ns_.capacity() * count_);
  std::string_view line;
  std::int64_t t_ns = 0;
  std::vector<double> row(count_);
  stop_ = start_;
  while (reader.next(line)) {
    if (!parseTimeAndFiniteNumbers(line, count_, t_ns, row.data())) {
      stop_ = reader.lineOffset();
      ok_ = true;
      return;
    }
    t_ns_.push_back(t_ns);
    values_.insert(values_.end(), row.begin(), row.end());
  }
  stop_ = reader.consumedOffset();
  ok_ = !reader.readFailed();
}

}  // namespace tandem::io::detail
