// Tests of include/certgrasp/mesh/mass_properties.hpp against closed forms and an independent,
// naive rational implementation.

#include "certgrasp/mesh/mass_properties.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include "certgrasp/errors.hpp"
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

// Independent reference: straight mpq arithmetic, tetrahedra from an arbitrary apex o
// (the result does not depend on o for a closed, consistently oriented mesh).
SolidProperties naive(const Mesh& m, const Vec3<Exact>& o = {0, 0, 0}) {
  Exact vol = 0;
  Vec3<Exact> moment{0, 0, 0};
  for (const auto& f : m.faces) {
    Vec3<Exact> p[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) p[k][c] = exact_from_double(m.vertices[f[k]][c]);
    Exact v = dot(p[0] - o, cross(p[1] - o, p[2] - o)) / 6;
    vol += v;
    for (int c = 0; c < 3; ++c) moment[c] += v * (o[c] + p[0][c] + p[1][c] + p[2][c]) / 4;
  }
  SolidProperties s;
  s.volume = vol;
  for (int c = 0; c < 3; ++c) s.centroid[c] = moment[c] / vol;
  return s;
}

Mesh translated(Mesh m, const Vec3<double>& t) {
  for (auto& v : m.vertices)
    for (int c = 0; c < 3; ++c) v[c] += t[c];
  return m;
}

TEST(SolidProperties, CubeClosedForm) {
  Mesh m = read_mesh(data_file("cube.off"));
  SolidProperties s = solid_properties(m);
  EXPECT_EQ(s.volume, Exact(8));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(s.centroid[c], Exact(0));
}

TEST(SolidProperties, TetraClosedForm) {
  Mesh m = read_mesh(data_file("tetra.off"));
  SolidProperties s = solid_properties(m);
  EXPECT_EQ(s.volume, Exact(1, 6));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(s.centroid[c], Exact(1, 4));
}

TEST(SolidProperties, BoxClosedForm) {
  Mesh m = read_mesh(data_file("box.off"));
  SolidProperties s = solid_properties(m);
  EXPECT_EQ(s.volume, Exact(1));  // 2 x 1 x 0.5
  for (int c = 0; c < 3; ++c) EXPECT_EQ(s.centroid[c], Exact(0));
}

TEST(SolidProperties, TranslatedCubeShiftsExactly) {
  const Vec3<double> t{0.375, -1.25, 3.0};
  Mesh m = translated(read_mesh(data_file("cube.off")), t);
  SolidProperties s = solid_properties(m);
  EXPECT_EQ(s.volume, Exact(8));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(s.centroid[c], exact_from_double(t[c]));
  // A non-dyadic shift: the vertices are rounded doubles, the centroid is that of the rounded
  // cube, which is still a box: the midpoint of its extreme coordinates.
  const Vec3<double> u{0.1, 1.0 / 3.0, -7.7};
  Mesh mu = translated(read_mesh(data_file("cube.off")), u);
  SolidProperties su = solid_properties(mu);
  for (int c = 0; c < 3; ++c) {
    const Exact lo = exact_from_double(-1.0 + u[c]), hi = exact_from_double(1.0 + u[c]);
    EXPECT_EQ(su.centroid[c], (lo + hi) / 2);
  }
  EXPECT_EQ(su.volume, naive(mu).volume);
}

TEST(SolidProperties, CurvedMeshesSymmetricAndApproximate) {
  struct Case {
    const char* name;
    double approx_volume, rel_tol;
  };
  for (const Case& c : {Case{"ellipsoid.off", 4.0 / 3.0 * std::numbers::pi * 1.0 * 0.7 * 0.5, 0.01},
                        Case{"cylinder.off", std::numbers::pi * 0.25 * 2.0, 0.005}}) {
    SCOPED_TRACE(c.name);
    Mesh m = read_mesh(data_file(c.name));
    SolidProperties s = solid_properties(m);
    // The generator makes these meshes point symmetric: the centroid is exactly the origin.
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.centroid[k], Exact(0));
    EXPECT_NEAR(to_double(s.volume), c.approx_volume, c.rel_tol * c.approx_volume);
    EXPECT_LT(to_double(s.volume), c.approx_volume);  // inscribed polyhedron
    SolidProperties r = naive(m, {Exact(1, 3), Exact(-2), Exact(5, 7)});
    EXPECT_EQ(s.volume, r.volume);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.centroid[k], r.centroid[k]);
    // Shifting by a dyadic vector shifts the centroid exactly.
    const Vec3<double> t{0.25, -0.5, 1.125};
    SolidProperties st = solid_properties(translated(m, t));
    EXPECT_EQ(st.volume, s.volume);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(st.centroid[k], exact_from_double(t[k]));
  }
}

TEST(SolidProperties, RealMeshes) {
  for (const char* name : {"elephant.off", "fandisk.off", "bunny00.off"}) {
    SCOPED_TRACE(name);
    Mesh m = read_mesh(real_mesh(name));
    MeshTopology t = mesh_topology(m);
    EXPECT_TRUE(t.closed());
    EXPECT_TRUE(t.consistently_oriented());
    SolidProperties s = solid_properties(m);
    EXPECT_GT(s.volume, 0);
    SolidProperties r = naive(m, {Exact(1), Exact(1), Exact(1)});
    EXPECT_EQ(s.volume, r.volume);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.centroid[k], r.centroid[k]);
    // The centroid lies inside the bounding box.
    for (int k = 0; k < 3; ++k) {
      double lo = m.vertices[0][k], hi = lo;
      for (const auto& v : m.vertices) lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
      EXPECT_GT(s.centroid[k], exact_from_double(lo));
      EXPECT_LT(s.centroid[k], exact_from_double(hi));
    }
  }
}

TEST(SolidProperties, OpenOrInconsistentMeshThrows) {
  Mesh holes = read_mesh(real_mesh("elephant-with-holes.off"));
  EXPECT_FALSE(mesh_topology(holes).closed());
  try {
    solid_properties(holes);
    FAIL() << "no exception";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary edges"), std::string::npos) << e.what();
  }
  Mesh shuffled = read_mesh(real_mesh("cube-shuffled.off"));
  MeshTopology ts = mesh_topology(shuffled);
  EXPECT_TRUE(ts.closed());
  EXPECT_FALSE(ts.consistently_oriented());
  EXPECT_THROW(solid_properties(shuffled), GeometryError);
  EXPECT_THROW(orient_outward(shuffled), GeometryError);

  Mesh cube = read_mesh(data_file("cube.off"));
  cube.faces.pop_back();
  try {
    solid_properties(cube);
    FAIL() << "no exception";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("3 boundary edges"), std::string::npos) << e.what();
  }
}

TEST(SolidProperties, ZeroVolumeThrows) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 1}};  // a closed, consistently oriented flat pillow
  EXPECT_TRUE(mesh_topology(m).closed());
  EXPECT_TRUE(mesh_topology(m).consistently_oriented());
  try {
    solid_properties(m);
    FAIL() << "no exception";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("zero volume"), std::string::npos) << e.what();
  }
}

TEST(OrientOutward, ReversedCube) {
  Mesh outward = read_mesh(data_file("cube.off"));
  Mesh m = outward;
  for (auto& f : m.faces) std::swap(f[0], f[1]);
  EXPECT_EQ(solid_properties(m).volume, Exact(-8));
  EXPECT_EQ(solid_properties(m).centroid[0], Exact(0));
  const SolidProperties returned = orient_outward(m);
  EXPECT_EQ(solid_properties(m).volume, Exact(8));
  // The properties returned are those of the oriented mesh (computed from the same pass).
  EXPECT_EQ(returned.volume, Exact(8));
  EXPECT_EQ(returned.centroid, solid_properties(m).centroid);
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_EQ(m.notes[0], "faces were inward-oriented (negative volume); all faces reversed");
  // Each face is the original one, up to rotation.
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    auto f = m.faces[i], g = outward.faces[i];
    bool same = false;
    for (int r = 0; r < 3; ++r) same |= (f[r] == g[0] && f[(r + 1) % 3] == g[1] && f[(r + 2) % 3] == g[2]);
    EXPECT_TRUE(same) << i;
  }
  // Already outward: untouched, no note.
  Mesh again = outward;
  orient_outward(again);
  EXPECT_EQ(again.faces, outward.faces);
  EXPECT_TRUE(again.notes.empty());
}

TEST(AutoRho, CertifiedUpperRounding) {
  auto check = [](const Mesh& m, const Vec3<Exact>& c, const Exact& d2) {
    Exact r = auto_rho(m, c);
    const double rd = to_double(r);
    EXPECT_EQ(Exact(rd), r);  // a double
    EXPECT_GE(r * r, d2);
    const Exact below(std::nextafter(rd, 0.0));
    EXPECT_LT(below * below, d2);  // the smallest such double
  };
  Mesh cube = read_mesh(data_file("cube.off"));
  check(cube, {0, 0, 0}, 3);
  check(cube, {Exact(1, 3), Exact(0), Exact(-1, 10)}, (Exact(4, 3) * Exact(4, 3)) + 1 + Exact(11, 10) * Exact(11, 10));
  Mesh tetra = read_mesh(data_file("tetra.off"));
  const Vec3<Exact> centroid = solid_properties(tetra).centroid;
  check(tetra, centroid, Exact(11, 16));
  EXPECT_EQ(auto_rho(tetra, {0, 0, 0}), Exact(1));  // exact distance stays exact
  Mesh box = read_mesh(data_file("box.off"));
  check(box, {0, 0, 0}, Exact(1) + Exact(1, 4) + Exact(1, 16));
  // Large and tiny scales.
  Mesh big = cube;
  for (auto& v : big.vertices)
    for (auto& x : v) x *= 1e150;
  check(big, {0, 0, 0}, Exact(3) * exact_from_double(1e150) * exact_from_double(1e150));
  Mesh tiny = cube;
  for (auto& v : tiny.vertices)
    for (auto& x : v) x *= 1e-150;
  check(tiny, {0, 0, 0}, Exact(3) * exact_from_double(1e-150) * exact_from_double(1e-150));
}

TEST(AutoRho, DegenerateThrows) {
  Mesh m;
  EXPECT_THROW(auto_rho(m, {0, 0, 0}), GeometryError);
  m.vertices = {{0.5, 0.5, 0.5}};
  EXPECT_THROW(auto_rho(m, {Exact(1, 2), Exact(1, 2), Exact(1, 2)}), GeometryError);
}

// A latitude-longitude sphere with full-precision double coordinates (worst case for the
// integer scaling: 53-bit mantissas, exponents spread over ~20 binades).
Mesh fine_sphere(int nlon, int nlat) {
  Mesh m;
  m.vertices.push_back({0, 0, 1});
  for (int i = 1; i < nlat; ++i) {
    const double t = std::numbers::pi * i / nlat;
    for (int j = 0; j < nlon; ++j) {
      const double p = 2 * std::numbers::pi * j / nlon;
      m.vertices.push_back({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  }
  m.vertices.push_back({0, 0, -1});
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto v = [&](int i, int j) { return 1 + i * nlon + (j % nlon); };
  for (int j = 0; j < nlon; ++j) m.faces.push_back({0, v(0, j), v(0, j + 1)});
  for (int i = 0; i + 1 < nlat - 1; ++i)
    for (int j = 0; j < nlon; ++j) {
      m.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  for (int j = 0; j < nlon; ++j) m.faces.push_back({south, v(nlat - 2, j + 1), v(nlat - 2, j)});
  return m;
}

TEST(SolidProperties, HundredThousandFacesIsFast) {
  Mesh m = fine_sphere(250, 201);
  ASSERT_EQ(m.faces.size(), 100000u);
  const auto t0 = std::chrono::steady_clock::now();
  SolidProperties s = solid_properties(m);
  const auto t1 = std::chrono::steady_clock::now();
  Exact r = auto_rho(m, s.centroid);
  const auto t2 = std::chrono::steady_clock::now();
  const double props = std::chrono::duration<double>(t1 - t0).count();
  const double rho = std::chrono::duration<double>(t2 - t1).count();
  std::printf("[ timing   ] 100k faces: solid_properties %.3f s, auto_rho %.3f s\n", props, rho);
  EXPECT_LT(props, 2.0);
  EXPECT_LT(rho, 2.0);
  EXPECT_NEAR(to_double(s.volume), 4.0 / 3.0 * std::numbers::pi, 1e-3);
  EXPECT_GE(to_double(r), 1.0 - 1e-12);
  EXPECT_LE(to_double(r), 1.0 + 1e-12);
}

}  // namespace
}  // namespace certgrasp
