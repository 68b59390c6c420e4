// `tandem run -e ekf` against `tandem run -e ekf,rts` end to end, side by side in
// one run: wall time, peak memory (the child's ru_maxrss), and the forward and
// backward times the command prints.
// Run: build/bin/bench_rts_run CONFIG [CONFIG...]   (e.g. the config.yaml of `tandem sim ... --out D`)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct RunFigures {
  double wall_s = 0.0;
  double peak_mb = 0.0;
  double forward_s = 0.0;
  double backward_s = 0.0;
  bool ok = false;
};

// The seconds in the last "(... s)" of the line that starts with prefix.
double printedSeconds(const std::string& log, const std::string& prefix) {
  std::istringstream in(log);
  std::string line;
  double s = 0.0;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    const auto open = line.rfind('(');
    if (open != std::string::npos) s = std::atof(line.c_str() + open + 1);
  }
  return s;
}

RunFigures run(const std::string& config, const std::string& estimators, const std::string& out_dir) {
  RunFigures f;
  const std::string log_path = out_dir + ".log";
  const auto t0 = std::chrono::steady_clock::now();
  std::fflush(stdout);  // the child must not inherit unflushed output
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* log = std::freopen(log_path.c_str(), "w", stdout);
    if (log == nullptr) _exit(127);
    execl(TANDEM_BINARY, TANDEM_BINARY, "run", config.c_str(), "-e", estimators.c_str(), "--out", out_dir.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid) return f;
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
  f.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::ifstream in(log_path);
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  f.forward_s = printedSeconds(log, "ekf: ");
  f.backward_s = printedSeconds(log, "rts: ");
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CONFIG [CONFIG...]\n", argv[0]);
    return 2;
  }
  std::printf("%-40s %-8s %8s %9s %10s %11s\n", "config", "-e", "wall_s", "peak_MB", "forward_s", "backward_s");
  for (int i = 1; i < argc; ++i) {
    const std::string config = argv[i];
    const std::string out = "/tmp/tandem_bench_rts_run_" + std::to_string(i);
    const RunFigures ekf = run(config, "ekf", out + "_ekf");
    const RunFigures rts = run(config, "ekf,rts", out + "_rts");
    std::printf("%-40s %-8s %8.2f %9.1f %10.2f %11s%s\n", config.c_str(), "ekf", ekf.wall_s, ekf.peak_mb,
                ekf.forward_s, "-", ekf.ok ? "" : "  FAILED");
    std::printf("%-40s %-8s %8.2f %9.1f %10.2f %11.2f%s\n", config.c_str(), "ekf,rts", rts.wall_s, rts.peak_mb,
                rts.forward_s, rts.backward_s, rts.ok ? "" : "  FAILED");
    if (ekf.wall_s > 0.0 && ekf.peak_mb > 0.0) {
      std::printf("%-40s ekf,rts / ekf: wall %.2fx, peak memory %.2fx; backward / forward %.2fx\n", "",
                  rts.wall_s / ekf.wall_s, rts.peak_mb / ekf.peak_mb,
                  rts.forward_s > 0.0 ? rts.backward_s / rts.forward_s : 0.0);
    }
  }
  return 0;
}
