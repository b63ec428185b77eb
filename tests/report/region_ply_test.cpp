// The coloured PLY of regions, read back by an independent parser of ASCII PLY (header, then one
// record per line) and compared with the colours the rule gives: palette by finger, contacts
// dark, every other point grey.
#include "certgrasp/report/region_ply.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/mesh/point_cloud.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp::report {
namespace {

namespace fs = std::filesystem;

using RegionPly = test_support::TempDirTest;

/// The colours of the records of `element` (the last three integers of each record line).
std::vector<Rgb> element_colors(const std::string& file, const std::string& element) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::pair<std::string, std::size_t>> elements;
  std::vector<bool> coloured;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream s(line);
    std::string kw, name;
    s >> kw;
    if (kw == "element") {
      std::size_t n = 0;
      s >> name >> n;
      elements.push_back({name, n});
      coloured.push_back(false);
    } else if (kw == "property" && line.find(" blue") != std::string::npos) {
      coloured.back() = true;
    }
  }
  std::vector<Rgb> out;
  for (std::size_t e = 0; e < elements.size(); ++e)
    for (std::size_t i = 0; i < elements[e].second; ++i) {
      std::getline(in, line);
      if (elements[e].first != element) continue;
      EXPECT_TRUE(coloured[e]) << element << " has no colour properties";
      std::istringstream s(line);
      std::vector<std::string> tokens;
      for (std::string t; s >> t;) tokens.push_back(t);
      const std::size_t k = tokens.size();
      out.push_back({static_cast<unsigned char>(std::stoi(tokens[k - 3])),
                     static_cast<unsigned char>(std::stoi(tokens[k - 2])),
                     static_cast<unsigned char>(std::stoi(tokens[k - 1]))});
    }
  return out;
}

void expect_colors(const std::vector<Rgb>& got, std::size_t n, const std::vector<std::vector<int>>& regions,
                   const std::vector<int>& contacts) {
  ASSERT_EQ(got.size(), n);
  const std::set<int> starts(contacts.begin(), contacts.end());
  for (std::size_t p = 0; p < n; ++p) {
    int finger = -1;
    for (std::size_t i = 0; i < regions.size(); ++i)
      for (int q : regions[i])
        if (q == static_cast<int>(p)) finger = static_cast<int>(i);
    const Rgb want = starts.count(static_cast<int>(p)) ? kContactColor
                     : finger >= 0 ? region_palette()[finger % region_palette().size()]
                                   : kBackgroundColor;
    EXPECT_EQ(got[p], want) << "point " << p;
  }
}

TEST_F(RegionPly, FaceRegionsColourTheFaces) {
  const GraspObject object = GraspObject::from_mesh(read_mesh(std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off"));
  const std::size_t n = object.num_points();
  ASSERT_GE(n, 10u);
  // Nine regions: the ninth wraps around to the first colour.
  std::vector<std::vector<int>> regions;
  for (int i = 0; i < 9 && static_cast<std::size_t>(i) + 1 < n; ++i) regions.push_back({i + 1});
  const std::vector<int> contacts{0};
  write_region_ply(path("faces.ply"), object, regions, contacts);
  expect_colors(element_colors(path("faces.ply"), "face"), n, regions, contacts);
  EXPECT_EQ(element_colors(path("faces.ply"), "face")[9], region_palette()[0]);
}

TEST_F(RegionPly, VertexRegionsColourTheVertices) {
  ObjectOptions o;
  o.points = PointKind::vertices;
  const GraspObject object =
      GraspObject::from_mesh(read_mesh(std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off"), o);
  const std::vector<std::vector<int>> regions{{1, 2}, {3}};
  write_region_ply(path("vertices.ply"), object, regions, {4});
  expect_colors(element_colors(path("vertices.ply"), "vertex"), object.num_points(), regions, {4});
}

TEST_F(RegionPly, CloudRegionsAreColouredPoints) {
  const GraspObject object = GraspObject::from_cloud(
      read_point_cloud(std::string(CERTGRASP_SOURCE_DIR) + "/data/sphere_cloud.xyz"), CloudOptions{});
  const std::vector<std::vector<int>> regions{{10, 11, 12}, {20}, {30, 31}};
  write_region_ply(path("cloud.ply"), object, regions, {10, 40});
  expect_colors(element_colors(path("cloud.ply"), "vertex"), object.num_points(), regions, {10, 40});
}

TEST_F(RegionPly, PointOutOfRangeIsAnInputError) {
  const GraspObject object = GraspObject::from_mesh(read_mesh(std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off"));
  const int n = static_cast<int>(object.num_points());
  EXPECT_THROW(region_colors(object, {{n}}, {}), InputError);
  EXPECT_THROW(region_colors(object, {}, {-1}), InputError);
  EXPECT_THROW(write_region_ply(path("bad.ply"), object, {{0}}, {n}), InputError);
  EXPECT_FALSE(fs::exists(path("bad.ply")));
}

}  // namespace
}  // namespace certgrasp::report
