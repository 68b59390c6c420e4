// Filter throughput on one core: IMU samples per second through predict with
// 1 Hz GNSS updates (in memory), and the whole `tandem run -e ekf` path on a
// 600 s, 200 Hz simulated drive: read files, filter, write the full-rate CSV.
// Run: build/bin/bench_ekf   (items_per_second = IMU samples/s; us_per_sample counter)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "sim_drives.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/io/gnss_reader.h"
#include "tandem/io/imu_reader.h"

namespace {

using namespace tandem;

const sim::SimOutput& drive() {
  static const sim::SimOutput out = [] {
    auto r = sim::simulate(testing::drive600(imu::ImuGrade::kAutomotive, 3, false));
    if (!r) std::abort();
    return std::move(r).value();
  }();
  return out;
}

ekf::StateMatrix initialP(const imu::ImuNoise& n) {
  return ekf::initialCovariance(Eigen::Vector3d::Constant(0.1), Eigen::Vector3d::Constant(0.1),
                                Eigen::Vector3d::Constant(0.01), n);
}

void BM_FilterInMemory(benchmark::State& state) {
  const sim::SimOutput& o = drive();
  ekf::EkfOptions opt;
  opt.noise = imu::noisePreset(imu::ImuGrade::kAutomotive);
  opt.p_b_a_b = Eigen::Vector3d(1.72, 0.30, -1.49);
  ins::FullState start;
  start.nav = o.truth.front();
  for (auto _ : state) {
    ekf::Ekf filter(start, initialP(opt.noise), opt);
    ekf::FilterObserver none;
    const auto summary = ekf::runFilter(o.imu_measured, o.gnss, filter, none);
    benchmark::DoNotOptimize(summary);
  }
  const double n = static_cast<double>(o.imu_measured.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * o.imu_measured.size()));
  state.counters["us_per_sample"] = benchmark::Counter(n * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                                     benchmark::Counter::kInvert);
}
BENCHMARK(BM_FilterInMemory)->Unit(benchmark::kMillisecond);

// End to end through the CLI binary (file reading, filter, full-rate CSV with std and sensor columns).
void BM_TandemRunEkf(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "tandem_bench_ekf";
  fs::create_directories(dir);
  const sim::SimOutput& o = drive();
  if (!io::writeImuIncrements((dir / "imu.txt").string(), o.imu_measured)) std::abort();
  if (!io::writeGnssI2nav((dir / "gnss.txt").string(), o.gnss)) std::abort();
  const NavState& s0 = o.truth.front();
  const std::string config = (dir / "config.yaml").string();
  std::FILE* f = std::fopen(config.c_str(), "w");
  std::fprintf(f,
               "imu: {file: imu.txt, format: increments, rate_hz: 200, noise: {arw_deg_sqrt_h: 0.15, vrw_m_s_sqrt_h: 0.037, "
               "gyro_bias_std_deg_h: 50, accel_bias_std_mgal: 5000, gyro_scale_std_ppm: 1000, accel_scale_std_ppm: 1000, "
               "corr_time_h: 1.0}}\n"
               "gnss: {file: gnss.txt, format: i2nav, lever_arm_m: [1.72, 0.30, -1.49], use_velocity: true}\n"
               "initial: {time_s: %.9f, lat_deg: %.12f, lon_deg: %.12f, h_m: %.6f, vel_ned_m_s: [0, 0, 0], "
               "rpy_deg: [0, 0, %.9f]}\n",
               s0.t.seconds(), s0.p_llh.x() * units::kRadToDeg, s0.p_llh.y() * units::kRadToDeg, s0.p_llh.z(), 35.0);
  std::fclose(f);
  const std::string cmd = std::string(TANDEM_BINARY) + " run " + config + " -e ekf --out " + (dir / "out").string() +
                          " > /dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("tandem run failed");
  }
  const double n = static_cast<double>(o.imu_measured.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * o.imu_measured.size()));
  state.counters["us_per_sample"] = benchmark::Counter(n * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                                     benchmark::Counter::kInvert);
}
BENCHMARK(BM_TandemRunEkf)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
