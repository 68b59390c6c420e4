#pragma once
// Formats and writes estimator rows on a second thread while the estimator runs (issue 14: the
// full-rate CSV is a third of `tandem run -e ekf`). The rows, their order and their text are those
// of writeEstimate called in the estimator's loop: only the thread that formats them differs.
// On a machine with one hardware thread the rows are written in push() itself. At most
// kChunksInFlight + 1 chunks wait or are being written: push() waits when the writer falls behind. Every chunk is allocated at
// construction and recycled: after it the stream allocates and frees nothing, so the estimator's own
// heap layout does not depend on the writer's timing (the window's round-off depends on its data's
// alignment: with chunks allocated as the writer lagged, two runs differed in the last digits).
#include <array>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "commands/estimate_columns.h"

namespace tandem::app {

class EstimateStream {
 public:
  using NavCovariance = Eigen::Matrix<double, ekf::kNavDim, ekf::kNavDim>;

  // `writer` must outlive the stream; nothing else may write to it until finish() returns.
  // threaded false: every row written in push() (what a one-thread machine gets).
  explicit EstimateStream(io::TrajectoryWriter& writer, bool threaded = std::thread::hardware_concurrency() >= 2);
  ~EstimateStream();  // finish()
  EstimateStream(const EstimateStream&) = delete;
  EstimateStream& operator=(const EstimateStream&) = delete;

  void push(const ins::FullState& state, const NavCovariance& P_nav);
  // Every pushed row written to the writer (not committed); the thread joined; an exception the writer
  // thread met is rethrown here. Idempotent.
  void finish();

 private:
  struct Row {
    ins::FullState state;
    EstimateSpread spread;  // 15 of P_nav's 81 numbers
  };
  using Chunk = std::vector<Row>;
  static constexpr std::size_t kChunkRows = 512;
  static constexpr std::size_t kChunksInFlight = 4;  // bounds the memory: (4 + 2) x 512 rows of ~0.3 kB

  void handFilling();  // the filled chunk to the writer thread, a spare one (waited for) in its place
  void drain();        // the writer thread
  void writeRows(const Chunk& chunk);

  io::TrajectoryWriter& writer_;
  std::vector<double> extra_;  // the writer thread's row buffer
  Chunk filling_;
  std::mutex mutex_;
  std::condition_variable changed_;
  // kChunksInFlight + 1 chunks besides filling_: queued (a ring) or written and spare.
  std::array<Chunk, kChunksInFlight + 1> queue_;
  std::size_t queue_head_ = 0, queued_ = 0;
  std::vector<Chunk> spare_;  // capacity fixed at construction
  bool closing_ = false;
  std::exception_ptr failure_;  // the writer thread's, rethrown by finish()
  std::thread thread_;
};

}  // namespace tandem::app
