// Tests of include/certgrasp/mesh/contact_points.hpp.

#include "certgrasp/mesh/contact_points.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mass_properties.hpp"
#include "certgrasp/mesh/mesh_io.hpp"

namespace certgrasp {
namespace {

std::string data_file(const std::string& name) { return std::string(CERTGRASP_SOURCE_DIR) + "/data/" + name; }

std::string real_mesh(const std::string& name) {
  const std::string dir = CERTGRASP_TEST_DATA_DIR;
  const std::string path = dir + "/" + name;
  if (!std::filesystem::exists(path)) {
    const std::string cmd = std::string("sh '") + CERTGRASP_SOURCE_DIR + "/scripts/fetch_test_data.sh' '" + dir + "'";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << "fetch_test_data.sh failed";
  }
  return path;
}

Vec3<Exact> exact_vertex(const Mesh& m, int i) {
  return {exact_from_double(m.vertices[i][0]), exact_from_double(m.vertices[i][1]),
          exact_from_double(m.vertices[i][2])};
}

TEST(PointKind, ParseAndPrint) {
  EXPECT_EQ(parse_point_kind("faces"), PointKind::faces);
  EXPECT_EQ(parse_point_kind("vertices"), PointKind::vertices);
  EXPECT_EQ(to_string(PointKind::faces), "faces");
  EXPECT_EQ(to_string(PointKind::vertices), "vertices");
  EXPECT_THROW(parse_point_kind("Faces"), InputError);
  EXPECT_THROW(parse_point_kind(""), InputError);
  EXPECT_THROW(parse_point_kind("edges"), InputError);
}

TEST(ContactPoints, CubeFacesExact) {
  Mesh m = read_mesh(data_file("cube.off"));
  MeshTopology t = mesh_topology(m);
  ContactPointSet<Exact> cp = contact_points<Exact>(m, t, PointKind::faces);
  ASSERT_EQ(cp.size(), 12u);
  EXPECT_EQ(cp.kind, PointKind::faces);
  EXPECT_TRUE(cp.exact_normals);
  ASSERT_EQ(cp.normals.size(), 12u);
  ASSERT_EQ(cp.neighbour_offsets.size(), 13u);
  for (int f = 0; f < 12; ++f) {
    SCOPED_TRACE(f);
    const auto a = exact_vertex(m, m.faces[f][0]), b = exact_vertex(m, m.faces[f][1]),
               c = exact_vertex(m, m.faces[f][2]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(cp.points[f][k], (a[k] + b[k] + c[k]) / 3);
    // The cube's faces are axis aligned with area 2: the inward normal is -4 times the outward axis.
    const Vec3<Exact>& n = cp.normals[f];
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (n[k] != 0) {
        EXPECT_EQ(axis, -1);
        axis = k;
      }
    ASSERT_GE(axis, 0);
    EXPECT_EQ(abs(n[axis]), Exact(4));
    // Inward: opposite to the side the face lies on.
    EXPECT_LT(n[axis] * a[axis], 0);
    EXPECT_EQ(cp.num_neighbours(f), 3);
  }
}

TEST(ContactPoints, InwardOnConvexMeshes) {
  for (const char* name : {"ellipsoid.off", "cylinder.off", "box.off", "tetra.off"}) {
    SCOPED_TRACE(name);
    Mesh m = read_mesh(data_file(name));
    const Vec3<Exact> c = solid_properties(m).centroid;
    MeshTopology t = mesh_topology(m);
    for (PointKind kind : {PointKind::faces, PointKind::vertices}) {
      ContactPointSet<Exact> cp = contact_points<Exact>(m, t, kind);
      Vec3<Exact> total{0, 0, 0};
      for (std::size_t i = 0; i < cp.size(); ++i) {
        // Convex solid: the inward normal points from the surface point towards the centroid.
        ASSERT_LT(dot(cp.normals[i], cp.points[i] - c), 0) << to_string(kind) << " " << i;
        total = total + cp.normals[i];
      }
      // Closed surface: the face normals (and hence the vertex normals) sum to zero exactly.
      for (int k = 0; k < 3; ++k) EXPECT_EQ(total[k], Exact(0)) << to_string(kind);
    }
  }
}

TEST(ContactPoints, NormalIsTwiceTheAreaVector) {
  Mesh m = read_mesh(data_file("ellipsoid.off"));
  MeshTopology t = mesh_topology(m);
  auto cp = contact_points<Exact>(m, t, PointKind::faces);
  for (std::size_t f = 0; f < m.faces.size(); f += 97) {
    const auto a = exact_vertex(m, m.faces[f][0]), b = exact_vertex(m, m.faces[f][1]),
               c = exact_vertex(m, m.faces[f][2]);
    const Vec3<Exact> expect = cross(c - a, b - a);  // straight mpq, the documented formula
    EXPECT_EQ(cp.normals[f], expect) << f;
    // Orthogonal to the face edges.
    EXPECT_EQ(dot(cp.normals[f], b - a), 0);
    EXPECT_EQ(dot(cp.normals[f], c - a), 0);
  }
}

TEST(ContactPoints, VerticesAreSumsOfIncidentFaceNormals) {
  Mesh m = read_mesh(data_file("cylinder.off"));
  MeshTopology t = mesh_topology(m);
  auto faces = contact_points<Exact>(m, t, PointKind::faces);
  auto verts = contact_points<Exact>(m, t, PointKind::vertices);
  EXPECT_EQ(verts.kind, PointKind::vertices);
  EXPECT_FALSE(verts.exact_normals);
  ASSERT_EQ(verts.size(), m.vertices.size());
  std::vector<Vec3<Exact>> expect(m.vertices.size(), Vec3<Exact>{0, 0, 0});
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) expect[m.faces[f][k]] = expect[m.faces[f][k]] + faces.normals[f];
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    EXPECT_EQ(verts.normals[v], expect[v]) << v;
    EXPECT_EQ(verts.points[v], exact_vertex(m, static_cast<int>(v))) << v;
    EXPECT_EQ(verts.num_neighbours(static_cast<int>(v)), t.num_vertex_neighbours(static_cast<int>(v)));
  }
  EXPECT_EQ(verts.neighbours, t.vertex_neighbours);
  EXPECT_EQ(faces.neighbours, t.face_neighbours);
}

TEST(ContactPoints, DoubleMatchesExactOnDyadicMeshes) {
  // With coordinates in 2^-20 Z and |x| <= 1, sums, differences and cross products are exact in
  // double; the centroid's division by 3 is correctly rounded. So the double path must agree
  // bit for bit with the rounded exact values.
  for (const char* name : {"ellipsoid.off", "box.off", "cube.off"}) {
    SCOPED_TRACE(name);
    Mesh m = read_mesh(data_file(name));
    MeshTopology t = mesh_topology(m);
    for (PointKind kind : {PointKind::faces, PointKind::vertices}) {
      auto ex = contact_points<Exact>(m, t, kind);
      auto fl = contact_points<double>(m, t, kind);
      ASSERT_EQ(ex.size(), fl.size());
      EXPECT_EQ(fl.exact_normals, ex.exact_normals);
      EXPECT_EQ(fl.neighbours, ex.neighbours);
      for (std::size_t i = 0; i < ex.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(fl.points[i][k], to_double(ex.points[i][k])) << i;
          ASSERT_EQ(fl.normals[i][k], to_double(ex.normals[i][k])) << i;
        }
      }
    }
  }
}

TEST(ContactPoints, RealMeshesHaveThreeFaceNeighbours) {
  for (const char* name : {"elephant.off", "fandisk.off"}) {
    SCOPED_TRACE(name);
    Mesh m = read_mesh(real_mesh(name));
    MeshTopology t = mesh_topology(m);
    auto cp = contact_points<Exact>(m, t, PointKind::faces);
    Vec3<Exact> total{0, 0, 0};
    for (std::size_t f = 0; f < cp.size(); ++f) {
      ASSERT_EQ(cp.num_neighbours(static_cast<int>(f)), 3) << f;
      total = total + cp.normals[f];
    }
    for (int k = 0; k < 3; ++k) EXPECT_EQ(total[k], Exact(0));
  }
}

TEST(ContactPoints, ZeroAreaFaceHasZeroNormal) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}, {0, 0, 3}, {0, 1, 3}};
  MeshTopology t = mesh_topology(m);
  auto ex = contact_points<Exact>(m, t, PointKind::faces);
  auto fl = contact_points<double>(m, t, PointKind::faces);
  EXPECT_TRUE(is_zero(ex.normals[0]));  // collinear
  EXPECT_TRUE(is_zero(ex.normals[1]));  // repeated vertex
  EXPECT_FALSE(is_zero(ex.normals[2]));
  EXPECT_TRUE(is_zero(fl.normals[0]));
  EXPECT_TRUE(is_zero(fl.normals[1]));
  EXPECT_EQ(ex.points[0][0], Exact(1));
  EXPECT_EQ(ex.num_neighbours(1), 0);
  // A vertex no face uses has a zero normal too.
  m.vertices.push_back({5, 5, 5});
  auto vx = contact_points<Exact>(m, mesh_topology(m), PointKind::vertices);
  EXPECT_TRUE(is_zero(vx.normals[4]));
  EXPECT_EQ(vx.num_neighbours(4), 0);
}

TEST(ContactPoints, TopologyFromAnotherMeshIsRejected) {
  Mesh cube = read_mesh(data_file("cube.off"));
  Mesh tetra = read_mesh(data_file("tetra.off"));
  EXPECT_THROW(contact_points<Exact>(cube, mesh_topology(tetra), PointKind::faces), InputError);
}

}  // namespace
}  // namespace certgrasp
