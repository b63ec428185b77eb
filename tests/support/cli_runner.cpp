#include "support/cli_runner.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/temp_dir.hpp"

namespace certgrasp::test_support {

CliRun run_cli(const std::string& args, const std::string& cwd) {
  const TempDirectory capture("certgrasp-cli-run");
  const std::string out = capture.file("stdout.txt"), err = capture.file("stderr.txt");
  std::string cmd = cwd.empty() ? "" : "cd " + shell_quote(cwd) + " && ";
  cmd += shell_quote(CERTGRASP_CLI) + " " + args + " >" + shell_quote(out) + " 2>" + shell_quote(err) + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

CliRun run_cli(const std::vector<std::string>& args, const std::string& cwd) {
  std::string joined;
  for (const auto& a : args) joined += (joined.empty() ? "" : " ") + shell_quote(a);
  return run_cli(joined, cwd);
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool python_package_built() {
  const std::filesystem::path dir = std::filesystem::path(CERTGRASP_CLI).parent_path() / "python" / "certgrasp";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().filename().string().starts_with("_certgrasp")) return true;
  return false;
}

bool render_can_draw() {
  return python_package_built() && std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

}  // namespace certgrasp::test_support
