#pragma once
// Runs the certgrasp executable of the build (CERTGRASP_CLI) as a user would, through the shell,
// and captures its exit code, stdout and stderr.

#include <string>
#include <vector>

namespace certgrasp::test_support {

struct CliRun {
  int code = -1;  ///< the exit status, or 128 + the signal number when a signal ended it
  std::string out, err;
};

/// `cd CWD && certgrasp ARGS < /dev/null` (no cd when cwd is empty); `args` is a shell fragment
/// (quote file names with shell_quote). stdout and stderr go through files in a scratch
/// directory that is removed before returning.
CliRun run_cli(const std::string& args, const std::string& cwd = "");
/// The same with each argument shell-quoted.
CliRun run_cli(const std::vector<std::string>& args, const std::string& cwd = "");

/// Whether the build holds the Python package next to the executable (python/certgrasp with its
/// extension): `certgrasp render` needs it and exits 5 without it.
bool python_package_built();
/// python_package_built() and matplotlib importable by /usr/bin/python3: render can draw.
bool render_can_draw();

/// `s` in single quotes for sh.
std::string shell_quote(const std::string& s);
/// The whole content of a file ("" when it cannot be read).
std::string slurp(const std::string& path);

}  // namespace certgrasp::test_support
