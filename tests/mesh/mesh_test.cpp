// Tests of include/certgrasp/mesh/mesh.hpp: edge topology and exact integer scaling.

#include "certgrasp/mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "mesh/scaled_integer.hpp"

namespace certgrasp {
namespace {

std::string data_file(const std::string& name) { return std::string(CERTGRASP_SOURCE_DIR) + "/data/" + name; }

// The 2 x 2 x 2 cube written independently of data/cube.off.
Mesh unit_cube() {
  Mesh m;
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0})
      for (double z : {-1.0, 1.0}) m.vertices.push_back({x, y, z});
  // index = 4 (x>0) + 2 (y>0) + (z>0); quads counter-clockwise from outside
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Brute force: faces sharing two vertices that are consecutive in both.
std::vector<std::set<int>> brute_force_face_neighbours(const Mesh& m) {
  auto edges = [&](std::size_t f) {
    std::set<std::pair<int, int>> e;
    for (int k = 0; k < 3; ++k) {
      int u = m.faces[f][k], v = m.faces[f][(k + 1) % 3];
      if (u != v) e.insert({std::min(u, v), std::max(u, v)});
    }
    return e;
  };
  std::vector<std::set<int>> out(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (std::size_t g = 0; g < m.faces.size(); ++g) {
      if (f == g) continue;
      auto ef = edges(f), eg = edges(g);
      for (const auto& e : ef)
        if (eg.count(e)) out[f].insert(static_cast<int>(g));
    }
  return out;
}

std::set<int> csr_row(const std::vector<int>& off, const std::vector<int>& val, int r) {
  return std::set<int>(val.begin() + off[r], val.begin() + off[r + 1]);
}

TEST(MeshTopology, CubeIsClosedAndConsistent) {
  Mesh m = unit_cube();
  MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistently_oriented());
  EXPECT_EQ(t.num_edges, 18u);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  ASSERT_EQ(t.face_neighbour_offsets.size(), 13u);
  ASSERT_EQ(t.vertex_neighbour_offsets.size(), 9u);
  for (int f = 0; f < 12; ++f) EXPECT_EQ(t.num_face_neighbours(f), 3) << "face " << f;
  int degree_sum = 0;
  for (int v = 0; v < 8; ++v) degree_sum += t.num_vertex_neighbours(v);
  EXPECT_EQ(degree_sum, 2 * 18);
  // V - E + F = 2 for a sphere.
  EXPECT_EQ(8 - 18 + 12, 2);
  auto brute = brute_force_face_neighbours(m);
  for (int f = 0; f < 12; ++f)
    EXPECT_EQ(csr_row(t.face_neighbour_offsets, t.face_neighbours, f), brute[f]) << "face " << f;
  // Rows are ascending without repetition and never contain the face itself.
  for (int f = 0; f < 12; ++f) {
    for (int k = t.face_neighbour_offsets[f]; k + 1 < t.face_neighbour_offsets[f + 1]; ++k)
      EXPECT_LT(t.face_neighbours[k], t.face_neighbours[k + 1]);
    for (int k = t.face_neighbour_offsets[f]; k < t.face_neighbour_offsets[f + 1]; ++k)
      EXPECT_NE(t.face_neighbours[k], f);
  }
  // Vertex 0 = (-1,-1,-1): its neighbours are exactly the vertices it shares an edge with.
  std::set<int> expected;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] == 0) {
        expected.insert(f[(k + 1) % 3]);
        expected.insert(f[(k + 2) % 3]);
      }
  EXPECT_EQ(csr_row(t.vertex_neighbour_offsets, t.vertex_neighbours, 0), expected);
}

TEST(MeshTopology, GeneratedMeshesEveryFaceHasThreeNeighbours) {
  for (const char* name : {"box.off", "ellipsoid.off", "cylinder.off", "tetra.off", "cube.off"}) {
    Mesh m = read_mesh(data_file(name));
    MeshTopology t = mesh_topology(m);
    EXPECT_TRUE(t.closed()) << name;
    EXPECT_TRUE(t.consistently_oriented()) << name;
    for (std::size_t f = 0; f < m.faces.size(); ++f)
      ASSERT_EQ(t.num_face_neighbours(static_cast<int>(f)), 3) << name << " face " << f;
    // Genus 0: V - E + F = 2, and 3F = 2E.
    EXPECT_EQ(static_cast<long>(m.vertices.size()) - static_cast<long>(t.num_edges) +
                  static_cast<long>(m.faces.size()),
              2)
        << name;
    EXPECT_EQ(3 * m.faces.size(), 2 * t.num_edges) << name;
    EXPECT_EQ(t.vertex_neighbours.size(), 2 * t.num_edges) << name;
  }
}

TEST(MeshTopology, BruteForceAgreesOnBox) {
  Mesh m = read_mesh(data_file("box.off"));
  // A small slice keeps the O(F^2) reference quick but still has interior and boundary faces.
  Mesh part = m;
  part.faces.resize(300);
  MeshTopology t = mesh_topology(part);
  auto brute = brute_force_face_neighbours(part);
  for (std::size_t f = 0; f < part.faces.size(); ++f)
    ASSERT_EQ(csr_row(t.face_neighbour_offsets, t.face_neighbours, static_cast<int>(f)), brute[f]) << f;
  EXPECT_FALSE(t.closed());
  EXPECT_GT(t.boundary_edges, 0u);
}

TEST(MeshTopology, OpenMeshCountsBoundaryEdges) {
  Mesh m = unit_cube();
  m.faces.pop_back();
  MeshTopology t = mesh_topology(m);
  EXPECT_FALSE(t.closed());
  EXPECT_TRUE(t.consistently_oriented());
  EXPECT_EQ(t.boundary_edges, 3u);
  EXPECT_EQ(t.num_edges, 18u);
  int with_two = 0;
  for (int f = 0; f < 11; ++f) with_two += t.num_face_neighbours(f) == 2;
  EXPECT_EQ(with_two, 3);
}

TEST(MeshTopology, FlippedFaceIsInconsistent) {
  Mesh m = unit_cube();
  std::swap(m.faces[5][1], m.faces[5][2]);
  MeshTopology t = mesh_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_FALSE(t.consistently_oriented());
  EXPECT_EQ(t.inconsistent_edges, 3u);
}

TEST(MeshTopology, FinMakesNonManifoldEdge) {
  Mesh m = unit_cube();
  // A fin on the edge (0, 2) of face 0 = (0, 2, 6): a new vertex and the two sides of the fin.
  m.vertices.push_back({-1.0, 0.0, -3.0});
  m.faces.push_back({0, 2, 8});
  m.faces.push_back({2, 0, 8});
  MeshTopology t = mesh_topology(m);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_TRUE(t.consistently_oriented());  // (0,2) is used twice each way
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.num_face_neighbours(0), 2 + 3);  // two cube neighbours on other edges + 3 on (0,2)
}

TEST(MeshTopology, RepeatedVertexFaceIsSkipped) {
  Mesh m = unit_cube();
  m.faces.push_back({0, 0, 7});
  MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.repeated_vertex_faces, 1u);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.num_face_neighbours(12), 0);
}

TEST(MeshTopology, IndexOutOfRangeThrows) {
  Mesh m = unit_cube();
  m.faces.push_back({0, 1, 8});
  EXPECT_THROW(mesh_topology(m), InputError);
}

TEST(ScaledIntegerVertices, ExactAndMaximalExponent) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1000, 1000);
  Mesh m;
  for (int i = 0; i < 200; ++i) m.vertices.push_back({u(rng), u(rng) * 1e-9, std::ldexp(u(rng), -40)});
  m.vertices.push_back({0.0, -0.0, 5e-324});  // zeros and the smallest subnormal
  m.vertices.push_back({1e300, -1e300, 0.1});
  ScaledIntegerVertices iv = scaled_integer_vertices(m);
  ASSERT_EQ(iv.coords.size(), m.vertices.size());
  bool some_odd = false;
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(times_power_of_two(iv.coords[i][c], iv.exponent), exact_from_double(m.vertices[i][c]))
          << i << " " << c;
      if (mpz_odd_p(iv.coords[i][c].get_mpz_t())) some_odd = true;
    }
  EXPECT_TRUE(some_odd);  // otherwise the exponent could be larger
  EXPECT_EQ(iv.exponent, -1074);  // forced by 5e-324 = 2^-1074
}

TEST(ScaledIntegerVertices, DyadicMesh) {
  Mesh m;
  m.vertices = {{0.5, -0.25, 3.0}, {0.0, 0.0, 0.0}, {-0.75, 2.0, 1.0}};
  ScaledIntegerVertices iv = scaled_integer_vertices(m);
  EXPECT_EQ(iv.exponent, -2);
  EXPECT_EQ(iv.coords[0][0], 2);
  EXPECT_EQ(iv.coords[0][1], -1);
  EXPECT_EQ(iv.coords[0][2], 12);
  EXPECT_EQ(iv.coords[2][0], -3);
  Mesh zero;
  zero.vertices = {{0.0, 0.0, 0.0}};
  EXPECT_EQ(scaled_integer_vertices(zero).exponent, 0);
}

TEST(ScaledIntegerVertices, NonFiniteThrows) {
  Mesh m;
  m.vertices = {{0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}};
  EXPECT_THROW(scaled_integer_vertices(m), InputError);
  m.vertices = {{std::numeric_limits<double>::infinity(), 0.0, 0.0}};
  EXPECT_THROW(scaled_integer_vertices(m), InputError);
}

TEST(TimesPowerOfTwo, Values) {
  EXPECT_EQ(times_power_of_two(3, 2), Exact(12));
  EXPECT_EQ(times_power_of_two(3, -2), Exact(3, 4));
  EXPECT_EQ(times_power_of_two(-6, -1), Exact(-3));
  EXPECT_EQ(times_power_of_two(0, -100), Exact(0));
}

}  // namespace
}  // namespace certgrasp
