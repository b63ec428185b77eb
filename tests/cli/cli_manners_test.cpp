// Command-line manners of every subcommand, through the built executable: `--help` exits 0 and
// shows examples that name the subcommand, `--version` prints the version of CMakeLists.txt's
// project() line (read here from the source tree), `certgrasp --help` and the README document
// the same exit codes, option names are lower-case with hyphens (except the paper's symbols J and
// K), --quiet silences stderr where a subcommand writes a summary there, and errors are one line.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kSubcommands = {"quality", "icr", "grasp", "render"};

using certgrasp::test_support::CliRun;
using certgrasp::test_support::slurp;

class CliManners : public certgrasp::test_support::TempDirTest {
protected:
  /// Runs `certgrasp ARGS` in the source tree (so data/ paths work).
  CliRun cli(const std::string& args) const { return certgrasp::test_support::run_cli(args, CERTGRASP_SOURCE_DIR); }
};

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST_F(CliManners, EverySubcommandHelpShowsExamples) {
  for (const auto& sub : kSubcommands) {
    SCOPED_TRACE(sub);
    const CliRun r = cli(sub + " --help");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("Examples:"), std::string::npos) << r.out;
    // at least one example line that runs this very subcommand
    EXPECT_NE(r.out.find("  certgrasp " + sub + " "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--help"), std::string::npos);
  }
}

// Every option's --help shows what it takes (FILE, NUMBER, INT, LIST, the choices, ...), never
// CLI11's catch-all TEXT; spot checks of the words.
TEST_F(CliManners, EveryOptionShowsTheTypeOfItsValue) {
  for (const auto& sub : kSubcommands) {
    SCOPED_TRACE(sub);
    const CliRun r = cli(sub + " --help");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(std::regex_search(r.out, std::regex("\\bTEXT\\b"))) << r.out;
  }
  const std::string icr = cli("icr --help").out;
  EXPECT_NE(icr.find("--mesh FILE"), std::string::npos) << icr;
  EXPECT_NE(icr.find("--mu NUMBER"), std::string::npos) << icr;
  EXPECT_NE(icr.find("--model hard|sfl|sfe"), std::string::npos) << icr;
  EXPECT_NE(icr.find("--contacts LIST"), std::string::npos) << icr;
  EXPECT_NE(icr.find("--threads INT"), std::string::npos) << icr;
}

TEST_F(CliManners, TopLevelHelpListsSubcommandsAndExitCodes) {
  const CliRun r = cli("--help");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const auto& sub : kSubcommands) EXPECT_NE(r.out.find("  " + sub + " "), std::string::npos) << sub;
  EXPECT_NE(r.out.find("Exit codes:"), std::string::npos) << r.out;
  for (int code = 0; code <= 5; ++code)
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  " + std::to_string(code) + "  [a-z]"))) << code;
  EXPECT_NE(r.out.find("--version"), std::string::npos);
}

TEST_F(CliManners, ReadmeDocumentsTheSameExitCodes) {
  const std::string readme = slurp(std::string(CERTGRASP_SOURCE_DIR) + "/README.md");
  const auto at = readme.find("Exit codes:");
  ASSERT_NE(at, std::string::npos);
  const std::string section = readme.substr(at, 900);
  for (int code = 0; code <= 5; ++code)
    EXPECT_NE(section.find(std::to_string(code) + " "), std::string::npos) << code << "\n" << section;
  EXPECT_NE(section.find("matplotlib"), std::string::npos) << section;
}

TEST_F(CliManners, VersionIsTheProjectVersion) {
  const std::string cmake = slurp(std::string(CERTGRASP_SOURCE_DIR) + "/CMakeLists.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(certgrasp\s+VERSION\s+([0-9.]+))")));
  const CliRun r = cli("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "certgrasp " + m[1].str() + "\n");
}

TEST_F(CliManners, OptionNamesAreLowerCaseWithHyphens) {
  // The same concept has the same name everywhere: --mesh/--cloud for the object, --contacts for
  // point indices, --quiet/-q, --arith for the arithmetic.
  const std::regex option(R"((^|[ ,])(--[A-Za-z][A-Za-z0-9_-]*))");
  const std::set<std::string> paper_symbols = {"--J", "--K"};
  for (const auto& sub : kSubcommands) {
    SCOPED_TRACE(sub);
    const CliRun r = cli(sub + " --help");
    ASSERT_EQ(r.code, 0);
    const std::string options = r.out.substr(0, r.out.find("Examples:"));
    std::set<std::string> names;
    for (auto it = std::sregex_iterator(options.begin(), options.end(), option); it != std::sregex_iterator(); ++it)
      names.insert((*it)[2].str());
    EXPECT_FALSE(names.empty());
    for (const auto& n : names)
      if (!paper_symbols.count(n))
        EXPECT_TRUE(std::regex_match(n, std::regex("--[a-z][a-z0-9]*(-[a-z0-9]+)*"))) << n;
    if (sub != "render") {
      EXPECT_TRUE(names.count("--mesh")) << sub;
      EXPECT_TRUE(names.count("--cloud")) << sub;
      EXPECT_TRUE(names.count("--mu")) << sub;
    }
    if (sub == "quality" || sub == "icr") EXPECT_TRUE(names.count("--contacts")) << sub;
    if (sub != "render") EXPECT_TRUE(names.count("--j") && names.count("--k")) << sub << ": lower-case --j/--k";
    if (sub != "quality") EXPECT_NE(options.find("-q,--quiet"), std::string::npos) << sub;
  }
}

TEST_F(CliManners, QuietSilencesStderr) {
  const std::string result = path("result.json");
  const std::string icr = "icr --mesh data/box.off --contacts 2140,2212,2408,2646 --mu 1/2 --alpha 1/2 --out '" +
                          result + "'";
  CliRun loud = cli(icr);
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.err.find("certgrasp icr:"), std::string::npos) << loud.err;
  CliRun quiet = cli(icr + " --quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");

  const std::string grasp = "grasp --mesh data/box.off --fingers 4 --mu 1/2 --restarts 1 --json";
  loud = cli(grasp);
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.err.find("certgrasp grasp:"), std::string::npos) << loud.err;
  quiet = cli(grasp + " -q");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  ASSERT_FALSE(quiet.out.empty());
  EXPECT_EQ(quiet.out.front(), '{');  // stdout is the JSON either way
  EXPECT_EQ(loud.out.front(), '{');

  if (!certgrasp::test_support::render_can_draw())
    GTEST_SKIP() << "no Python package in this build, or matplotlib not importable: render not checked";
  const std::string render = "render '" + result + "' --png '" + path("r.png") + "' --size 200x150";
  loud = cli(render);
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.err.find("certgrasp render: wrote"), std::string::npos) << loud.err;
  quiet = cli(render + " --quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, "");
}

TEST_F(CliManners, ErrorsAreOneLineWithTheDocumentedCode) {
  struct Case {
    std::string args;
    int code;
  };
  std::vector<Case> cases = {
      {"", 1},                                    // no subcommand
      {"frobnicate", 1},                          // unknown subcommand
      {"quality --no-such-option", 1},
      {"icr --mesh data/box.off --mu 1/2 --alpha 1/2 --out -", 1},  // --contacts missing
      {"grasp --mesh data/box.off --fingers 4 --mu banana", 2},
      {"quality --mesh data/no-such-mesh.off --contacts 1,2,3,4 --mu 1/2", 2},
  };
  // Without the Python package in the build, render stops earlier: its helper is missing (exit 5).
  cases.push_back({"render no-such-result.json --png x.png", certgrasp::test_support::python_package_built() ? 2 : 5});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun r = cli(c.args);
    EXPECT_EQ(r.code, c.code) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("certgrasp: ", 0), 0u) << r.err;
  }
}

}  // namespace
