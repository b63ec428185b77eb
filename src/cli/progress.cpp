#include "progress.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <sstream>

namespace certgrasp::cli {

RunControl terminal_progress(const std::string& command, bool quiet) {
  RunControl control;
  if (quiet || isatty(STDERR_FILENO) != 1) return control;
  control.progress_interval = 1.0;
  const auto start = std::chrono::steady_clock::now();
  control.progress = [command, start](std::string_view stage, std::size_t done, std::size_t total) {
    if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
    // One write per line (std::cerr is unbuffered): a reader never sees half a line.
    std::ostringstream line;
    line << "certgrasp " << command << ": " << stage << ": " << done;
    if (total != 0 && done != total) line << "/" << total;
    if (done == total) line << " (done)";
    line << "\n";
    std::cerr << line.str() << std::flush;
  };
  return control;
}

}  // namespace certgrasp::cli
