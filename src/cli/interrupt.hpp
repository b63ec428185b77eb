#pragma once
// Ending a run by a signal without losing anything: SIGINT, SIGTERM and SIGHUP remove the
// temporary files of output writes in progress (io/atomic_file.hpp) and end the process with
// exit code 128 + the signal number: 130 for SIGINT (Ctrl-C), 143 for SIGTERM, 129 for SIGHUP.
// Every output is written to a temporary file and renamed when complete, so after a signal an
// output either exists whole (renamed before the signal) or not at all, and no temporary file
// remains. Signal handling lives in the CLI only; the library never ends the process.
// The CLI ends at once rather than requesting a stop on a cancellation token
// (certgrasp/run_control.hpp): _exit needs no poll, so even a long qhull step cannot delay it, and
// there is nothing to unwind. The token is for callers that must keep their process (the Python
// module turns Ctrl-C into a stop request and KeyboardInterrupt).

namespace certgrasp::cli {

/// Exit code of a run ended by SIGINT (documented in the README with the other codes).
inline constexpr int kInterrupted = 130;

/// Installs the handlers (sigaction; the default disposition is restored inside the handler so
/// a second signal ends the process at once). Call once, first thing in main.
void install_interrupt_handlers();

}  // namespace certgrasp::cli
