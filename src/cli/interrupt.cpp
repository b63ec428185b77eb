#include "interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include "certgrasp/io/atomic_file.hpp"

namespace certgrasp::cli {

namespace {

extern "C" void on_termination_signal(int sig) {
  // Async-signal-safe only: unlink(2) on registered names, write(2), _exit(2).
  signal(sig, SIG_DFL);
  remove_pending_temporary_files();
  static const char kMessage[] = "certgrasp: error: interrupted by a signal; unfinished output files removed\n";
  const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  (void)ignored;
  _exit(128 + sig);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_termination_signal;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaddset(&sa.sa_mask, SIGHUP);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal ignored at start (nohup, a background job in a non-interactive shell) stays ignored.
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sig, &sa, nullptr);
  }
}

}  // namespace certgrasp::cli
