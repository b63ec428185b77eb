// The progress lines of `certgrasp icr` and `certgrasp quality` (src/cli/progress.hpp): on a
// terminal, once a run has lasted a second, lines "certgrasp icr: STAGE: COUNT"; none with
// --quiet, none when stderr is not a terminal (every other CLI test). The runs are the long ones
// of tests/robustness/interrupt_test.cpp (minutes), run on a pseudo-terminal and ended by SIGINT:
// the exit code stays 130 and the interrupt line comes last.

#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "support/temp_dir.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct TerminalRun {
  std::string output;  ///< everything the CLI wrote on the terminal (stderr and stdout)
  int status = -1;
};

/// Runs the CLI with `args` (and the environment variables `env` added) on a raw pseudo-terminal,
/// sends SIGINT once the output holds `until` (or after `seconds`), and collects the output to the end.
TerminalRun run_on_terminal(const std::vector<std::string>& args, const std::string& until, double seconds,
                            const std::vector<std::pair<std::string, std::string>>& env = {}) {
  termios raw{};
  cfmakeraw(&raw);
  int master = -1;
  const std::string cli = CERTGRASP_CLI;
  const pid_t child = forkpty(&master, nullptr, &raw, nullptr);
  if (child == 0) {
    signal(SIGINT, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    std::vector<char*> argv{const_cast<char*>(cli.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(cli.c_str(), argv.data());
    _exit(98);
  }
  TerminalRun run;
  if (child < 0) {
    ADD_FAILURE() << "forkpty failed";
    return run;
  }
  const auto start = Clock::now();
  bool signalled = false;
  for (;;) {
    if (!signalled && ((!until.empty() && run.output.find(until) != std::string::npos) ||
                       std::chrono::duration<double>(Clock::now() - start).count() > seconds)) {
      kill(child, SIGINT);
      signalled = true;
    }
    pollfd p{master, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char buffer[4096];
    const ssize_t n = read(master, buffer, sizeof buffer);
    if (n <= 0) break;  // EIO once the child has closed the terminal
    run.output.append(buffer, static_cast<std::size_t>(n));
  }
  close(master);
  waitpid(child, &run.status, 0);
  return run;
}

const std::string kInterrupted = "certgrasp: error: interrupted by a signal; unfinished output files removed\n";

std::vector<std::string> long_icr(const certgrasp::test_support::TempDirectory& dir) {
  const std::string data = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
  return {"icr",    "--mesh",  data, "--contacts", "2140,2212,2408,2646", "--mu", "1/2", "--edges", "256",
          "--alpha", "1/2", "--out", dir.file("result.json")};
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

TEST(CliProgress, IcrShowsProgressOnATerminal) {
  const certgrasp::test_support::TempDirectory dir;
  const TerminalRun run = run_on_terminal(long_icr(dir), "certgrasp icr: ", 120);
  ASSERT_TRUE(WIFEXITED(run.status));
  EXPECT_EQ(WEXITSTATUS(run.status), 130);
  EXPECT_EQ(run.output.rfind("certgrasp icr: ", 0), 0u) << run.output;
  EXPECT_TRUE(ends_with(run.output, kInterrupted)) << run.output;
}

TEST(CliProgress, QuietSilencesIt) {
  const certgrasp::test_support::TempDirectory dir;
  std::vector<std::string> args = long_icr(dir);
  args.push_back("--quiet");
  const TerminalRun run = run_on_terminal(args, "", 3);
  ASSERT_TRUE(WIFEXITED(run.status));
  EXPECT_EQ(WEXITSTATUS(run.status), 130);
  EXPECT_EQ(run.output, kInterrupted);
}

TEST(CliProgress, QualityShowsTheCertificate) {
  // 1408 contacts x 8 primitives: minutes of exact hull, beyond the default hull-size limit.
  std::string grasp;
  for (int p = 0; p < 2816; p += 2) grasp += (grasp.empty() ? "" : ",") + std::to_string(p);
  const std::string data = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
  const TerminalRun run =
      run_on_terminal({"quality", "--mesh", data, "--contacts", grasp, "--mu", "1/2", "--arith", "exact"},
                      "\n", 120, {{"CERTGRASP_MAX_GRASP_WRENCHES", "20000"}});
  ASSERT_TRUE(WIFEXITED(run.status));
  EXPECT_EQ(WEXITSTATUS(run.status), 130);
  EXPECT_EQ(run.output.rfind("certgrasp quality: exact hull: ", 0), 0u) << run.output;
}

}  // namespace
