// The tandem executable as a process: usage errors exit 2 (not CLI11's own codes), an unknown command is
// named, and SIGINT/SIGTERM/SIGHUP remove the temporaries of the files being written (issue 13, items 8, 10).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../io/io_test_support.h"

namespace {

namespace fs = std::filesystem;
using tandem::io::testing::readAll;
using tandem::io::testing::TempDir;

// Starts `tandem args...` with stdout and stderr into files in dir; returns its pid.
pid_t start(const std::vector<std::string>& args, const fs::path& dir) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen((dir / "stdout.txt").c_str(), "w", stdout);
    std::freopen((dir / "stderr.txt").c_str(), "w", stderr);
    std::vector<char*> argv;
    std::string exe = TANDEM_CLI;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int exitCode(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int runCli(const std::vector<std::string>& args, const fs::path& dir) { return exitCode(start(args, dir)); }

TEST(CliProcess, UsageErrorsExitTwo) {
  const TempDir tmp;
  const std::string config = std::string(TANDEM_SOURCE_DIR) + "/data/drive_0708/config.yaml";
  const std::vector<std::vector<std::string>> usage = {
      {},                                          // no command
      {"run"},                                     // missing positional
      {"run", config, "--no-such-flag"},           // unknown option
      {"run", "/no/such/config.yaml"},             // CLI11 ExistingFile check
      {"compare", config, "--series-rate", "x"},   // not a number
      {"eval", "a", "b", "c"},                     // extra positionals
      {"calib"},                                   // missing sub-subcommand
      {"outage", config, "--shard", "5/4"},        // K > N
      {"outage", config, "--shard", "0/4"},        // K < 1
      {"outage", "--merge", "a", "--runs", "3"},   // study parameters come from the shards
      {"outage", "--merge", "a", "b"},             // no --out
      {"outage"},                                  // neither a config nor --merge
  };
  for (const auto& args : usage) {
    std::string line;
    for (const std::string& a : args) line += a + " ";
    EXPECT_EQ(runCli(args, tmp.path()), 2) << line << readAll((tmp.path() / "stderr.txt").string());
  }
  EXPECT_EQ(runCli({"--help"}, tmp.path()), 0);
  EXPECT_EQ(runCli({"run", "--help"}, tmp.path()), 0);
  EXPECT_EQ(runCli({"--version"}, tmp.path()), 0);
}

TEST(CliProcess, AnUnknownCommandIsNamed) {
  const TempDir tmp;
  EXPECT_EQ(runCli({"comapre", "x.yaml"}, tmp.path()), 2);
  const std::string err = readAll((tmp.path() / "stderr.txt").string());
  EXPECT_NE(err.find("unknown command 'comapre'"), std::string::npos) << err;
}

// Interrupted while writing: the temporaries go, and no final file is partial. The signal is sent when
// a temporary is seen in the output directory, so that it always lands during a write.
TEST(CliProcess, SignalsRemoveTheTemporariesOfTheFilesBeingWritten) {
  const std::string config = std::string(TANDEM_SOURCE_DIR) + "/data/drive_0708/config.yaml";
  for (const int signal_number : {SIGTERM, SIGINT, SIGHUP}) {
    const TempDir tmp;
    const fs::path out = tmp.path() / "out";
    const pid_t pid = start({"run", config, "-e", "ekf,rts,batch", "--out", out.string()}, tmp.path());
    bool seen = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!seen && std::chrono::steady_clock::now() < deadline) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(out, ec)) {
        seen = seen || e.path().extension() == ".tmp";
      }
      if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ASSERT_TRUE(seen) << "no temporary appeared";
    kill(pid, signal_number);
    const int code = exitCode(pid);
    EXPECT_EQ(code, 128 + signal_number) << "killed by the same signal";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec)) {
      EXPECT_NE(e.path().extension(), ".tmp") << "left-over temporary " << e.path();
    }
  }
}

}  // namespace
