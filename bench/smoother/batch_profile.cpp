// Profiles the batch smoother on the filter's 600 s simulated drive of one
// grade (argument: tactical | automotive | consumer): build, solve, covariance
// and output times, solver iterations, and Ceres' report of the first solve.
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../../tests/smoother/smoother_support.h"
#include "tandem/smoother/batch.h"

using namespace tandem;

int main(int argc, char** argv) {
  // Keep freed memory in the heap: Ceres allocates its per-solve buffers afresh and,
  // with glibc's defaults, every solve of a small problem page-faults them in again
  // (half of the window's time). The CLI wiring does the same (smoother_estimators.cpp).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  const std::string name = argc > 1 ? argv[1] : "tactical";
  const imu::ImuGrade grade = imu::gradeFromString(name).value_or(imu::ImuGrade::kTactical);
  auto sim = sim::simulate(tandem::testing::drive600(grade, 7));
  if (!sim.ok()) return 1;
  smoother::SmootherOptions so = tandem::testing::smootherOptionsFor(grade, true);
  if (argc > 2) so.max_iterations = std::stoi(argv[2]);
  const auto t0 = std::chrono::steady_clock::now();
  const smoother::BatchResult r = smoother::runBatch(
      sim.value().imu_measured, sim.value().gnss, tandem::testing::driveStart(sim.value()),
      tandem::testing::initialCovariance(so.noise), so);
  const auto t1 = std::chrono::steady_clock::now();
  std::size_t rows = 0;
  smoother::emitBatchOutput(r, [&](const ins::FullState&, const ekf::StateMatrix&) { ++rows; });
  const auto t2 = std::chrono::steady_clock::now();
  const auto& st = r.stats;
  std::printf(
      "%s: %zu nodes, %d solves, %d iterations, build %.3f s, solve %.3f s, covariance %.3f s, "
      "batch total %.3f s, output %zu rows %.3f s\n%s\n",
      name.c_str(), st.nodes, st.solves, st.iterations, st.build_s, st.solve_s, st.covariance_s,
      std::chrono::duration<double>(t1 - t0).count(), rows,
      std::chrono::duration<double>(t2 - t1).count(),
      std::getenv("TANDEM_REPORT") ? st.solver_report.c_str() : "");
  std::printf(
      "GNSS chi2: position %zu tested, %zu dropped, %zu re-weighted; velocity %zu tested, %zu "
      "dropped, %zu re-weighted\n",
      st.outliers.position_tested, st.outliers.position_dropped, st.outliers.position_reweighted,
      st.outliers.velocity_tested, st.outliers.velocity_dropped, st.outliers.velocity_reweighted);
  return 0;
}
