// Runs the C++ program of docs/tutorial.md: the region between the markers below must be the
// tutorial's ```cpp block character for character (checked here), and it is compiled into this
// test with its main() renamed, run in a temporary directory that has the source tree's data/,
// and its output compared with what the tutorial says it prints.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.hpp"

#define main certgrasp_tutorial_main
// [tutorial]
#include <iostream>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/report/region_ply.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

int main() {
  using namespace certgrasp;
  const GraspObject object = GraspObject::from_mesh(read_mesh("data/box.off"));
  const ContactModel model = ContactModel::hard(parse_rational("1/2"), 8);

  const SynthesisSettings search{.model = model, .fingers = 4};  // 4 fingers, seed 1, 8 restarts
  const std::vector<int> contacts = synthesize(object, search).grasps.at(0).contacts;

  const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(contacts), model,
                                                object.torque_frame<Exact>());
  const ClosureResult<Exact> q = evaluate_closure(convex_hull(w.wrenches));
  std::cout << to_string(q.status) << ", Q = " << format_double(q.quality)
            << ", Q^2 = " << to_string(q.quality_squared) << "\n";

  IcrSettings settings{.model = model, .contacts = contacts};
  settings.alpha = parse_rational("1/5");
  const IcrResult<Exact> icr = independent_contact_regions<Exact>(object, settings);
  std::cout << "Q_r = " << format_double(icr.qr) << ", faces per region:";
  for (const auto& region : icr.certified().regions) std::cout << " " << region.size();
  std::cout << "\n";

  // A picture: the mesh with one colour per region, for MeshLab (or use `certgrasp render`).
  report::write_region_ply("regions.ply", object, icr.certified().regions, contacts);
  return 0;
}
// [/tutorial]
#undef main

namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string between(const std::string& text, const std::string& begin, const std::string& end) {
  const auto a = text.find(begin);
  if (a == std::string::npos) return "";
  const auto b = text.find(end, a + begin.size());
  return b == std::string::npos ? "" : text.substr(a + begin.size(), b - a - begin.size());
}

TEST(Tutorial, CppSnippetIsTheTutorials) {
  const std::string md = slurp(std::string(CERTGRASP_SOURCE_DIR) + "/docs/tutorial.md");
  const std::string self = slurp(std::string(CERTGRASP_SOURCE_DIR) + "/tests/cli/tutorial_test.cpp");
  const std::string snippet = between(md, "```cpp\n", "```");
  ASSERT_FALSE(snippet.empty());
  EXPECT_EQ(between(self, "// [tutorial]\n", "// [/tutorial]"), snippet);
}

TEST(Tutorial, CppSnippetRunsAndPrintsWhatTheTutorialSays) {
  const certgrasp::test_support::TempDirectory scratch("certgrasp-tutorial");
  const fs::path& dir = scratch.path();
  fs::create_directory_symlink(fs::path(CERTGRASP_SOURCE_DIR) / "data", dir / "data");
  const fs::path old = fs::current_path();
  fs::current_path(dir);
  testing::internal::CaptureStdout();
  const int code = certgrasp_tutorial_main();
  const std::string out = testing::internal::GetCapturedStdout();
  const bool ply = fs::is_regular_file(dir / "regions.ply");
  fs::current_path(old);
  EXPECT_EQ(code, 0);
  EXPECT_TRUE(ply);
  // The values the tutorial states; Q and Q_r to 1e-12 (their last bits may move with the generator).
  double q = 0, qr = 0;
  char regions[64] = {};
  ASSERT_EQ(std::sscanf(out.c_str(), "interior, Q = %lf, Q^2 = %*s\nQ_r = %lf, faces per region: %63[0-9 ]", &q, &qr,
                        regions),
            3)
      << out;
  EXPECT_NEAR(q / 0.3515651115720474, 1, 1e-12);
  EXPECT_NEAR(qr / 0.070313022314409487, 1, 1e-12);
  EXPECT_EQ(std::string(regions), "100 114 101 131");
  const std::string md = slurp(std::string(CERTGRASP_SOURCE_DIR) + "/docs/tutorial.md");
  EXPECT_NE(md.find("faces per region: 100 114 101 131"), std::string::npos);
}

}  // namespace
