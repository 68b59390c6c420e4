// RTS cost next to the forward filter's, in memory, on the 600 s, 200 Hz simulated
// drive of ekf_bench (1 Hz GNSS, 120k IMU samples): the forward run alone, the
// forward run with RtsRecorder observing it, RtsRecorder::smooth into a sink that
// drops the epochs, and the previous implementation's backward pass
// (tests/ekf/rts_reference.h) on the same run.
// Run: build/bin/bench_rts   (us_per_sample = per IMU sample)
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "rts_reference.h"
#include "sim_drives.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/ekf/rts.h"

namespace {

using namespace tandem;

const sim::SimOutput& drive() {
  static const sim::SimOutput out = [] {
    auto r = sim::simulate(testing::drive600(imu::ImuGrade::kAutomotive, 3, true));
    if (!r) std::abort();
    return std::move(r).value();
  }();
  return out;
}

ekf::EkfOptions options() {
  ekf::EkfOptions opt;
  opt.noise = imu::noisePreset(imu::ImuGrade::kAutomotive);
  opt.p_b_a_b = Eigen::Vector3d(1.72, 0.30, -1.49);
  return opt;
}

ekf::Ekf startFilter() {
  const ekf::EkfOptions opt = options();
  ins::FullState start;
  start.nav = drive().truth.front();
  return ekf::Ekf(start,
                  ekf::initialCovariance(Eigen::Vector3d::Constant(0.1), Eigen::Vector3d::Constant(0.1),
                                         Eigen::Vector3d::Constant(0.01), opt.noise),
                  opt);
}

void perSample(benchmark::State& state) {
  const double n = static_cast<double>(drive().imu_measured.size());
  state.counters["us_per_sample"] = benchmark::Counter(n * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                                     benchmark::Counter::kInvert);
}

void BM_Forward(benchmark::State& state) {
  drive();  // simulated once, outside the timing
  for (auto _ : state) {
    ekf::Ekf filter = startFilter();
    ekf::FilterObserver none;
    benchmark::DoNotOptimize(ekf::runFilter(drive().imu_measured, drive().gnss, filter, none));
  }
  perSample(state);
}
BENCHMARK(BM_Forward)->Unit(benchmark::kMillisecond);

void BM_ForwardRecording(benchmark::State& state) {
  drive();
  for (auto _ : state) {
    ekf::Ekf filter = startFilter();
    ekf::RtsRecorder recorder(filter, options().noise, true, &drive().imu_measured);
    benchmark::DoNotOptimize(ekf::runFilter(drive().imu_measured, drive().gnss, filter, recorder));
  }
  perSample(state);
}
BENCHMARK(BM_ForwardRecording)->Unit(benchmark::kMillisecond);

void BM_Backward(benchmark::State& state) {
  ekf::Ekf filter = startFilter();
  ekf::RtsRecorder recorder(filter, options().noise, true, &drive().imu_measured);
  ekf::runFilter(drive().imu_measured, drive().gnss, filter, recorder);
  for (auto _ : state) {
    double sum = 0.0;
    recorder.smooth([&sum](const ekf::SmoothedEpoch& e) {
      sum += e.P_nav(0, 0);
      return true;
    });
    benchmark::DoNotOptimize(sum);
  }
  perSample(state);
}
BENCHMARK(BM_Backward)->Unit(benchmark::kMillisecond);

void BM_BackwardBefore(benchmark::State& state) {
  ekf::Ekf filter = startFilter();
  ekf::reference::ReferenceRts recorder(filter, options().noise, true);
  ekf::runFilter(drive().imu_measured, drive().gnss, filter, recorder);
  for (auto _ : state) benchmark::DoNotOptimize(recorder.smooth());
  perSample(state);
}
BENCHMARK(BM_BackwardBefore)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
