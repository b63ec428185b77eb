// Tests of include/certgrasp/mesh/nearest_point.hpp against brute force: the index returned for a
// query is at the smallest distance over all usable points (faces: CGAL's point-triangle
// distance per face, no tree; vertices: Euclidean distance to every vertex).

#include "certgrasp/mesh/nearest_point.hpp"

#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "certgrasp/errors.hpp"
#include "icr/icr_test_support.hpp"

namespace certgrasp {
namespace {

using K = CGAL::Simple_cartesian<double>;

double face_distance2(const GraspObject& g, int f, const Vec3<double>& q) {
  const auto& t = g.mesh().faces[static_cast<std::size_t>(f)];
  auto p = [&](int k) {
    const auto& v = g.mesh().vertices[static_cast<std::size_t>(t[k])];
    return K::Point_3(v[0], v[1], v[2]);
  };
  return CGAL::squared_distance(K::Point_3(q[0], q[1], q[2]), K::Triangle_3(p(0), p(1), p(2)));
}

double point_distance2(const GraspObject& g, int i, const Vec3<double>& q) {
  const auto& p = g.float_points().points[static_cast<std::size_t>(i)];
  return squared_norm(Vec3<double>{p[0] - q[0], p[1] - q[1], p[2] - q[2]});
}

TEST(NearestPoints, AreTheBruteForceNearestOnARealMesh) {
  const Mesh mesh = read_mesh(icr_test::real_mesh("elephant.off"));
  for (const PointKind kind : {PointKind::faces, PointKind::vertices}) {
    ObjectOptions o;
    o.points = kind;
    const GraspObject g = GraspObject::from_mesh(mesh, o);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    std::vector<Vec3<double>> queries;
    for (int k = 0; k < 60; ++k) queries.push_back({u(rng), u(rng), u(rng)});
    for (int i = 0; i < static_cast<int>(g.num_points()); i += 97) queries.push_back(g.float_points().points[i]);
    const std::vector<int> got = nearest_points(g, queries);
    ASSERT_EQ(got.size(), queries.size());
    for (std::size_t k = 0; k < queries.size(); ++k) {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < static_cast<int>(g.num_points()); ++i)
        if (g.usable(i))
          best = std::min(best, kind == PointKind::faces ? face_distance2(g, i, queries[k])
                                                         : point_distance2(g, i, queries[k]));
      const double mine = kind == PointKind::faces ? face_distance2(g, got[k], queries[k])
                                                   : point_distance2(g, got[k], queries[k]);
      EXPECT_TRUE(g.usable(got[k]));
      EXPECT_LE(mine, best * (1 + 1e-12) + 1e-300) << to_string(kind) << " query " << k;
    }
  }
}

TEST(NearestPoints, RefusesNonFiniteQueries) {
  const GraspObject& g = icr_test::box();
  EXPECT_TRUE(nearest_points(g, {}).empty());
  try {
    nearest_points(g, {{0, 0, 0}, {0, std::nan(""), 0}});
    ADD_FAILURE() << "a NaN query was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("query 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace certgrasp
