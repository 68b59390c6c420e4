// TailRows (text_reader.h): a file's last fast rows parsed on a second thread.
#include <algorithm>
#include <utility>

#include "tandem/core/huge_pages.h"
#include "text_reader.h"

namespace tandem::io::detail {

TailRows::TailRows(const std::string& path, std::size_t size_bytes, std::size_t count, std::size_t max_bytes)
    : count_(count) {
  const std::size_t split = size_bytes - std::min(size_bytes / 2, max_bytes);
  if (split == 0) return;
  // The first line starting after the split, found here so that the caller can compare offsets at once;
  // the thread reads on from there with the same reader.
  Result<LineReader> opened = LineReader::open(path);
  if (!opened || !opened.value().seek(split, 0)) return;
  std::string_view cut;
  if (!opened.value().next(cut)) return;  // the line the split falls in
  start_ = opened.value().consumedOffset();
  if (start_ >= size_bytes) return;
  reader_.emplace(std::move(opened).value());
  thread_ = std::thread([this] { run(); });
}

TailRows::~TailRows() {
  if (thread_.joinable()) thread_.join();
}

bool TailRows::wait() {
  if (thread_.joinable()) thread_.join();
  return ok_;  // false also when no thread started
}

void TailRows::run() {
  LineReader& reader = *reader_;
  t_ns_.reserve((reader.sizeBytes() - start_) / 48);
  values_.reserve(t_ns_.capacity() * count_);
  adviseHugePages(t_ns_);
  adviseHugePages(values_);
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
