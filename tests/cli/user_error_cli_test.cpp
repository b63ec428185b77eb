// User mistakes on the command line are exit 1 (bad command line) or 2 (bad input value), or 5
// for a helper program that is not usable, each with a one-line message naming what is wrong;
// never 4 (internal error), never silently ignored. Every case here was a finding: an option that
// does not apply used to be ignored, `render --python /bin/false` ended with the helper's own exit
// code 1 ("bad command line"), `/bin/true` with 0 and no picture, a 100,000-character title with a
// matplotlib traceback. docs/robustness.md, section "User errors and exit codes".

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using certgrasp::test_support::CliRun;
using certgrasp::test_support::python_package_built;
using certgrasp::test_support::render_can_draw;

const std::string kBoxGrasp = "--mesh data/box.off --contacts 2140,2212,2408,2646";
const std::string kCloudGrasp = "--cloud data/sphere_cloud.xyz --contacts 448,1587,1604,431";

class UserErrorCli : public certgrasp::test_support::TempDirTest {
protected:
  /// Runs `certgrasp ARGS` in the source tree (so data/ paths work).
  CliRun cli(const std::string& args) const { return certgrasp::test_support::run_cli(args, CERTGRASP_SOURCE_DIR); }

  /// Expects exit `code` with one line on stderr holding `fragment`.
  void expect_refused(const std::string& args, int code, const std::string& fragment) const {
    SCOPED_TRACE(args);
    const CliRun r = cli(args);
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(r.err.rfind("certgrasp: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << r.err;
  }

  /// A RESULT.json of icr on the box, made once per test that needs it.
  std::string icr_result() const {
    const std::string result = path("result.json");
    const CliRun r = cli("icr " + kBoxGrasp + " --mu 1/2 --alpha 1/2 -q --out '" + result + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    return result;
  }
};

TEST_F(UserErrorCli, ModelOptionsThatTheModelDoesNotUseAreRefused) {
  for (const std::string sub : {"quality", "icr", "grasp"}) {
    const std::string base = sub == "grasp" ? "grasp --mesh data/box.off --fingers 4 --mu 1/2"
                             : sub == "icr" ? "icr " + kBoxGrasp + " --mu 1/2 --alpha 1/2 --out -"
                                            : "quality " + kBoxGrasp + " --mu 1/2";
    expect_refused(base + " --mu-torsion 1/10", 1, "--mu-torsion does not apply: the hard model has no torsional");
    expect_refused(base + " --model hard --J 8", 1, "--j does not apply");
    expect_refused(base + " --K 3", 1, "--k does not apply");
    expect_refused(base + " --model sfl --mu-torsion 1/10 --K 2", 1, "--k does not apply");
    expect_refused(base + " --model sfe --mu-torsion 1/10 --edges 8", 1, "--edges does not apply");
    expect_refused(base + " --model sfe --mu-torsion 1/10 -m 8", 1, "--edges does not apply");
    // Also when the value given is the default: the user asked for something that is not done.
    expect_refused(base + " --neighbours 8", 1, "--neighbours does not apply: it is an option of point clouds");
    expect_refused(base + " --cloud-normals outward", 1, "--cloud-normals does not apply");
  }
  expect_refused("quality " + kCloudGrasp + " --mu 1/2 --points vertices", 1,
                 "--points does not apply: the contact points of a point cloud are its points");
}

TEST_F(UserErrorCli, ModelOptionsAreAcceptedWhereTheyApply) {
  for (const std::string opts : {"--model sfl --mu-torsion 1/10 --edges 6", "--model sfe --mu-torsion 1/10 --J 4 --K 2",
                                 "--model hard --edges 6"}) {
    const CliRun r = cli("quality " + kBoxGrasp + " --mu 1/2 --json " + opts);
    EXPECT_EQ(r.code, 0) << opts << ": " << r.err;
  }
  const CliRun r = cli("quality " + kCloudGrasp + " --mu 1/2 --neighbours 6 --cloud-normals outward --json");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(UserErrorCli, GraspOptionsWithAWrenchFileAreRefused) {
  const std::string base = "quality --wrenches data/cross_polytope.txt";
  for (const std::string opt : {"--mu 1/2", "--model hard", "--edges 8", "--mu-torsion 1/10", "--j 8", "--k 3",
                                "--linearisation outer", "--rho 2", "--center 0,0,0", "--points vertices",
                                "--neighbours 4", "--cloud-normals inward", "--contacts 1,2,3", "--kappa 1",
                                "--normal-uncertainty 5"})
    expect_refused(base + " " + opt, 1,
                   opt.substr(0, opt.find(' ')) + " does not apply: it describes a grasp on an object");
  // The paper's names --J and --K are aliases of --j and --k: refused alike, by the canonical name.
  expect_refused(base + " --J 8", 1, "--j does not apply: it describes a grasp on an object");
  expect_refused(base + " --K 3", 1, "--k does not apply: it describes a grasp on an object");
  const CliRun r = cli(base + " --arith exact --cross-check --json");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(UserErrorCli, SynthesisOptionsNeedContactsAuto) {
  const std::string base = "icr " + kBoxGrasp + " --mu 1/2 --alpha 1/2 --out " + path("r.json");
  for (const std::string opt : {"--fingers 4", "--seed 3", "--restarts 2", "--time-budget 5"})
    expect_refused(base + " " + opt, 1, opt.substr(0, opt.find(' ')) + " does not apply: it sets the synthesis");
  EXPECT_FALSE(fs::exists(path("r.json")));
}

// One convention for machine results (README, "Output"): --json prints the JSON on stdout,
// --out FILE writes the same JSON atomically ('-' is stdout); they exclude each other; icr needs
// one of them. The JSON is the same either way (up to the timings).
TEST_F(UserErrorCli, EverySubcommandWritesItsJsonByJsonOrOut) {
  // Drops every timing ("timings", "seconds", "seconds_*"), at any depth.
  std::function<Json(Json)> without_times = [&](Json j) {
    if (j.is_object()) {
      Json out = Json::object();
      for (auto it = j.begin(); it != j.end(); ++it)
        if (it.key() != "timings" && it.key().rfind("seconds", 0) != 0) out[it.key()] = without_times(it.value());
      return out;
    }
    if (j.is_array())
      for (auto& x : j) x = without_times(x);
    return j;
  };
  const std::vector<std::string> commands = {
      "quality " + kBoxGrasp + " --mu 1/2",
      "grasp --mesh data/box.off --fingers 4 --mu 1/2 --restarts 1 --iterations 3 --no-verify -q "
      "--initial 2140,2212,2408,2646",
      "icr " + kBoxGrasp + " --mu 1/2 --alpha 1/2 -q"};
  for (const std::string& c : commands) {
    SCOPED_TRACE(c);
    const CliRun a = cli(c + " --json");
    ASSERT_EQ(a.code, 0) << a.err;
    const CliRun b = cli(c + " --out " + path("out.json"));
    ASSERT_EQ(b.code, 0) << b.err;
    const Json from_file = Json::parse(certgrasp::test_support::slurp(path("out.json")));
    EXPECT_TRUE(without_times(from_file) == without_times(Json::parse(a.out)));
    const CliRun d = cli(c + " --out -");
    ASSERT_EQ(d.code, 0) << d.err;
    EXPECT_TRUE(without_times(Json::parse(d.out)) == without_times(Json::parse(a.out)));
    expect_refused(c + " --json --out " + path("never.json"), 1, "excludes");
    EXPECT_FALSE(fs::exists(path("never.json")));
    fs::remove(path("out.json"));
  }
  expect_refused("icr " + kBoxGrasp + " --mu 1/2 --alpha 1/2", 2, "--out RESULT.json (or --json for stdout) is required");
}

TEST_F(UserErrorCli, MinSpacingNeedsMoreThanOneGrasp) {
  const std::string base = "grasp --mesh data/box.off --fingers 4 --mu 1/2 --restarts 2 -q --json";
  expect_refused(base + " --min-spacing 3", 1, "--min-spacing does not apply: it is the distance between returned");
  expect_refused(base + " --best 1 --min-spacing 3", 1, "--best is 1");
  const CliRun r = cli(base + " --best 2 --min-spacing 1");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(UserErrorCli, RenderHelperThatIsNotAPythonWithThePackageIsAMissingHelper) {
  if (!python_package_built()) GTEST_SKIP() << "built without the Python package: render exits 5 before the check";
  const std::string result = icr_result();
  const std::string png = path("r.png");
  const std::string base = "render '" + result + "' --png '" + png + "' --python ";
  expect_refused(base + "/bin/false", 5,
                 "/bin/false is not a Python that can import the package certgrasp (the check `/bin/false -c "
                 "'import certgrasp.render'` exited with status 1)");
  expect_refused(base + "/bin/true", 5, "/bin/true is not a Python that can import the package certgrasp");
  expect_refused(base + "/bin/true", 5, "did not print what a Python would");
  expect_refused(base + "/bin/sh", 5, "exited with status 2: ");  // sh says why, on the same line
  expect_refused(base + "'" + path("no-such-python") + "'", 5, "cannot run");
  // A Python that does not see the package (an empty PYTHONPATH directory replaces nothing: the
  // check runs with the package on the path; -I ignores PYTHONPATH).
  const std::string isolated = write("python-isolated", "#!/bin/sh\nexec /usr/bin/python3 -I \"$@\"\n");
  fs::permissions(isolated, fs::perms::owner_all);
  expect_refused(base + "'" + isolated + "'", 5, "No module named 'certgrasp'");
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(UserErrorCli, RenderTitleIsLimitedTo500Characters) {
  const std::string result = icr_result();
  const std::string png = path("r.png");
  // Refused before any helper runs (was a matplotlib traceback: "raster overflow").
  expect_refused("render '" + result + "' --png '" + png + "' --title " + std::string(100000, 'a'), 2,
                 "title: at most 500 characters fit a picture (got '100000 characters')");
  // Characters, not bytes: 500 two-byte characters are fine, 501 are not.
  std::string e_acute;
  for (int i = 0; i < 501; ++i) e_acute += "\xc3\xa9";
  expect_refused("render '" + result + "' --png '" + png + "' --title '" + e_acute + "'", 2, "got '501 characters'");
  EXPECT_FALSE(fs::exists(png));
  if (!render_can_draw()) GTEST_SKIP() << "matplotlib not importable by /usr/bin/python3: drawing not checked";
  const CliRun r = cli("render '" + result + "' --png '" + png + "' --size 200x150 --views 1 -q --title '" +
                       e_acute.substr(2) + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(png));
}

TEST_F(UserErrorCli, RenderRegionsOfAGraspResultAreRefused) {
  if (!render_can_draw()) GTEST_SKIP() << "matplotlib not importable by /usr/bin/python3";
  CliRun r = cli("grasp --mesh data/box.off --fingers 4 --mu 1/2 --restarts 1 -q --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string grasp = write("grasp.json", r.out);
  const std::string png = path("g.png");
  expect_refused("render '" + grasp + "' --png '" + png + "' --regions nominal", 2,
                 "regions: a result of grasp has no regions (got 'nominal')");
  expect_refused("render '" + grasp + "' --png '" + png + "' --regions certified", 2, "has no regions");
  EXPECT_FALSE(fs::exists(png));
  r = cli("render '" + grasp + "' --png '" + png + "' --size 200x150 --views 1 -q");
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
