#pragma once
// Progress of long icr and quality runs on stderr, for a person watching: the library's progress
// reports (certgrasp/run_control.hpp) as lines "certgrasp icr: nominal region 2: 1534", at most
// one line per stage and second, and only when stderr is a terminal and the run has lasted more
// than a second (short runs, pipes, logs and the tests see nothing); --quiet silences it.
// Stopping is left to the signal handlers (interrupt.hpp), which end the process at once.

#include <string>

#include "certgrasp/run_control.hpp"

namespace certgrasp::cli {

/// The RunControl of a CLI run: no token; a progress printer unless `quiet` or stderr is not a
/// terminal. `command` names the subcommand in the lines.
RunControl terminal_progress(const std::string& command, bool quiet);

}  // namespace certgrasp::cli
