#pragma once
// One registration function per subcommand; each returns the callback's exit code via `result`.

#include <CLI/CLI.hpp>

namespace certgrasp::cli {

void register_quality(CLI::App& app, int& result);
void register_icr(CLI::App& app, int& result);
void register_grasp(CLI::App& app, int& result);
void register_render(CLI::App& app, int& result);

}  // namespace certgrasp::cli
