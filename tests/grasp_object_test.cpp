// Tests of include/certgrasp/grasp_object.hpp: the object model built from data/cube.off (side 2,
// centred at the origin) and from small meshes written to a temporary directory: exact centre,
// rho (default, explicit, auto = sqrt(3) rounded up), contact validation, notes, and the
// open-mesh rule of docs/design.md section 1.

#include "certgrasp/grasp_object.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CGAL/Interval_nt.h>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "icr/icr_test_support.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

const std::string kCube = std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off";

Exact rat(long p, long q) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

// The cube of data/cube.off, as text, with faces selectable.
const char* kCubeVertices =
    "-1 -1 -1\n-1 -1 1\n-1 1 -1\n-1 1 1\n1 -1 -1\n1 -1 1\n1 1 -1\n1 1 1\n";
const std::vector<std::array<int, 3>> kCubeFaces = {{0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3},
                                                    {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},
                                                    {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}};

std::string off_text(const std::string& vertices, int nv, const std::vector<std::array<int, 3>>& faces) {
  std::string s = "OFF\n" + std::to_string(nv) + " " + std::to_string(faces.size()) + " 0\n" + vertices;
  for (const auto& f : faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}

using GraspObjectTest = test_support::TempDirTest;

TEST(GraspObject, CubeCentreIsExactlyZeroAndRhoDefaultsToOne) {
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube));
  EXPECT_EQ(g.center(), (Vec3<Exact>{0, 0, 0}));
  EXPECT_FALSE(g.center_given());
  EXPECT_EQ(g.rho(), 1);
  EXPECT_EQ(g.num_points(), 12u);
  EXPECT_EQ(g.point_kind(), PointKind::faces);
  const TorqueFrame<Exact> fe = g.torque_frame<Exact>();
  EXPECT_EQ(fe.center, (Vec3<Exact>{0, 0, 0}));
  EXPECT_EQ(fe.rho, 1);
  const TorqueFrame<Float> ff = g.torque_frame<Float>();
  EXPECT_EQ(ff.rho, 1.0);
  EXPECT_EQ(ff.center, (Vec3<double>{0, 0, 0}));
}

TEST(GraspObject, CubeContactsAreCentroidsWithInwardNormals) {
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube));
  const Mesh& m = g.mesh();
  for (int i = 0; i < 12; ++i) {
    const Contact<Exact> c = g.contact<Exact>(i);
    Vec3<Exact> a, b, d;
    for (int k = 0; k < 3; ++k) {
      a[k] = Exact(m.vertices[m.faces[i][0]][k]);
      b[k] = Exact(m.vertices[m.faces[i][1]][k]);
      d[k] = Exact(m.vertices[m.faces[i][2]][k]);
    }
    const Vec3<Exact> centroid = Exact(rat(1, 3)) * (a + b + d);
    EXPECT_EQ(c.point, centroid) << i;
    EXPECT_EQ(c.normal, cross(d - a, b - a)) << i;
    // Inward: towards the centre; axis-aligned with length 4 (twice the area 2).
    EXPECT_LT(dot(c.normal, c.point), 0) << i;
    EXPECT_EQ(squared_norm(c.normal), 16) << i;
    const Contact<Float> cf = g.contact<Float>(i);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(cf.point[k], to_double(c.point[k]));
      EXPECT_EQ(cf.normal[k], to_double(c.normal[k]));
    }
  }
  // Face 0 = (v0, v2, v6) lies on z = -1: centroid (-1/3, 1/3, -1), inward normal +z.
  EXPECT_EQ(g.contact<Exact>(0).point, (Vec3<Exact>{rat(-1, 3), rat(1, 3), -1}));
  EXPECT_EQ(g.contact<Exact>(0).normal, (Vec3<Exact>{0, 0, 4}));
}

TEST(GraspObject, RhoAutoIsSqrt3RoundedUp) {
  ObjectOptions o;
  o.rho_auto = true;
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube), o);
  const Exact& r = g.rho();
  const double rd = to_double(r);
  EXPECT_EQ(Exact(rd), r) << "rho auto must be a double";
  EXPECT_GE(r * r, 3);
  const Exact prev(std::nextafter(rd, 0.0));
  EXPECT_LT(prev * prev, 3);
  EXPECT_EQ(g.torque_frame<Exact>().rho, r);
}

TEST(GraspObject, ExplicitRhoAndErrors) {
  ObjectOptions o;
  o.rho = rat(5, 2);
  EXPECT_EQ(GraspObject::from_mesh(read_mesh(kCube), o).rho(), rat(5, 2));
  for (const Exact& bad : {Exact(0), Exact(-1)}) {
    o.rho = bad;
    EXPECT_THROW(GraspObject::from_mesh(read_mesh(kCube), o), InputError) << to_string(bad);
  }
}

TEST(GraspObject, ContactsValidation) {
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube));
  EXPECT_EQ(g.contacts<Exact>({0, 3, 11}).size(), 3u);
  EXPECT_EQ(g.contacts<Exact>({5, 2})[1].normal, g.contact<Exact>(2).normal);  // order kept
  EXPECT_THROW(g.contacts<Exact>({0, 12}), InputError);
  EXPECT_THROW(g.contacts<Exact>({-1}), InputError);
  EXPECT_THROW(g.contacts<Float>({100000}), InputError);
  EXPECT_THROW(g.contact<Exact>(12), InputError);
  EXPECT_THROW(g.contacts<Exact>({1, 4, 1}), InputError);
  EXPECT_THROW(g.contacts<Float>({7, 7}), InputError);
  try {
    g.contacts<Exact>({2, 2});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos) << e.what();
  }
}

TEST(GraspObject, VerticesModeNotesTheEstimate) {
  ObjectOptions o;
  o.points = PointKind::vertices;
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube), o);
  EXPECT_EQ(g.num_points(), 8u);
  EXPECT_EQ(g.point_kind(), PointKind::vertices);
  bool noted = false;
  for (const auto& n : g.notes()) noted = noted || n.find("estimate") != std::string::npos;
  EXPECT_TRUE(noted) << "no note that vertex normals are estimates";
  // Each corner's normal points inwards along the diagonal (the three incident faces' normals
  // are axis-aligned; area weighting keeps the signs).
  for (int i = 0; i < 8; ++i) {
    const Contact<Exact> c = g.contact<Exact>(i);
    for (int k = 0; k < 3; ++k) EXPECT_LT(c.normal[k] * c.point[k], 0) << i;
  }
  // Faces mode has no such note.
  const GraspObject f = GraspObject::from_mesh(read_mesh(kCube));
  for (const auto& n : f.notes()) EXPECT_EQ(n.find("estimate"), std::string::npos) << n;
}

TEST_F(GraspObjectTest, OpenMeshNeedsACentre) {
  std::vector<std::array<int, 3>> faces(kCubeFaces.begin(), kCubeFaces.end() - 1);  // drop one face
  const std::string path = write("open.off", off_text(kCubeVertices, 8, faces));
  EXPECT_THROW(GraspObject::from_mesh(read_mesh(path)), GeometryError);
  ObjectOptions o;
  o.center = Vec3<Exact>{rat(1, 10), 0, rat(-1, 3)};
  const GraspObject g = GraspObject::from_mesh(read_mesh(path), o);
  EXPECT_TRUE(g.center_given());
  EXPECT_EQ(g.center(), (Vec3<Exact>{rat(1, 10), 0, rat(-1, 3)}));
  EXPECT_EQ(g.num_points(), 11u);
  EXPECT_FALSE(g.notes().empty());
  // Normals follow the file's face order: the same as on the closed cube.
  const GraspObject closed = GraspObject::from_mesh(read_mesh(kCube));
  for (int i = 0; i < 11; ++i) EXPECT_EQ(g.contact<Exact>(i).normal, closed.contact<Exact>(i).normal);
  // rho auto from the given centre: farthest vertex (-1, +-1, 1) at squared distance
  // (11/10)^2 + 1 + (4/3)^2.
  o.rho_auto = true;
  const Exact r = GraspObject::from_mesh(read_mesh(path), o).rho();
  const Exact d2 = rat(121, 100) + 1 + rat(16, 9);
  EXPECT_GE(r * r, d2);
  const Exact prev(std::nextafter(to_double(r), 0.0));
  EXPECT_LT(prev * prev, d2);
}

TEST_F(GraspObjectTest, GivenCentreOverridesSolidCentroid) {
  ObjectOptions o;
  o.center = Vec3<Exact>{rat(1, 2), rat(1, 3), rat(1, 5)};
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube), o);
  EXPECT_TRUE(g.center_given());
  EXPECT_EQ(g.center(), (Vec3<Exact>{rat(1, 2), rat(1, 3), rat(1, 5)}));
}

TEST_F(GraspObjectTest, InwardOrientedClosedMeshIsReoriented) {
  std::vector<std::array<int, 3>> reversed;
  for (const auto& f : kCubeFaces) reversed.push_back({f[0], f[2], f[1]});
  const std::string path = write("inward.off", off_text(kCubeVertices, 8, reversed));
  const GraspObject g = GraspObject::from_mesh(read_mesh(path));
  EXPECT_EQ(g.center(), (Vec3<Exact>{0, 0, 0}));
  for (int i = 0; i < 12; ++i) EXPECT_LT(dot(g.contact<Exact>(i).normal, g.contact<Exact>(i).point), 0) << i;
  EXPECT_FALSE(g.notes().empty()) << "the repair should be noted";
}

TEST_F(GraspObjectTest, ShiftedCubeCentroidIsExact) {
  // The cube translated by (0.1, -0.3, 2.5) as doubles: the centroid is the exact rational mean
  // of the double coordinates, i.e. exactly (double(0.1), double(-0.3), 2.5) after the shift.
  const double sx = 0.1, sy = -0.3, sz = 2.5;
  std::string verts;
  std::vector<Vec3<double>> vd;
  for (int m = 0; m < 8; ++m) {
    const double x = ((m >> 2) & 1 ? 1 : -1) + sx, y = ((m >> 1) & 1 ? 1 : -1) + sy, z = (m & 1 ? 1 : -1) + sz;
    vd.push_back({x, y, z});
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", x, y, z);
    verts += buf;
  }
  const GraspObject g = GraspObject::from_mesh(read_mesh(write("shifted.off", off_text(verts, 8, kCubeFaces))));
  // A parallelepiped's solid centroid is the mean of its 8 vertices, which here is a box
  // (coordinates take two values per axis): (lo + hi) / 2 per axis, exactly.
  for (int k = 0; k < 3; ++k) {
    const Exact lo = Exact(vd[0][k]), hi = Exact(vd[7][k]);
    EXPECT_EQ(g.center()[k], Exact((lo + hi) / 2)) << k;
  }
}

TEST_F(GraspObjectTest, DegenerateFaceIsRejectedAsContact) {
  // The cube plus a collinear zero-area face (v0, midpoint of edge v0-v4, v4); the extra face
  // makes edge v0-v4 non-manifold, so a centre must be given.
  std::string verts = std::string(kCubeVertices) + "0 -1 -1\n";
  std::vector<std::array<int, 3>> faces(kCubeFaces.begin(), kCubeFaces.end());
  faces.push_back({0, 8, 4});
  const std::string path = write("degenerate.off", off_text(verts, 9, faces));
  ObjectOptions o;
  o.center = Vec3<Exact>{0, 0, 0};
  const GraspObject g = GraspObject::from_mesh(read_mesh(path), o);
  ASSERT_EQ(g.num_points(), 13u);
  EXPECT_EQ(g.contact<Exact>(12).normal, (Vec3<Exact>{0, 0, 0}));
  EXPECT_THROW(g.contacts<Exact>({0, 12}), InputError);
  EXPECT_THROW(g.contacts<Float>({12}), InputError);
  EXPECT_NO_THROW(g.contacts<Exact>({0, 11}));
}

// neighbours(i) is row i of the CSR arrays; on the cube (faces) each triangle shares an edge with
// exactly three others, found here by brute force over the face list.
TEST(GraspObject, NeighboursAreTheFacesSharingAnEdge) {
  const GraspObject g = GraspObject::from_mesh(read_mesh(kCube));
  const Mesh& m = g.mesh();
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    std::vector<int> expected;
    for (std::size_t j = 0; j < m.faces.size(); ++j) {
      int shared = 0;
      for (int a : m.faces[i])
        for (int b : m.faces[j]) shared += a == b;
      if (j != i && shared == 2) expected.push_back(static_cast<int>(j));
    }
    const auto row = g.neighbours(static_cast<int>(i));
    EXPECT_EQ(std::vector<int>(row.begin(), row.end()), expected) << i;
    EXPECT_TRUE(g.usable(static_cast<int>(i)));
  }
}

TEST_F(GraspObjectTest, DegenerateFaceAndUnusedVertexAreNotUsable) {
  // The zero-area face of DegenerateFaceIsRejectedAsContact, and in vertex mode a vertex that no
  // face uses (zero normal).
  std::string verts = std::string(kCubeVertices) + "0 -1 -1\n";
  std::vector<std::array<int, 3>> faces(kCubeFaces.begin(), kCubeFaces.end());
  faces.push_back({0, 8, 4});
  ObjectOptions o;
  o.center = Vec3<Exact>{0, 0, 0};
  const GraspObject g = GraspObject::from_mesh(read_mesh(write("degenerate.off", off_text(verts, 9, faces))), o);
  for (int i = 0; i < 12; ++i) EXPECT_TRUE(g.usable(i)) << i;
  EXPECT_FALSE(g.usable(12));
  ObjectOptions v;
  v.points = PointKind::vertices;
  const GraspObject gv =
      GraspObject::from_mesh(read_mesh(write("unused.off", off_text(std::string(kCubeVertices) + "5 5 5\n", 9, kCubeFaces))), v);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(gv.usable(i)) << i;
  EXPECT_FALSE(gv.usable(8));
  EXPECT_TRUE(gv.neighbours(8).empty());
}

TEST_F(GraspObjectTest, NearlyFlatFaceIsUsable) {
  // u = c - a = (1 + 2^-30, 1 + 2^-29, 0), v = b - a = (1, 1 + 2^-30, 0): the exact normal u x v
  // is (0, 0, 2^-60), but in double u_x v_y rounds to u_y v_x, so the enclosures of all three
  // components contain 0 and only the exact recomputation shows the face is usable.
  char buf[256];
  std::snprintf(buf, sizeof buf, "0 0 0\n1 %.17g 0\n%.17g %.17g 0\n", 1 + 0x1p-30, 1 + 0x1p-30, 1 + 0x1p-29);
  ObjectOptions o;
  o.center = Vec3<Exact>{0, 0, 1};
  const GraspObject g = GraspObject::from_mesh(read_mesh(write("flat.off", off_text(buf, 3, {{0, 1, 2}}))), o);
  Exact tiny(1);
  mpq_div_2exp(tiny.get_mpq_t(), tiny.get_mpq_t(), 60);
  EXPECT_EQ(g.contact<Exact>(0).normal, (Vec3<Exact>{0, 0, tiny}));
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const auto n = g.contact<CGAL::Interval_nt<false>>(0).normal;
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(n[k].inf() <= 0 && n[k].sup() >= 0) << k;
  }
  EXPECT_TRUE(g.usable(0));
  EXPECT_NO_THROW(g.contacts<Exact>({0}));
}

/// True when the interval [lo, hi] contains x.
bool contains(double lo, double hi, const Exact& x) { return Exact(lo) <= x && x <= Exact(hi); }

// contact<Interval>(i) encloses contact<Exact>(i), and contact<Exact>(i) is the centroid and
// normal computed here from the face list (vertex normals: a brute-force sum over every face that
// names the vertex), on real meshes whose coordinates use all their digits.
TEST(GraspObject, IntervalContactsEncloseTheExactContactsOfRealMeshes) {
  using Interval = CGAL::Interval_nt<false>;
  for (const char* name : {"elephant.off", "bunny00.off"}) {
    const Mesh mesh = read_mesh(icr_test::real_mesh(name));
    for (const PointKind kind : {PointKind::faces, PointKind::vertices}) {
      ObjectOptions o;
      o.points = kind;
      const GraspObject g = GraspObject::from_mesh(mesh, o);
      const Mesh& m = g.mesh();  // reoriented outward
      const int step = std::max<int>(1, static_cast<int>(g.num_points()) / 400);
      int checked = 0;
      for (int i = 0; i < static_cast<int>(g.num_points()); i += step) {
        const Contact<Exact> e = g.contact<Exact>(i);
        auto exact_of = [&](int v) {
          const auto& x = m.vertices[static_cast<std::size_t>(v)];
          return Vec3<Exact>{Exact(x[0]), Exact(x[1]), Exact(x[2])};
        };
        auto normal_of = [&](std::size_t f) {
          const auto& t = m.faces[f];
          return cross(exact_of(t[2]) - exact_of(t[0]), exact_of(t[1]) - exact_of(t[0]));
        };
        Vec3<Exact> point, normal{0, 0, 0};
        if (kind == PointKind::faces) {
          const auto& t = m.faces[static_cast<std::size_t>(i)];
          for (int k = 0; k < 3; ++k) point[k] = (exact_of(t[0])[k] + exact_of(t[1])[k] + exact_of(t[2])[k]) / 3;
          normal = normal_of(static_cast<std::size_t>(i));
        } else {
          point = exact_of(i);
          for (std::size_t f = 0; f < m.faces.size(); ++f)
            for (int v : m.faces[f])
              if (v == i) normal = normal + normal_of(f);
        }
        ASSERT_EQ(e.point, point) << name << " " << to_string(kind) << " " << i;
        ASSERT_EQ(e.normal, normal) << name << " " << to_string(kind) << " " << i;
        ASSERT_EQ(g.usable(i), !is_zero(normal)) << name << " " << i;
        std::array<std::pair<double, double>, 6> box;
        {
          CGAL::Protect_FPU_rounding<true> upward;
          const Contact<Interval> c = g.contact<Interval>(i);
          for (int k = 0; k < 3; ++k) {
            box[k] = {c.point[k].inf(), c.point[k].sup()};
            box[3 + k] = {c.normal[k].inf(), c.normal[k].sup()};
          }
        }
        for (int k = 0; k < 3; ++k) {
          EXPECT_TRUE(contains(box[k].first, box[k].second, point[k])) << name << " point " << i << " " << k;
          EXPECT_TRUE(contains(box[3 + k].first, box[3 + k].second, normal[k])) << name << " normal " << i << " " << k;
        }
        ++checked;
      }
      EXPECT_GE(checked, 300) << name;
    }
  }
}

}  // namespace
}  // namespace certgrasp
