// Nothing lost on an interrupt (item 5): a long CLI run ended by SIGINT or SIGTERM
// exits with 128 + the signal number (130, 143; src/cli/interrupt.hpp), prints one line on
// stderr, and leaves neither its outputs nor a temporary file (NAME.tmp-XXXXXX) behind.
// The run: `certgrasp icr` on data/box.off with 256 cone edges per contact (1,024 wrenches; it
// takes minutes), writing --out and --ply into a fresh directory. The signal is sent once the
// child's handler is installed (read from /proc); the test then waits for the child's exit.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

class Interrupt : public certgrasp::test_support::TempDirTest {
protected:
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

  /// Starts the long icr run (stderr to dir/stderr.txt), sends `sig` after the child has
  /// executed for a moment, returns the wait status.
  int run_and_signal(int sig) {
    const std::string cli = CERTGRASP_CLI, data = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
    const std::string out = (dir_ / "result.json").string(), ply = (dir_ / "regions.ply").string();
    const std::string err = (dir_ / "stderr.txt").string();
    const pid_t child = fork();
    if (child == 0) {
      if (!std::freopen(err.c_str(), "w", stderr)) _exit(99);
      if (!std::freopen("/dev/null", "w", stdout)) _exit(99);
      // The child must not inherit an ignored or blocked SIGINT (a test runner may set them).
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      sigset_t none;
      sigemptyset(&none);
      sigprocmask(SIG_SETMASK, &none, nullptr);
      execl(cli.c_str(), cli.c_str(), "icr", "--mesh", data.c_str(), "--contacts", "2140,2212,2408,2646", "--mu",
            "1/2", "--edges", "256", "--alpha", "1/2", "--out", out.c_str(), "--ply", ply.c_str(), "--quiet",
            static_cast<char*>(nullptr));
      _exit(98);
    }
    if (child < 0) {
      ADD_FAILURE() << "fork failed";
      return -1;
    }
    // Wait until the child catches the signal (its handler is installed: bit sig - 1 of SigCgt
    // in /proc/PID/status), then a little longer so that the run is under way. Waiting longer
    // only makes the run further along; it is minutes long either way.
    const std::string status_file = "/proc/" + std::to_string(child) + "/status";
    for (bool caught = false; !caught;) {
      std::ifstream in(status_file);
      if (!in) break;  // the child is gone: waitpid reports how
      for (std::string line; std::getline(in, line);)
        if (line.rfind("SigCgt:", 0) == 0)
          caught = (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1ULL;
      if (!caught) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(child, sig);
    int status = 0;
    waitpid(child, &status, 0);
    return status;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(Interrupt, SigintLeavesNoOutputAndExits130) {
  const int status = run_and_signal(SIGINT);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(entries(), std::vector<std::string>{"stderr.txt"});
  const std::string err = slurp(dir_ / "stderr.txt");
  EXPECT_EQ(err, "certgrasp: error: interrupted by a signal; unfinished output files removed\n");
}

TEST_F(Interrupt, SigtermLeavesNoOutputAndExits143) {
  const int status = run_and_signal(SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_EQ(entries(), std::vector<std::string>{"stderr.txt"});
}

}  // namespace
