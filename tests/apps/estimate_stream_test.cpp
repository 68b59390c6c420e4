// The estimate rows written on a second thread are the rows writeEstimate writes in the loop, byte for
// byte, in order, for any number of rows (partial chunks, many chunks, none).
#include "commands/estimate_stream.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <cstdlib>
#include <new>
#include <fstream>
#include <random>
#include <sstream>

// Allocations made by the calling thread, counted while `counting` (this test binary's own operator new).
namespace {
thread_local bool counting = false;
thread_local std::size_t allocations = 0;
}  // namespace

void* operator new(std::size_t size) {
  if (counting) ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tandem::app {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Row {
  ins::FullState state;
  EstimateStream::NavCovariance P;
};

std::vector<Row> rows(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> z;
  std::vector<Row> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Row& r = out[static_cast<std::size_t>(i)];
    r.state.nav.t = Timestamp::fromNanoseconds(1'000'000'000LL + 5'000'000LL * i);
    r.state.nav.p_llh = Eigen::Vector3d(0.53 + 1e-6 * z(rng), 1.99 + 1e-6 * z(rng), 30.0 + z(rng));
    r.state.nav.v_eb_n = Eigen::Vector3d(z(rng), z(rng), z(rng));
    r.state.nav.q_n_b = Eigen::Quaterniond(Eigen::AngleAxisd(z(rng), Eigen::Vector3d(z(rng), z(rng), z(rng)).normalized()));
    r.state.sensors.gyro_bias = 1e-5 * Eigen::Vector3d(z(rng), z(rng), z(rng));
    r.state.sensors.accel_scale = 1e-4 * Eigen::Vector3d(z(rng), z(rng), z(rng));
    const Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Random();
    r.P = A * A.transpose() + Eigen::Matrix<double, 9, 9>::Identity();
  }
  return out;
}

std::string written(const std::vector<Row>& input, const std::string& path, int how) {
  auto w = io::TrajectoryWriter::open(path, io::TrajectoryWriter::Format::kTandemCsv, estimateColumnNames());
  EXPECT_TRUE(w.ok());
  if (how == 0) {  // the loop itself
    std::vector<double> extra;
    for (const Row& r : input) writeEstimate(w.value(), r.state, r.P, extra);
  } else {
    EstimateStream stream(w.value(), /*threaded=*/how == 2);
    for (const Row& r : input) stream.push(r.state, r.P);
    stream.finish();
    stream.finish();  // idempotent
  }
  EXPECT_TRUE(w.value().commit().ok());
  return slurp(path);
}

TEST(EstimateStream, WritesTheLoopsRowsByteForByte) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tandem_estimate_stream_test";
  std::filesystem::create_directories(dir);
  for (const int n : {0, 1, 511, 512, 513, 5000}) {
    const std::vector<Row> input = rows(n, 7u + static_cast<unsigned>(n));
    const std::string direct = written(input, (dir / "direct.csv").string(), 0);
    EXPECT_EQ(written(input, (dir / "inline.csv").string(), 1), direct) << n << " rows";
    EXPECT_EQ(written(input, (dir / "threaded.csv").string(), 2), direct) << n << " rows";
    if (n == 5000) {
      EXPECT_GT(std::count(direct.begin(), direct.end(), '\n'), 5000);
    }
  }
  std::filesystem::remove_all(dir);
}

// After construction the producer side allocates nothing, however far the writer lags (the window's
// round-off depends on its heap layout: a stream allocating as the writer fell behind made two runs of
// the same window differ).
TEST(EstimateStream, PushAndFinishAllocateNothing) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tandem_estimate_stream_alloc";
  std::filesystem::create_directories(dir);
  const std::vector<Row> input = rows(20000, 3);
  auto w = io::TrajectoryWriter::open((dir / "rows.csv").string(), io::TrajectoryWriter::Format::kTandemCsv,
                                      estimateColumnNames());
  ASSERT_TRUE(w.ok());
  {
    EstimateStream stream(w.value(), /*threaded=*/true);
    counting = true;
    for (const Row& r : input) stream.push(r.state, r.P);
    stream.finish();
    counting = false;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(w.value().commit().ok());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tandem::app
