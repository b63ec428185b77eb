// Tests of include/certgrasp/mesh/mesh_io.hpp: reading OFF/OBJ/PLY/STL, errors, writing PLY.

#include "certgrasp/mesh/mesh_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mass_properties.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "mesh/reader_checks.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

std::string data_file(const std::string& name) { return std::string(CERTGRASP_SOURCE_DIR) + "/data/" + name; }

// Real meshes from CGAL's demo data, fetched once by scripts/fetch_test_data.sh.
std::string real_mesh(const std::string& name) {
  const std::string dir = CERTGRASP_TEST_DATA_DIR;
  const std::string path = dir + "/" + name;
  if (!fs::exists(path)) {
    const std::string cmd = std::string("sh '") + CERTGRASP_SOURCE_DIR + "/scripts/fetch_test_data.sh' '" + dir + "'";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << "fetch_test_data.sh failed";
  }
  return path;
}

using TempDir = test_support::TempDirTest;

// Reference geometry: a cube with float-exact, non-trivial coordinates.
struct Soup {
  std::vector<Vec3<double>> v;
  std::vector<std::array<int, 3>> f;
};
Soup reference_cube() {
  Soup s;
  const double lo[3] = {-1.25, -0.375, 0.5}, hi[3] = {0.75, 1.625, 2.5};
  for (int i = 0; i < 8; ++i)
    s.v.push_back({(i & 4) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 1) ? hi[2] : lo[2]});
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& q : quads) {
    s.f.push_back({q[0], q[1], q[2]});
    s.f.push_back({q[0], q[2], q[3]});
  }
  return s;
}

std::string num(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string as_off(const Soup& s) {
  std::ostringstream o;
  o << "OFF\n# a comment\n" << s.v.size() << " " << s.f.size() << " 0\n";
  for (const auto& p : s.v) o << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
  for (const auto& t : s.f) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return o.str();
}
std::string as_obj(const Soup& s) {
  std::ostringstream o;
  o << "# cube\no cube\n";
  for (const auto& p : s.v) o << "v " << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
  for (const auto& t : s.f) o << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return o.str();
}
std::string as_ply_ascii(const Soup& s) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\nelement vertex " << s.v.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << s.f.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : s.v) o << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
  for (const auto& t : s.f) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return o.str();
}
template <class T>
void put(std::string& out, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));  // little endian host (x86-64 / aarch64)
  out.append(b, sizeof(T));
}
std::string as_ply_binary(const Soup& s) {
  std::ostringstream o;
  o << "ply\nformat binary_little_endian 1.0\nelement vertex " << s.v.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << s.f.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out = o.str();
  for (const auto& p : s.v)
    for (double x : p) put(out, static_cast<float>(x));
  for (const auto& t : s.f) {
    put(out, static_cast<unsigned char>(3));
    for (int i : t) put(out, static_cast<std::int32_t>(i));
  }
  return out;
}
std::string as_stl_ascii(const Soup& s) {
  std::ostringstream o;
  o << "solid cube\n";
  for (const auto& t : s.f) {
    o << "  facet normal 0 0 0\n    outer loop\n";
    for (int i : t) o << "      vertex " << num(s.v[i][0]) << " " << num(s.v[i][1]) << " " << num(s.v[i][2]) << "\n";
    o << "    endloop\n  endfacet\n";
  }
  o << "endsolid cube\n";
  return o.str();
}
std::string as_stl_binary(const Soup& s, float poison = 0, int poison_at = -1) {
  std::string out(80, ' ');
  put(out, static_cast<std::uint32_t>(s.f.size()));
  int corner = 0;
  for (const auto& t : s.f) {
    for (int k = 0; k < 3; ++k) put(out, 0.0f);
    for (int i : t) {
      for (int c = 0; c < 3; ++c) put(out, corner == poison_at && c == 1 ? poison : static_cast<float>(s.v[i][c]));
      ++corner;
    }
    put(out, static_cast<std::uint16_t>(0));
  }
  return out;
}

// Faces as coordinate triples, each rotated to start at its smallest corner, sorted: identical
// geometry and orientation regardless of vertex numbering.
std::vector<std::array<Vec3<double>, 3>> geometry(const Mesh& m) {
  std::vector<std::array<Vec3<double>, 3>> out;
  for (const auto& f : m.faces) {
    std::array<Vec3<double>, 3> t{m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]};
    auto mn = std::min_element(t.begin(), t.end()) - t.begin();
    std::rotate(t.begin(), t.begin() + mn, t.end());
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}
std::vector<std::array<Vec3<double>, 3>> geometry(const Soup& s) {
  Mesh m;
  m.vertices = s.v;
  m.faces = s.f;
  return geometry(m);
}

using MeshIo = TempDir;

TEST_F(MeshIo, SameCubeInEveryFormat) {
  const Soup s = reference_cube();
  const auto expected = geometry(s);
  struct Case {
    std::string name, content;
    bool same_numbering;
  };
  const std::vector<Case> cases = {
      {"cube.off", as_off(s), true},          {"cube.obj", as_obj(s), true},
      {"cube.ply", as_ply_ascii(s), true},    {"cube_bin.ply", as_ply_binary(s), true},
      {"cube.stl", as_stl_ascii(s), false},   {"cube_bin.stl", as_stl_binary(s), false},
      {"CUBE_UPPER.OFF", as_off(s), true},    {"cube_mixed.Stl", as_stl_binary(s), false},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    Mesh m = read_mesh(write(c.name, c.content));
    EXPECT_EQ(m.vertices.size(), 8u);
    EXPECT_EQ(m.faces.size(), 12u);
    EXPECT_EQ(geometry(m), expected);
    if (c.same_numbering) {
      EXPECT_EQ(m.vertices, s.v);
      EXPECT_EQ(m.faces, s.f);
      EXPECT_TRUE(m.notes.empty());
    } else {
      ASSERT_EQ(m.notes.size(), 1u);
      EXPECT_NE(m.notes[0].find("36 facet corners merged into 8 vertices"), std::string::npos) << m.notes[0];
    }
    SolidProperties sp = solid_properties(m);
    EXPECT_EQ(sp.volume, Exact(8));
    EXPECT_EQ(sp.centroid[0], Exact(-1, 4));
    EXPECT_EQ(sp.centroid[1], Exact(5, 8));
    EXPECT_EQ(sp.centroid[2], Exact(3, 2));
  }
}

TEST_F(MeshIo, StlMergesExactlyEqualCornersOnly) {
  Soup s = reference_cube();
  std::string text = as_stl_ascii(s);
  // Perturb one occurrence of a corner by one ulp: it must become a separate vertex.
  const std::string needle = "vertex " + num(s.v[0][0]) + " " + num(s.v[0][1]) + " " + num(s.v[0][2]);
  auto pos = text.find(needle);
  ASSERT_NE(pos, std::string::npos);
  const double nudged = std::nextafter(s.v[0][0], 0.0);
  text.replace(pos, needle.size(), "vertex " + num(nudged) + " " + num(s.v[0][1]) + " " + num(s.v[0][2]));
  Mesh m = read_mesh(write("nudged.stl", text));
  EXPECT_EQ(m.vertices.size(), 9u);
  // -0 and +0 are the same number: merged.
  Soup z;
  z.v = {{0.0, 0.0, 0.0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  z.f = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string t2 = as_stl_ascii(z);
  auto p2 = t2.find("vertex 0 0 0");
  ASSERT_NE(p2, std::string::npos);
  t2.replace(p2, 12, "vertex -0 0 -0");
  Mesh mz = read_mesh(write("zeros.stl", t2));
  EXPECT_EQ(mz.vertices.size(), 4u);
  EXPECT_EQ(solid_properties(mz).volume, Exact(1, 6));
}

TEST_F(MeshIo, TextCoordinatesAreTheNearestDouble) {
  const char* texts[] = {"0.1", "0.30000000000000004", "9007199254740993", "2.2250738585072011e-308",
                         "-1.00000000000000011102230246251565404236316680908203125",
                         "1.00000000000000011102230246251565404236316680908203126", "1e-320",
                         "123456789012345678901234567890"};
  std::ostringstream o;
  const int n = static_cast<int>(std::size(texts));
  o << "OFF\n" << n + 2 << " 1 0\n";
  for (const char* t : texts) o << t << " " << t << " " << t << "\n";
  o << "5 0 0\n0 5 0\n3 " << n << " " << n + 1 << " 0\n";
  Mesh m = read_mesh(write("digits.off", o.str()));
  for (int i = 0; i < n; ++i) {
    double expect = 0;
    const std::string t = texts[i];
    auto r = std::from_chars(t.data(), t.data() + t.size(), expect);  // correctly rounded
    ASSERT_EQ(r.ec, std::errc()) << t;
    EXPECT_EQ(m.vertices[i][0], expect) << t;
    EXPECT_EQ(m.vertices[i][2], expect) << t;
  }
  EXPECT_EQ(m.vertices[2][0], 9007199254740992.0);  // tie rounds to even
  EXPECT_EQ(m.vertices[5][0], std::nextafter(1.0, 2.0));  // just above the midpoint
}

TEST_F(MeshIo, ObjCornerSyntaxAndRelativeIndices) {
  const std::string obj =
      "mtllib x.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\ng part\nusemtl m\n"
      "f 1/1/1 3/1/1 2/1/1\nv 0 0 1\nf -4//1 -3//1 -1//1\nf 1/1 4/1 3/1\nf -3 -2 -1\n";
  Mesh m = read_mesh(write("variants.obj", obj));
  ASSERT_EQ(m.vertices.size(), 4u);
  const std::vector<std::array<int, 3>> faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_EQ(m.faces, faces);
  EXPECT_EQ(solid_properties(m).volume, Exact(1, 6));
}

TEST_F(MeshIo, AsciiPlyFloatPropertyIsRoundedToFloat) {
  // The file declares float: CGAL reads the text as the nearest float (as declared).
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0.1 0 0.1\n1 0 0\n0 1 0\n3 0 1 2\n";
  Mesh m = read_mesh(write("float.ply", ply));
  EXPECT_EQ(m.vertices[0][0], static_cast<double>(0.1f));
  EXPECT_EQ(m.vertices[0][2], 0.1);
}

TEST_F(MeshIo, MissingFile) {
  try {
    read_mesh(path("nope.off"));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path("nope.off"));
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh(dir_.string() + "/sub.off/"), FileError);
  fs::create_directory(path("dir.off"));
  EXPECT_THROW(read_mesh(path("dir.off")), FileError);
}

TEST_F(MeshIo, UnknownExtension) {
  const std::string p = write("cube.xyz", as_off(reference_cube()));
  try {
    read_mesh(p);
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(".xyz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh(write("noext", as_off(reference_cube()))), FileError);
}

// The reference cube with its six faces as quads (each once, outward, in the order of quads[]).
std::string quad_cube_off(const Soup& s) {
  std::ostringstream o;
  o << "OFF\n" << s.v.size() << " 6 0\n";
  for (const auto& p : s.v) o << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
  for (std::size_t f = 0; f < s.f.size(); f += 2)
    o << "4 " << s.f[f][0] << " " << s.f[f][1] << " " << s.f[f][2] << " " << s.f[f + 1][2] << "\n";
  return o.str();
}

// Each triangle uses three corners of its source polygon and faces the polygon's way, exactly.
void expect_triangles_of_polygons(const Mesh& m, const std::vector<std::vector<int>>& polygons) {
  ASSERT_EQ(m.source_faces.size(), m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const std::vector<int>& poly = polygons.at(static_cast<std::size_t>(m.source_faces[f]));
    std::array<std::size_t, 3> at{};
    for (int k = 0; k < 3; ++k) {
      const auto it = std::find(poly.begin(), poly.end(), m.faces[f][k]);
      ASSERT_NE(it, poly.end()) << "triangle " << f << " uses a vertex outside its polygon";
      at[k] = static_cast<std::size_t>(it - poly.begin());
    }
    // Corner positions in the polygon, rotated to start at the smallest: then increasing.
    const std::size_t r = static_cast<std::size_t>(std::min_element(at.begin(), at.end()) - at.begin());
    EXPECT_LT(at[r], at[(r + 1) % 3]) << "triangle " << f << " turns against its polygon";
    EXPECT_LT(at[(r + 1) % 3], at[(r + 2) % 3]) << "triangle " << f << " turns against its polygon";
  }
}

TEST_F(MeshIo, PolygonFacesAreSplitIntoTriangles) {
  const Soup cube = reference_cube();
  std::vector<std::vector<int>> quads;
  for (std::size_t f = 0; f < cube.f.size(); f += 2) quads.push_back({cube.f[f][0], cube.f[f][1], cube.f[f][2], cube.f[f + 1][2]});
  const std::string off = quad_cube_off(cube);
  std::string obj, ply = "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
                         "property double z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : cube.v) {
    obj += "v " + num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
    ply += num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
  }
  for (const auto& q : quads) {
    obj += "f";
    ply += "4";
    for (int i : q) {
      obj += " " + std::to_string(i + 1);
      ply += " " + std::to_string(i);
    }
    obj += "\n";
    ply += "\n";
  }
  std::string binary_off = "OFF BINARY\n";
  auto be32 = [&](std::uint32_t u) {
    for (int k = 3; k >= 0; --k) binary_off += static_cast<char>((u >> (8 * k)) & 0xff);
  };
  be32(8), be32(6), be32(0);
  for (const auto& p : cube.v)
    for (double x : p) {
      const float f = static_cast<float>(x);
      std::uint32_t u;
      std::memcpy(&u, &f, 4);
      be32(u);
    }
  for (const auto& q : quads) {
    be32(4);
    for (int i : q) be32(static_cast<std::uint32_t>(i));
  }
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"quads.off", off}, {"quads.obj", obj},
                                   {"quads.ply", ply}, {"quads-binary.off", binary_off}}) {
    SCOPED_TRACE(name);
    Mesh m = read_mesh(write(name, text));
    ASSERT_EQ(m.faces.size(), 12u);
    expect_triangles_of_polygons(m, quads);
    for (std::size_t f = 0; f < 12; ++f) EXPECT_EQ(m.source_faces[f], static_cast<int>(f / 2));
    ASSERT_FALSE(m.notes.empty());
    EXPECT_NE(m.notes.back().find("6 of the file's 6 faces are polygons"), std::string::npos) << m.notes.back();
    // The closed form: a 2 x 2 x 2 cube, closed and outward.
    const SolidProperties solid = solid_properties(m);
    EXPECT_EQ(solid.volume, Exact(8));
    EXPECT_EQ(solid.centroid, (Vec3<Exact>{Exact(-1, 4), Exact(5, 8), Exact(3, 2)}));
  }
  // Triangles and polygons mixed: faces before and after the first polygon keep their sources.
  const Mesh mixed = read_mesh(write("mixed.off", as_off(Soup{cube.v, {cube.f[0], cube.f[1]}}) + ""));
  EXPECT_TRUE(mixed.source_faces.empty()) << "a file of triangles only has no source map";
  std::string tail = "OFF\n8 3 0\n";
  for (const auto& p : cube.v) tail += num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
  tail += "3 0 1 3\n4 0 2 6 4\n3 4 5 7\n";
  const Mesh m = read_mesh(write("tail.off", tail));
  EXPECT_EQ(m.source_faces, (std::vector<int>{0, 1, 1, 2}));
}

// Real quad meshes of CGAL's demo data: every quad split into two triangles of its own corners,
// facing its way; the results are closed solids (cube_quad: the closed form, volume 8 centred at 0).
TEST_F(MeshIo, RealQuadMeshesAreSplitIntoClosedTriangleMeshes) {
  for (const char* name : {"cube_quad.off", "torus_quad.off"}) {
    SCOPED_TRACE(name);
    const std::string file = real_mesh(name);
    std::ifstream in(file);
    std::string keyword;
    std::size_t nv = 0, nf = 0, ne = 0;
    in >> keyword >> nv >> nf >> ne;
    for (std::size_t i = 0; i < nv; ++i) {
      double x, y, z;
      in >> x >> y >> z;
    }
    std::vector<std::vector<int>> polygons(nf);
    for (auto& poly : polygons) {
      std::size_t k = 0;
      in >> k;
      poly.resize(k);
      for (int& v : poly) in >> v;
    }
    ASSERT_TRUE(in) << "could not parse " << file;
    const Mesh m = read_mesh(file);
    EXPECT_EQ(m.faces.size(), 2 * nf);
    expect_triangles_of_polygons(m, polygons);
    const MeshTopology t = mesh_topology(m);
    EXPECT_TRUE(t.closed());
    EXPECT_TRUE(t.consistently_oriented());
    const SolidProperties solid = solid_properties(m);
    EXPECT_GT(solid.volume, 0);
    if (std::string(name) == "cube_quad.off") {
      EXPECT_EQ(solid.volume, Exact(8));
      EXPECT_EQ(solid.centroid, (Vec3<Exact>{Exact(0), Exact(0), Exact(0)}));
    }
  }
}

TEST_F(MeshIo, NonConvexPolygonTilesItsArea) {
  // A planar L (area 3) and a planar comb of 12 corners (area 11 by the shoelace formula, in
  // z = 0); every triangle must face +z and the areas add up: the polygon is tiled, no fold.
  const std::vector<std::vector<double>> shapes[2] = {
      {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}},
      {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
  const Exact areas[2] = {Exact(3), Exact(11)};
  for (int s = 0; s < 2; ++s) {
    SCOPED_TRACE(s);
    const auto& xy = shapes[s];
    std::string off = "OFF\n" + std::to_string(xy.size() + 1) + " " + std::to_string(xy.size() + 1) + " 0\n";
    for (const auto& p : xy) off += num(p[0]) + " " + num(p[1]) + " 0\n";
    off += "1 1 1\n" + std::to_string(xy.size());
    for (std::size_t i = xy.size(); i-- > 0;) off += " " + std::to_string(i);  // bottom: clockwise from above
    off += "\n";
    std::vector<std::vector<int>> polygons;
    polygons.push_back({});
    for (std::size_t i = xy.size(); i-- > 0;) polygons[0].push_back(static_cast<int>(i));
    for (std::size_t i = 0; i < xy.size(); ++i) {
      const std::size_t j = (i + 1) % xy.size();
      off += "3 " + std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(xy.size()) + "\n";
      polygons.push_back({static_cast<int>(i), static_cast<int>(j), static_cast<int>(xy.size())});
    }
    const Mesh m = read_mesh(write("lshape.off", off));
    ASSERT_EQ(m.faces.size(), 2 * xy.size() - 2);
    expect_triangles_of_polygons(m, polygons);
    Exact area = 0;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      if (m.source_faces[f] != 0) continue;
      const auto& a = m.vertices[m.faces[f][0]];
      const auto& b = m.vertices[m.faces[f][1]];
      const auto& c = m.vertices[m.faces[f][2]];
      // Seen from above the bottom turns clockwise: each triangle's z-area is negative.
      const Exact z = (Exact(b[0]) - a[0]) * (Exact(c[1]) - a[1]) - (Exact(b[1]) - a[1]) * (Exact(c[0]) - a[0]);
      EXPECT_LT(z, 0) << "triangle " << f << " folds over";
      area -= z / 2;
    }
    EXPECT_EQ(area, areas[s]);
    EXPECT_NO_THROW(solid_properties(m));
  }
}

TEST_F(MeshIo, FacesThatCannotBeTrianglesAreRefused) {
  auto refused = [&](const std::string& file, const std::string& text, int line, const std::string& why) {
    SCOPED_TRACE(file);
    try {
      read_mesh(write(file, text));
      ADD_FAILURE() << "no exception";
    } catch (const FileError& e) {
      EXPECT_EQ(e.line(), line);
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  const std::string v5 = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n3 0 1 4\n";
  refused("two.off", v5 + "2 0 1\n", 9, "face 1 has 2 vertices; a face needs at least 3");
  refused("repeat.off", v5 + "4 0 1 2 1\n", 9, "face 1 (a polygon of 4 vertices) cannot be split into triangles: it lists a vertex twice");
  refused("line.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n4 0 1 2 3\n", 7, "cannot be split into triangles");
  refused("bowtie.off", v5 + "4 0 1 3 2\n", 9, "cannot be split into triangles");
  std::string big = v5 + "1001";
  for (int i = 0; i < 1001; ++i) big += " " + std::to_string(i % 5);
  refused("big.off", big + "\n", 9, "face 1 has 1001 vertices; a polygon face may have at most 1000");
  refused("two.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n", 4, "face 0 has 2 vertices");
  refused("two.ply",
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
          "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n2 0 1\n",
          13, "face 0 has 2 vertices");
  std::string stl = as_stl_ascii(reference_cube());
  stl.insert(stl.find("    endloop"), "      vertex 9 9 9\n");
  refused("quad.stl", stl, 9, "facet 0 has 4 vertices; an STL facet has 3");
}

TEST_F(MeshIo, IndexOutOfRange) {
  const std::string off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 4\n3 1 2 3\n";
  try {
    read_mesh(write("range.off", off));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_NE(std::string(e.what()).find("vertex index 4, out of range"), std::string::npos) << e.what();
  }
  // OBJ: index n + 1 (CGAL 5.5's own check is off by one), and index 0.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 5\n";
  try {
    read_mesh(write("range.obj", obj));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(std::string(e.what()).find("vertex index 5, out of range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh(write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")), FileError);
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  try {
    read_mesh(write("range.ply", ply));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 13);
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  const std::string neg =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n";
  EXPECT_THROW(read_mesh(write("neg.ply", neg)), FileError);
}

TEST_F(MeshIo, NonFiniteCoordinate) {
  // Text NaN: CGAL cannot parse it; the message names the line and the token.
  const std::string off = "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
  try {
    read_mesh(write("nan.off", off));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("'nan'"), std::string::npos) << e.what();
  }
  // Overflow: CGAL reads 1e999 as infinity.
  const std::string inf = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e999 0\n3 0 1 2\n";
  try {
    read_mesh(write("inf.off", inf));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 5);
  }
  EXPECT_THROW(read_mesh(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")), FileError);
  EXPECT_THROW(read_mesh(write("inf.obj", "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n")), FileError);
  // Binary NaN: read as stored, rejected afterwards.
  const Soup s = reference_cube();
  try {
    read_mesh(write("nan.stl", as_stl_binary(s, std::numeric_limits<float>::quiet_NaN(), 7)));
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh(write("inf.stl", as_stl_binary(s, std::numeric_limits<float>::infinity(), 0))), FileError);
  std::string ply = as_ply_binary(s);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&ply[ply.find("end_header\n") + 11 + 4], &nan, 4);
  EXPECT_THROW(read_mesh(write("nan.ply", ply)), FileError);
}

TEST_F(MeshIo, ParseFailuresAndEmptyMeshes) {
  EXPECT_THROW(read_mesh(write("garbage.off", "this is not a mesh\n")), FileError);
  EXPECT_THROW(read_mesh(write("short.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n")), FileError);
  EXPECT_THROW(read_mesh(write("empty.off", "")), FileError);
  EXPECT_THROW(read_mesh(write("noface.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")), FileError);
  EXPECT_THROW(read_mesh(write("empty.stl", "")), FileError);
  EXPECT_THROW(read_mesh(write("empty.obj", "# nothing\n")), FileError);
  EXPECT_THROW(read_mesh(write("bad.obj", "v 0 0 0\nl 1 2\n")), FileError);
  EXPECT_THROW(read_mesh(write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\n")), FileError);
  EXPECT_THROW(read_mesh(write("huge.off", "OFF\n1000000000000 1 0\n0 0 0\n")), FileError);
  try {
    read_mesh(write("noface2.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"));
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
  }
  try {
    read_mesh(write("short2.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"));
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("ends after 2 of 4 vertices"), std::string::npos) << e.what();
  }
}

// The stream overloads read the bytes a file holds as the file reader does: the same mesh for
// every format, the same typed error at the same line for malformed bytes.
TEST_F(MeshIo, StreamReadsWhatTheFileReads) {
  const Soup s = reference_cube();
  const std::vector<std::pair<std::string, std::string>> good = {
      {"cube.off", as_off(s)},        {"cube.obj", as_obj(s)},           {"cube.ply", as_ply_ascii(s)},
      {"cube_bin.ply", as_ply_binary(s)}, {"cube.stl", as_stl_ascii(s)}, {"cube_bin.stl", as_stl_binary(s)}};
  for (const auto& [name, bytes] : good) {
    SCOPED_TRACE(name);
    const Mesh from_file = read_mesh(write(name, bytes));
    std::istringstream in(bytes);
    const Mesh from_stream = read_mesh(in, mesh_format_of(name), "cube-stream");
    EXPECT_EQ(from_stream.vertices, from_file.vertices);
    EXPECT_EQ(from_stream.faces, from_file.faces);
    EXPECT_EQ(from_stream.notes, from_file.notes);
    EXPECT_EQ(geometry(from_stream), geometry(s));
  }
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"bowtie.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 3 2\n"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
      {"p.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n"},
      {"list.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                   "4000000000 0 1 2\n"},
      {"open.stl", "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"},
      {"empty.off", ""}};
  for (const auto& [name, bytes] : bad) {
    SCOPED_TRACE(name);
    const std::string file = write(name, bytes);
    expect_same_file_error(file, [&] { read_mesh(file); }, [&] {
      std::istringstream in(bytes);
      read_mesh(in, mesh_format_of(name), "the-stream");
    });
  }
}

TEST_F(MeshIo, FormatOfAFileName) {
  EXPECT_EQ(mesh_format_of("a/b.OFF"), MeshFormat::off);
  EXPECT_EQ(mesh_format_of("b.obj"), MeshFormat::obj);
  EXPECT_EQ(mesh_format_of("b.Ply"), MeshFormat::ply);
  EXPECT_EQ(mesh_format_of("b.stl"), MeshFormat::stl);
  EXPECT_THROW(mesh_format_of("b.xyz"), FileError);
  EXPECT_THROW(mesh_format_of("noext"), FileError);
}

// A FIFO can be read only once: a reader that opened a PLY several times would see no data the
// second time (or block). The bytes are read once and everything works on them.
TEST_F(MeshIo, ReadsAPlyFromAFifo) {
  const Soup s = reference_cube();
  for (const std::string& bytes : {as_ply_ascii(s), as_ply_binary(s)}) {
    const Mesh m = read_through_fifo<Mesh>(path("cube.ply"), bytes, [](const std::string& f) { return read_mesh(f); });
    EXPECT_EQ(m.vertices, s.v);
    EXPECT_EQ(m.faces, s.f);
  }
}

TEST_F(MeshIo, WritePlyToAStreamWritesTheFileBytes) {
  Mesh m;
  const Soup s = reference_cube();
  m.vertices = s.v;
  m.faces = s.f;
  const std::vector<std::array<unsigned char, 3>> fc(m.faces.size(), {1, 2, 3}), vc(m.vertices.size(), {4, 5, 6});
  const std::string file = path("out.ply");
  write_ply(file, m, &fc, &vc);
  std::ostringstream out;
  write_ply(out, m, &fc, &vc);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream written;
  written << in.rdbuf();
  EXPECT_EQ(out.str(), written.str());
  std::istringstream back(out.str());
  const Mesh r = read_mesh(back, MeshFormat::ply, "back");
  EXPECT_EQ(r.vertices, m.vertices);
  EXPECT_EQ(r.faces, m.faces);
  // Points.
  write_points_ply(file, m.vertices, vc);
  std::ostringstream points;
  write_points_ply(points, m.vertices, vc);
  std::ifstream in2(file, std::ios::binary);
  std::ostringstream written2;
  written2 << in2.rdbuf();
  EXPECT_EQ(points.str(), written2.str());
}

TEST_F(MeshIo, WritePlyRoundTripsExactly) {
  Mesh m;
  m.vertices = {{0.1, 1.0 / 3.0, -1e-300}, {1e300, -0.0, 5e-324}, {std::nextafter(1.0, 2.0), -2.5, 7.0},
                {0.0, 0.0, 1.0}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::string p = path("out.ply");
  write_ply(p, m);
  Mesh back = read_mesh(p);
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.faces, m.faces);
  // Overwrite with colours; nothing else is left in the directory.
  std::vector<std::array<unsigned char, 3>> colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {1, 2, 3}};
  write_ply(p, m, &colors);
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("property uchar red"), std::string::npos);
  EXPECT_NE(text.str().find("\n3 1 2 3 1 2 3\n"), std::string::npos) << text.str();
  Mesh back2 = read_mesh(p);
  EXPECT_EQ(back2.vertices, m.vertices);
  EXPECT_EQ(back2.faces, m.faces);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.ply");
  }
  EXPECT_EQ(entries, 1);
  EXPECT_THROW(write_ply(dir_.string() + "/no/such/dir/out.ply", m), FileError);
  std::vector<std::array<unsigned char, 3>> wrong(2);
  EXPECT_THROW(write_ply(p, m, &wrong), InputError);
}

// Colours and faces come from the caller (Python passes arrays of any length): a mismatch is an
// InputError carrying the counts (was an InternalError), and nothing is written.
TEST_F(MeshIo, WritePlyRefusesColoursOrIndicesThatDoNotFitTheMesh) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::string p = path("never.ply");
  using Colors = std::vector<std::array<unsigned char, 3>>;
  // The InputError of write_ply (the stream variant must refuse alike, writing nothing).
  auto refusal = [&](const Mesh& mesh, const Colors* fc, const Colors* vc) -> InputError {
    std::ostringstream s;
    EXPECT_THROW(write_ply(s, mesh, fc, vc), InputError);
    EXPECT_EQ(s.str(), "");
    try {
      write_ply(p, mesh, fc, vc);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError";
    return InputError("", "", "");
  };
  const Colors three(3), four(4), five(5);
  InputError e = refusal(m, &three, nullptr);
  EXPECT_EQ(e.field(), "face colours");
  EXPECT_EQ(e.value(), "3 colours");
  EXPECT_NE(std::string(e.what()).find("one colour per face is needed: there are 4 faces"), std::string::npos)
      << e.what();
  e = refusal(m, nullptr, &five);
  EXPECT_EQ(e.field(), "vertex colours");
  EXPECT_EQ(e.value(), "5 colours");
  EXPECT_NE(std::string(e.what()).find("there are 4 vertices"), std::string::npos) << e.what();
  EXPECT_EQ(refusal(m, &four, &three).field(), "vertex colours");  // right face colours, wrong vertex ones
  Mesh bad = m;
  bad.faces[2][1] = 4;
  e = refusal(bad, nullptr, nullptr);
  EXPECT_EQ(e.field(), "mesh");
  EXPECT_EQ(e.value(), "4");
  EXPECT_NE(std::string(e.what()).find("face 2 has a vertex index outside [0, 4)"), std::string::npos) << e.what();
  bad.faces[2][1] = -1;
  EXPECT_EQ(refusal(bad, &four, nullptr).value(), "-1");
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(fs::is_empty(dir_)) << "no temporary file left";
}

TEST_F(MeshIo, WritePlyOfGeneratedMesh) {
  Mesh m = read_mesh(data_file("ellipsoid.off"));
  write_ply(path("e.ply"), m);
  Mesh back = read_mesh(path("e.ply"));
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.faces, m.faces);
}

TEST(MeshIoData, GeneratedMeshesLoad) {
  for (const char* name : {"box.off", "ellipsoid.off", "cylinder.off", "tetra.off", "cube.off"}) {
    Mesh m = read_mesh(data_file(name));
    EXPECT_GT(m.faces.size(), 3u) << name;
    EXPECT_TRUE(m.notes.empty()) << name;
  }
  EXPECT_EQ(read_mesh(data_file("cube.off")).faces.size(), 12u);
  const auto box = read_mesh(data_file("box.off"));
  EXPECT_GE(box.faces.size(), 1200u);
  EXPECT_LE(box.faces.size(), 3500u);
}

TEST(MeshIoData, RealMeshesLoad) {
  struct Expect {
    const char* name;
    std::size_t vertices, faces;
  };
  for (const Expect& e : {Expect{"elephant.off", 2775, 5558}, Expect{"fandisk.off", 6475, 12946},
                          Expect{"bunny00.off", 37706, 75408}, Expect{"cube-shuffled.off", 8, 12},
                          Expect{"elephant-with-holes.off", 2798, 4463}}) {
    Mesh m = read_mesh(real_mesh(e.name));
    EXPECT_EQ(m.vertices.size(), e.vertices) << e.name;
    EXPECT_EQ(m.faces.size(), e.faces) << e.name;
  }
}

}  // namespace
}  // namespace certgrasp
