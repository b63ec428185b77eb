// Tests of `certgrasp grasp` (src/cli/grasp_command.cpp) through the built executable: JSON on
// stdout only, progress on stderr (silenced by --quiet), the exit code when no force-closure
// grasp exists, and agreement with the library.
// Skipped when the executable has no `grasp` subcommand (registration is done in main.cpp).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "support/cli_runner.hpp"

namespace certgrasp {
namespace {

using test_support::run_cli;

std::string cube() { return std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off"; }

class GraspCli : public testing::Test {
protected:
  void SetUp() override {
    if (run_cli("grasp --help").code != 0)
      GTEST_SKIP() << "the certgrasp executable has no 'grasp' subcommand (not registered yet)";
  }
};

TEST_F(GraspCli, JsonOnStdoutProgressOnStderrAgreesWithLibrary) {
  const test_support::CliRun r = run_cli("grasp --mesh '" + cube() +
                        "' --fingers 3 --model hard --mu 1/2 -m 4 --seed 7 --restarts 4 --best 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << "stdout is not one JSON document:\n" << r.out;
  EXPECT_NE(r.err.find("restart 1/4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("best Q so far"), std::string::npos) << r.err;
  ASSERT_TRUE(j["found"].get<bool>());
  ASSERT_GE(j["grasps"].size(), 1u);
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 7u);

  SynthesisSettings s{.model = ContactModel::hard(Exact(1, 2), 4), .fingers = 3};
  s.seed = 7;
  s.restarts = 4;
  s.best = 2;
  const SynthesisResult lib = synthesize(GraspObject::from_mesh(read_mesh(cube())), s);
  ASSERT_EQ(j["grasps"].size(), lib.grasps.size());
  for (std::size_t k = 0; k < lib.grasps.size(); ++k) {
    const auto& g = j["grasps"][k];
    EXPECT_EQ(g["contacts"].get<std::vector<int>>(), lib.grasps[k].contacts);
    EXPECT_EQ(g["quality_squared"].get<std::string>(), to_string(lib.grasps[k].exact.quality_squared));
    EXPECT_EQ(g["quality"].get<double>(), lib.grasps[k].exact.quality);
    EXPECT_EQ(g["status"].get<std::string>(), "interior");
    EXPECT_TRUE(g["local_optimum_verified"].get<bool>());
    // Q^2 is an exact rational p/q whose square root is the reported Q.
    const Exact q2(g["quality_squared"].get<std::string>());
    EXPECT_NEAR(std::sqrt(to_double(q2)), g["quality"].get<double>(), 1e-15);
  }
}

TEST_F(GraspCli, FloatArithmeticSaysNothingIsCertified) {
  const std::string args = "grasp --mesh '" + cube() + "' --fingers 3 --mu 1/2 -m 4 --seed 7 --restarts 4 --quiet";
  const test_support::CliRun f = run_cli(args + " --arith float --json");
  const test_support::CliRun c = run_cli(args + " --json");
  ASSERT_EQ(f.code, 0) << f.err;
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json jf = nlohmann::json::parse(f.out), jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jf["arithmetic"], "float");
  EXPECT_EQ(jf["exact_evaluations"], 0);
  ASSERT_EQ(jf["grasps"].size(), jc["grasps"].size());
  for (std::size_t k = 0; k < jf["grasps"].size(); ++k) {
    const auto& g = jf["grasps"][k];
    EXPECT_EQ(g["contacts"], jc["grasps"][k]["contacts"]);
    EXPECT_FALSE(g["certified"].get<bool>());
    EXPECT_TRUE(jc["grasps"][k]["certified"].get<bool>());
    EXPECT_EQ(g["verification"], "float");
    EXPECT_FALSE(g.contains("quality_squared")) << "float mode has no exact Q^2";
    EXPECT_EQ(g["quality"], jc["grasps"][k]["float_quality"]);
  }
  const test_support::CliRun human = run_cli(args + " --arith float");
  ASSERT_EQ(human.code, 0) << human.err;
  EXPECT_NE(human.out.find("(float, not certified)"), std::string::npos) << human.out;
  EXPECT_EQ(human.out.find("exact"), std::string::npos) << human.out;
}

TEST_F(GraspCli, QuietSilencesProgressAndHumanOutputIsReadable) {
  const test_support::CliRun q = run_cli("grasp --mesh '" + cube() + "' --fingers 3 --mu 1/2 -m 4 --restarts 2 --quiet");
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.err, "");
  EXPECT_NE(q.out.find("grasp 1: contacts "), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("Q^2 = "), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("local optimum (verified exactly)"), std::string::npos) << q.out;
  const test_support::CliRun jq = run_cli("grasp --mesh '" + cube() + "' --fingers 3 --mu 1/2 -m 4 --restarts 2 --quiet --json");
  ASSERT_EQ(jq.code, 0);
  EXPECT_EQ(jq.err, "");
  nlohmann::json j;
  EXPECT_NO_THROW(j = nlohmann::json::parse(jq.out)) << jq.out;
}

TEST_F(GraspCli, NoForceClosureExitsThreeWithMessage) {
  // Two hard fingers: the primitive wrenches never span R^6.
  const test_support::CliRun r = run_cli("grasp --mesh '" + cube() + "' --fingers 2 --mu 1/1000 --restarts 3 --json --quiet");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("no force-closure grasp"), std::string::npos) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  EXPECT_FALSE(j["found"].get<bool>());
  EXPECT_TRUE(j["grasps"].empty());
  EXPECT_NE(j["message"].get<std::string>().find("rank < 6"), std::string::npos);
}

TEST_F(GraspCli, BadInputExitsTwo) {
  EXPECT_EQ(run_cli("grasp --mesh '" + cube() + "' --fingers 1 --mu 1/2 --quiet").code, 2);
  EXPECT_EQ(run_cli("grasp --mesh '" + cube() + "' --fingers 13 --mu 1/2 --quiet").code, 2);
  EXPECT_EQ(run_cli("grasp --mesh '" + cube() + "' --fingers 3 --mu 1/2 --seed -4 --quiet").code, 2);
  EXPECT_EQ(run_cli("grasp --mesh '" + cube() + "' --fingers 3 --mu 1/2 --initial 0,1 --quiet").code, 2);
  EXPECT_EQ(run_cli("grasp --mesh '" + cube() + "' --fingers 3 --quiet").code, 2);  // no --mu
  const test_support::CliRun no_mesh = run_cli("grasp --fingers 3 --mu 1/2");
  EXPECT_NE(no_mesh.code, 0);
  EXPECT_NE(no_mesh.err.find("mesh"), std::string::npos) << no_mesh.err;
  EXPECT_EQ(run_cli("grasp --mesh '" + cube() + "' --mu 1/2 --quiet").code, 1);  // no --fingers
}

}  // namespace
}  // namespace certgrasp
