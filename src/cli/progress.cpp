#include "progress.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>

namespace certgrasp::cli {

RunControl terminal_progress(const std::string& command, bool quiet) {
  RunControl control;
  if (quiet || isatty(STDERR_FILENO) != 1) return control;
  control.progress_interval = 1.0;
  const auto start = std::chrono::steady_clock::now();
  control.progress = [command, start](std::string_view stage, std::size_t done, std::size_t total) {
    if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
    std::cerr << "certgrasp " << command << ": " << stage << ": " << done;
    if (total != 0 && done != total) std::cerr << "/" << total;
    if (done == total) std::cerr << " (done)";
    std::cerr << "\n";
  };
  return control;
}

}  // namespace certgrasp::cli
