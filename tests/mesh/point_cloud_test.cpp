// Tests of include/certgrasp/mesh/point_cloud.hpp (reading clouds, k-nearest-neighbour contact
// points, the centroid) and of the point / vertex-colour PLY writers in mesh_io.hpp.

#include "certgrasp/mesh/point_cloud.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/contact_points.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "mesh/reader_checks.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

std::string data_file(const std::string& name) { return std::string(CERTGRASP_SOURCE_DIR) + "/data/" + name; }

std::string num(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Vec3<Exact> exact3(const Vec3<double>& v) {
  return {exact_from_double(v[0]), exact_from_double(v[1]), exact_from_double(v[2])};
}

/// k nearest neighbours, the file's normals taken as inward.
CloudOptions inward_options(int k) { return {.neighbours = k, .given = CloudNormals::inward}; }

class CloudFiles : public test_support::TempDirTest {
protected:
  // Expects read_point_cloud to throw FileError at `line` with `part` in the message.
  void expect_error(const std::string& file, int line, const std::string& part) const {
    try {
      read_point_cloud(file);
      ADD_FAILURE() << file << ": no error, expected '" << part << "'";
    } catch (const FileError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_TRUE(contains(e.what(), part)) << e.what() << "\n  expected: " << part;
      EXPECT_EQ(e.path(), file);
    }
  }
};

// A small reference cloud with awkward values (not float-exact, subnormal, negative zero).
PointCloud reference_cloud() {
  PointCloud c;
  c.points = {{0.1, 1.0 / 3.0, -2.5}, {1e300, -0.0, 5e-324}, {std::nextafter(1.0, 2.0), -7.0, 0.0},
              {-1.25, 2.0, 3.0}};
  c.normals = {{0.0, 0.0, 1.0}, {-0.3, 0.7, 1e-200}, {1.0, 1.0, 1.0}, {0.2, -0.1, 0.0}};
  return c;
}

std::string as_xyz(const PointCloud& c) {
  std::string s = "# x y z nx ny nz\n";
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (double x : c.points[i]) s += num(x) + " ";
    for (double x : c.normals[i]) s += num(x) + " ";
    s += "\n";
  }
  return s;
}

std::string ply_header(const std::string& format, std::size_t n, const std::string& type,
                       const std::string& extra_vertex_props = "", const std::string& extra_elements = "") {
  std::string h = "ply\nformat " + format + " 1.0\ncomment test\nelement vertex " + std::to_string(n) + "\n";
  for (const char* p : {"x", "y", "z", "nx", "ny", "nz"}) h += "property " + type + " " + p + "\n";
  h += extra_vertex_props + extra_elements + "end_header\n";
  return h;
}

template <class T>
void put(std::string& out, T x, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));  // little endian host (x86-64 / aarch64)
  static_assert(std::endian::native == std::endian::little);
  if (big_endian) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string as_binary_ply(const PointCloud& c, bool big_endian) {
  std::string out = ply_header(big_endian ? "binary_big_endian" : "binary_little_endian", c.size(), "double",
                               "property uchar red\n");
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (double x : c.points[i]) put(out, x, big_endian);
    for (double x : c.normals[i]) put(out, x, big_endian);
    put(out, static_cast<unsigned char>(200), big_endian);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Enumerations

TEST(CloudNormalsEnum, ParseAndPrint) {
  EXPECT_EQ(parse_cloud_normals("inward"), CloudNormals::inward);
  EXPECT_EQ(parse_cloud_normals("outward"), CloudNormals::outward);
  EXPECT_EQ(to_string(CloudNormals::inward), "inward");
  EXPECT_EQ(to_string(CloudNormals::outward), "outward");
  EXPECT_THROW(parse_cloud_normals("Outward"), InputError);
  EXPECT_THROW(parse_cloud_normals(""), InputError);
  EXPECT_THROW(parse_cloud_normals("in"), InputError);
  const CloudOptions defaults;
  EXPECT_EQ(defaults.neighbours, 8);
  EXPECT_EQ(defaults.given, CloudNormals::outward);
}

TEST(CloudPointKind, ParsePrintAndMeshRejection) {
  EXPECT_EQ(parse_point_kind("cloud"), PointKind::cloud);
  EXPECT_EQ(to_string(PointKind::cloud), "cloud");
  EXPECT_EQ(parse_point_kind(to_string(PointKind::cloud)), PointKind::cloud);
  const Mesh m = read_mesh(data_file("tetra.off"));
  EXPECT_THROW(contact_points<Exact>(m, mesh_topology(m), PointKind::cloud), InputError);
  EXPECT_THROW(contact_points<double>(m, mesh_topology(m), PointKind::cloud), InputError);
}

// ---------------------------------------------------------------------------------------------
// Reading text clouds

TEST_F(CloudFiles, ReadsXyzExactly) {
  const PointCloud ref = reference_cloud();
  for (const char* ext : {"c.xyz", "c.txt", "c.pts", "C.XYZ"}) {
    const PointCloud c = read_point_cloud(write(ext, as_xyz(ref)));
    EXPECT_EQ(c.points, ref.points) << ext;
    EXPECT_EQ(c.normals, ref.normals) << ext;
    EXPECT_TRUE(c.notes.empty()) << ext;
    EXPECT_TRUE(std::signbit(c.points[1][1])) << "-0 is read as -0";
  }
}

TEST_F(CloudFiles, XyzNearestDoubleCommentsBlankLinesCrLf) {
  const std::string text =
      "# header comment\n"
      "\n"
      "  0.1\t+0.2 0.3e0   1 0 0   # trailing comment\r\n"
      "\t\n"
      "-1e-400 2.2250738585072011e-308 1.7976931348623157e308 0 -1E+0 .5\r\n"
      "# only a comment\n"
      "0.30000000000000004 4.9406564584124654e-324 -0 1. 2 3";  // no final newline
  const PointCloud c = read_point_cloud(write("a.xyz", text));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[0], (Vec3<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(c.normals[0], (Vec3<double>{1, 0, 0}));
  EXPECT_EQ(c.points[1][0], 0.0);  // underflow: the nearest double
  EXPECT_TRUE(std::signbit(c.points[1][0]));
  EXPECT_EQ(c.points[1][1], 2.2250738585072011e-308);
  EXPECT_EQ(c.points[1][2], std::numeric_limits<double>::max());
  EXPECT_EQ(c.normals[1], (Vec3<double>{0, -1, 0.5}));
  EXPECT_EQ(c.points[2][0], 0.1 + 0.2);
  EXPECT_EQ(c.points[2][1], std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(c.normals[2], (Vec3<double>{1, 2, 3}));
}

TEST_F(CloudFiles, PtsCountLine) {
  const PointCloud c = read_point_cloud(write("a.pts", "# comment\n2\n0 0 0 1 0 0\n1 0 0 0 1 0\n"));
  EXPECT_EQ(c.size(), 2u);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_TRUE(contains(c.notes[0], "point count")) << c.notes[0];
  expect_error(write("b.pts", "3\n0 0 0 1 0 0\n1 0 0 0 1 0\n"), 1, "says 3 but the file has 2 points");
  // Only the first data line may be a count.
  expect_error(write("c.xyz", "0 0 0 1 0 0\n1\n"), 2, "expected 6 columns x y z nx ny nz, got 1");
}

TEST_F(CloudFiles, XyzErrors) {
  expect_error(write("n3.xyz", "0 0 0 1 0 0\n# c\n1 2 3\n"), 3, "no normal");
  expect_error(write("n5.xyz", "0 0 0 1 0 0\n1 2 3 4 5\n"), 2, "expected 6 columns x y z nx ny nz, got 5");
  expect_error(write("n7.xyz", "0 0 0 1 0 0 0\n"), 1, "got 7");
  expect_error(write("bad.xyz", "0 0 0 1 0 0\n0 0 1.0.0 1 0 0\n"), 2, "column 3 (z): malformed number '1.0.0'");
  expect_error(write("bad2.xyz", "0 0 abc 1 0 0\n"), 1, "malformed number 'abc'");
  expect_error(write("hex.xyz", "0x1p3 0 0 1 0 0\n"), 1, "malformed number '0x1p3'");
  expect_error(write("comma.xyz", "0,0,0,1,0,0\n"), 1, "got 1");
  expect_error(write("pm.xyz", "+-1 0 0 1 0 0\n"), 1, "malformed number '+-1'");
  expect_error(write("nan.xyz", "0 0 0 1 0 0\n\n0 nan 0 1 0 0\n"), 3, "column 2 (y): 'nan' is not a number (NaN)");
  expect_error(write("nan2.xyz", "0 0 0 1 0 -NaN\n"), 1, "(NaN)");
  expect_error(write("inf.xyz", "0 0 0 inf 0 0\n"), 1, "column 4 (nx): 'inf' is infinite");
  expect_error(write("inf2.xyz", "0 0 -Infinity 1 0 0\n"), 1, "is infinite");
  expect_error(write("big.xyz", "1e400 0 0 1 0 0\n"), 1, "'1e400' overflows a double");
  expect_error(write("zero.xyz", "0 0 0 1 0 0\n1 1 1 0 -0 0e5\n"), 2, "is the zero vector");
  expect_error(write("empty.xyz", ""), 0, "no points");
  expect_error(write("comments.xyz", "# nothing\n\n   \n# here\n"), 0, "no points");
  expect_error(write("zero-count.pts", "0\n"), 0, "no points");
  expect_error(path("missing.xyz"), 0, "no such file");
  expect_error(write("a.obj", "0 0 0 1 0 0\n"), 0, "unknown point-cloud format '.obj'");
  expect_error(write("noext", "0 0 0 1 0 0\n"), 0, "no extension");
  fs::create_directory(path("dir.xyz"));
  expect_error(path("dir.xyz"), 0, "is a directory");
}

// ---------------------------------------------------------------------------------------------
// Reading PLY clouds

TEST_F(CloudFiles, ReadsAsciiPly) {
  const PointCloud ref = reference_cloud();
  std::string text = ply_header("ascii", ref.size(), "double", "property uchar red\n",
                                "element face 1\nproperty list uchar int vertex_indices\n");
  for (std::size_t i = 0; i < ref.size(); ++i) {
    for (double x : ref.points[i]) text += num(x) + " ";
    for (double x : ref.normals[i]) text += num(x) + " ";
    text += "17\n";
  }
  text += "3 0 1 2\n";
  const PointCloud c = read_point_cloud(write("a.ply", text));
  EXPECT_EQ(c.points, ref.points);
  EXPECT_EQ(c.normals, ref.normals);
  ASSERT_EQ(c.notes.size(), 2u);
  EXPECT_TRUE(contains(c.notes[0], "ignored the 'face' element (1 records)")) << c.notes[0];
  EXPECT_TRUE(contains(c.notes[1], "ignored the vertex properties red")) << c.notes[1];
}

// The stream overload reads the bytes a file holds as the file reader does: the same cloud for
// every format, the same typed error at the same line for malformed bytes.
TEST_F(CloudFiles, StreamReadsWhatTheFileReads) {
  const PointCloud ref = reference_cloud();
  const std::vector<std::pair<std::string, std::string>> good = {
      {"c.xyz", as_xyz(ref)}, {"le.ply", as_binary_ply(ref, false)}, {"be.ply", as_binary_ply(ref, true)}};
  for (const auto& [name, bytes] : good) {
    SCOPED_TRACE(name);
    const PointCloud from_file = read_point_cloud(write(name, bytes));
    std::istringstream in(bytes);
    const PointCloud from_stream = read_point_cloud(in, cloud_format_of(name), "cloud-stream");
    EXPECT_EQ(from_stream.points, ref.points);
    EXPECT_EQ(from_stream.normals, ref.normals);
    EXPECT_EQ(from_stream.points, from_file.points);
    EXPECT_EQ(from_stream.normals, from_file.normals);
    EXPECT_EQ(from_stream.notes, from_file.notes);
  }
  std::string truncated = as_binary_ply(ref, false);
  truncated.resize(truncated.size() - 5);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"n3.xyz", "0 0 0 1 0 0\n# c\n1 2 3\n"},
      {"nosig.ply", "plx\nformat ascii 1.0\n"},
      {"short.ply", ply_header("ascii", 3, "double") + "0 0 0 1 0 0\n1 1 1 1 0 0\n"},
      {"btrunc.ply", truncated},
      {"empty.xyz", ""}};
  for (const auto& [name, bytes] : bad) {
    SCOPED_TRACE(name);
    const std::string file = write(name, bytes);
    expect_same_file_error(file, [&] { read_point_cloud(file); }, [&] {
      std::istringstream in(bytes);
      read_point_cloud(in, cloud_format_of(name), "the-stream");
    });
  }
  EXPECT_EQ(cloud_format_of("a.PTS"), CloudFormat::xyz);
  EXPECT_EQ(cloud_format_of("a.ply"), CloudFormat::ply);
  EXPECT_THROW(cloud_format_of("a.off"), FileError);
}

// A FIFO can be read only once: the PLY cloud is read from one buffer.
TEST_F(CloudFiles, ReadsAPlyFromAFifo) {
  const PointCloud ref = reference_cloud();
  const PointCloud c = read_through_fifo<PointCloud>(path("cloud.ply"), as_binary_ply(ref, false),
                                                     [](const std::string& f) { return read_point_cloud(f); });
  EXPECT_EQ(c.points, ref.points);
  EXPECT_EQ(c.normals, ref.normals);
}

TEST_F(CloudFiles, AsciiPlyFloatPropertiesAreFloats) {
  const std::string text = ply_header("ascii", 1, "float") + "0.1 0.2 0.3 1 0.7 0\n";
  const PointCloud c = read_point_cloud(write("f.ply", text));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], (Vec3<double>{double(0.1f), double(0.2f), double(0.3f)}));
  EXPECT_EQ(c.normals[0], (Vec3<double>{1.0, double(0.7f), 0.0}));
}

TEST_F(CloudFiles, ReadsBinaryPlyBothEndians) {
  const PointCloud ref = reference_cloud();
  for (bool big : {false, true}) {
    const PointCloud c = read_point_cloud(write(big ? "be.ply" : "le.ply", as_binary_ply(ref, big)));
    EXPECT_EQ(c.points, ref.points) << big;
    EXPECT_EQ(c.normals, ref.normals) << big;
  }
  // float32 properties, stored values taken as they are.
  std::string out = ply_header("binary_little_endian", 2, "float32");
  for (float x : {0.1f, -2.0f, 1e-40f, 0.0f, 0.0f, -1.0f, 3.0f, 4.0f, 5.0f, 0.6f, 0.8f, 0.0f}) put(out, x, false);
  const PointCloud c = read_point_cloud(write("f32.ply", out));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], (Vec3<double>{double(0.1f), -2.0, double(1e-40f)}));
  EXPECT_EQ(c.normals[1], (Vec3<double>{double(0.6f), double(0.8f), 0.0}));
}

TEST_F(CloudFiles, PlyErrors) {
  // No normals at all (a plain point PLY, e.g. what write_points_ply writes).
  expect_error(write("nonormal.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                     "property double z\nend_header\n0 0 0\n"),
               3, "no normals");
  expect_error(write("partial.ply",
                     "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                     "property double z\nproperty double nx\nproperty double ny\nend_header\n0 0 0 1 0\n"),
               3, "no normals");
  expect_error(write("noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                                "property double nx\nproperty double ny\nproperty double nz\nend_header\n0 0 1 0 0\n"),
               3, "no 'z' property");
  expect_error(write("int.ply", ply_header("ascii", 1, "int") + "0 0 0 1 0 0\n"), 5, "'x' is declared 'int'");
  expect_error(write("novertex.ply", "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int v\nend_header\n"),
               0, "no vertex element");
  expect_error(write("empty.ply", ply_header("ascii", 0, "double")), 4, "no points");
  expect_error(write("nosig.ply", "plx\nformat ascii 1.0\n"), 1, "missing 'ply' signature");
  expect_error(write("fmt.ply", "ply\nformat utf8 1.0\nend_header\n"), 2, "unknown PLY format 'utf8'");
  expect_error(write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\n"), 4, "no end_header");
  expect_error(write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n"), 4,
               "unknown PLY type 'real'");
  // ASCII data problems, with the line.
  const std::string h = ply_header("ascii", 3, "double");  // 11 header lines
  expect_error(write("nan.ply", h + "0 0 0 1 0 0\n0 0 nan 1 0 0\n1 1 1 1 0 0\n"), 13, "property z: 'nan' is not a number");
  expect_error(write("inf.ply", h + "0 0 0 1 0 0\n1 1 1 1 0 0\n0 0 0 1 -inf 0\n"), 14, "property ny: '-inf' is infinite");
  expect_error(write("cols.ply", h + "0 0 0 1 0\n0 0 0 1 0 0 0\n1 1 1 1 0 0\n"), 12, "too few values");
  expect_error(write("cols2.ply", h + "0 0 0 1 0 0\n0 0 0 1 0 0 0\n1 1 1 1 0 0\n"), 13, "more than the header declares");
  expect_error(write("short.ply", h + "0 0 0 1 0 0\n1 1 1 1 0 0\n"), 13, "ends after 2 of 3 'vertex' records");
  expect_error(write("zero.ply", h + "0 0 0 1 0 0\n1 1 1 0 0 0\n2 2 2 1 0 0\n"), 13, "vertex 1: the normal is the zero vector");
  expect_error(write("overflow.ply", ply_header("ascii", 1, "float") + "1e39 0 0 1 0 0\n"), 12, "property x: '1e39' overflows a float (declared 'float')");
  // The largest float, and a value that rounds down to it, are fine.
  EXPECT_EQ(read_point_cloud(write("maxf.ply", ply_header("ascii", 1, "float") + "3.4028235e38 0 0 1 0 0\n")).points[0][0],
            double(std::numeric_limits<float>::max()));
  // Binary problems: no line.
  PointCloud bad = reference_cloud();
  bad.normals[2] = {std::nan(""), 0, 0};
  expect_error(write("bnan.ply", as_binary_ply(bad, false)), 0, "vertex 2 has a non-finite value");
  bad = reference_cloud();
  bad.normals[3] = {0.0, -0.0, 0.0};
  expect_error(write("bzero.ply", as_binary_ply(bad, true)), 0, "vertex 3: the normal is the zero vector");
  std::string truncated = as_binary_ply(reference_cloud(), false);
  truncated.resize(truncated.size() - 5);
  // Refused before CGAL reads (its binary reader does not check reads past the end).
  expect_error(write("btrunc.ply", truncated), 4, "the binary PLY data ends inside record 3 of element 'vertex'");
}

// ---------------------------------------------------------------------------------------------
// Contact points and the k-nearest-neighbour graph

double sq_dist(const Vec3<double>& a, const Vec3<double>& b) {
  // Same evaluation order as CGAL's Euclidean_distance (sum of squared differences, x y z).
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// Brute-force symmetric kNN graph (ties broken by index; use only on tie-free clouds).
std::vector<std::set<int>> brute_force_graph(const std::vector<Vec3<double>>& p, int k) {
  const int n = static_cast<int>(p.size());
  std::vector<std::set<int>> g(p.size());
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < n; ++j)
      if (j != i) d.emplace_back(sq_dist(p[i], p[j]), j);
    std::sort(d.begin(), d.end());
    for (int t = 0; t < k; ++t) {
      g[i].insert(d[t].second);
      g[d[t].second].insert(i);
    }
  }
  return g;
}

template <class T>
std::vector<std::set<int>> graph_of(const ContactPointSet<T>& s) {
  std::vector<std::set<int>> g(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int e = s.neighbour_offsets[i]; e < s.neighbour_offsets[i + 1]; ++e) g[i].insert(s.neighbours[e]);
  return g;
}

// CSR well formed: sizes, ascending, no repetition, no self loop, symmetric, degree >= k; and
// the tie-aware kNN property: i ~ j only if j is within i's k-th nearest distance or i within
// j's, and each i has at least k neighbours within its k-th nearest distance.
template <class T>
void check_knn_graph(const ContactPointSet<T>& s, const std::vector<Vec3<double>>& p, int k) {
  const std::size_t n = p.size();
  ASSERT_EQ(s.neighbour_offsets.size(), n + 1);
  ASSERT_EQ(s.neighbour_offsets[0], 0);
  ASSERT_EQ(static_cast<std::size_t>(s.neighbour_offsets[n]), s.neighbours.size());
  std::vector<double> kth(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> d;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) d.push_back(sq_dist(p[i], p[j]));
    std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
    kth[i] = d[k - 1];
  }
  const auto g = graph_of(s);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GE(s.num_neighbours(static_cast<int>(i)), k) << i;
    int within = 0;
    for (int e = s.neighbour_offsets[i]; e < s.neighbour_offsets[i + 1]; ++e) {
      const int j = s.neighbours[e];
      ASSERT_GE(j, 0);
      ASSERT_LT(static_cast<std::size_t>(j), n);
      ASSERT_NE(static_cast<std::size_t>(j), i) << "self loop";
      if (e > s.neighbour_offsets[i]) ASSERT_LT(s.neighbours[e - 1], j) << "not ascending / repeated";
      ASSERT_TRUE(g[j].count(static_cast<int>(i))) << "not symmetric: " << i << " ~ " << j;
      const double d = sq_dist(p[i], p[j]);
      ASSERT_TRUE(d <= kth[i] || d <= kth[j]) << i << " ~ " << j << " is not a k-nearest pair";
      if (d <= kth[i]) ++within;
    }
    ASSERT_GE(within, k) << "point " << i << " lacks some of its k nearest";
  }
}

PointCloud random_cloud(std::mt19937_64& rng, std::size_t n) {
  PointCloud c;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    c.points.push_back({u(rng), 0.5 * u(rng), 2.0 * u(rng)});
    c.normals.push_back({-c.points.back()[0], -c.points.back()[1], -c.points.back()[2]});  // inward
  }
  return c;
}

TEST(CloudContactPoints, KnnGraphMatchesBruteForce) {
  std::mt19937_64 rng(20240611);
  for (std::size_t n : {2u, 3u, 10u, 65u, 400u}) {
    const PointCloud c = random_cloud(rng, n);
    for (int k : {1, 2, 3, 8, 17, 64}) {
      if (static_cast<std::size_t>(k) >= n) continue;
      const CloudOptions opt = inward_options(k);
      const auto s = cloud_contact_points<double>(c, opt, nullptr);
      EXPECT_EQ(graph_of(s), brute_force_graph(c.points, k)) << "n " << n << " k " << k;
      check_knn_graph(s, c.points, k);
      const auto e = cloud_contact_points<Exact>(c, opt, nullptr);
      EXPECT_EQ(e.neighbour_offsets, s.neighbour_offsets);
      EXPECT_EQ(e.neighbours, s.neighbours);
    }
  }
}

TEST(CloudContactPoints, KnnGraphWithDuplicatesAndTies) {
  // 30 copies of one point (more than k + 1 and than a Kd-tree bucket), a grid with many equal
  // distances, and some duplicates of grid points.
  PointCloud c;
  for (int i = 0; i < 30; ++i) c.points.push_back({0.5, 0.5, 0.5});
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 5; ++y)
      for (int z = 0; z < 4; ++z) c.points.push_back({double(x), double(y), double(z)});
  c.points.push_back({1, 1, 1});
  c.points.push_back({4, 4, 3});
  c.points.push_back({4, 4, 3});
  for (const auto& p : c.points) c.normals.push_back({2.0 - p[0], 2.0 - p[1], 1.5 - p[2]});
  c.normals[0] = {1, 0, 0};
  for (int k : {1, 4, 8, 29, 30, 31, 64}) {
    const auto s = cloud_contact_points<Exact>(c, inward_options(k), nullptr);
    check_knn_graph(s, c.points, k);
    if (k == 29) {
      // Each copy's 29 nearest are exactly the other copies (distance 0).
      const auto g = graph_of(s);
      for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 30; ++j)
          if (j != i) EXPECT_TRUE(g[i].count(j)) << i << " " << j;
    }
  }
  // Two copies only: each is the other's neighbour.
  PointCloud two;
  two.points = {{1, 2, 3}, {1, 2, 3}};
  two.normals = {{1, 0, 0}, {-1, 0, 0}};
  const auto s = cloud_contact_points<double>(two, inward_options(1), nullptr);
  EXPECT_EQ(s.neighbours, (std::vector<int>{1, 0}));
  EXPECT_EQ(s.neighbour_offsets, (std::vector<int>{0, 1, 2}));
}

TEST(CloudContactPoints, NeighbourCountValidated) {
  std::mt19937_64 rng(7);
  const PointCloud c = random_cloud(rng, 10);
  for (int k : {0, -1, 65, 1000}) {
    EXPECT_THROW(cloud_contact_points<Exact>(c, inward_options(k), nullptr), InputError) << k;
    EXPECT_THROW(cloud_contact_points<double>(c, inward_options(k), nullptr), InputError) << k;
  }
  EXPECT_THROW(cloud_contact_points<double>(c, inward_options(10), nullptr), InputError);
  EXPECT_THROW(cloud_contact_points<double>(c, inward_options(11), nullptr), InputError);
  EXPECT_NO_THROW(cloud_contact_points<double>(c, inward_options(9), nullptr));
  try {
    cloud_contact_points<double>(c, inward_options(10), nullptr);
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "neighbours");
    EXPECT_TRUE(contains(e.what(), "smaller than the number of points (10)")) << e.what();
  }
  const std::mt19937_64::result_type seed = 8;
  std::mt19937_64 rng2(seed);
  const PointCloud big = random_cloud(rng2, 100);
  EXPECT_NO_THROW(cloud_contact_points<double>(big, inward_options(64), nullptr));
  EXPECT_THROW(cloud_contact_points<double>(big, inward_options(65), nullptr), InputError);
}

TEST(CloudContactPoints, MalformedCloudRejected) {
  PointCloud c = reference_cloud();
  for (auto& p : c.points) p = {p[0] * 1e-300, 1, 1};
  c.normals.pop_back();
  EXPECT_THROW(cloud_contact_points<Exact>(c, inward_options(1), nullptr), InputError);
  PointCloud z;
  z.points = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}};
  z.normals = {{0, 0, -1}, {0, 0, 0}, {-1, 0, 0}};
  EXPECT_THROW(cloud_contact_points<double>(z, inward_options(1), nullptr), InputError);
  z.normals[1] = {0, 0, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(cloud_contact_points<double>(z, inward_options(1), nullptr), InputError);
  z.normals[1] = {0, 0, 1};
  z.points[2][0] = std::nan("");
  EXPECT_THROW(cloud_contact_points<double>(z, inward_options(1), nullptr), InputError);
}

TEST(CloudContactPoints, SphereCloudNormalsPointToTheCentroid) {
  const PointCloud cloud = read_point_cloud(data_file("sphere_cloud.xyz"));
  ASSERT_EQ(cloud.size(), 2000u);
  EXPECT_TRUE(cloud.notes.empty());
  // The data file: unit sphere up to the 9-decimal rounding, normal == point, point symmetric.
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR(std::sqrt(sq_dist(cloud.points[i], {0, 0, 0})), 1.0, 2e-9) << i;
    EXPECT_EQ(cloud.normals[i], cloud.points[i]) << i;
    const auto& q = cloud.points[cloud.size() - 1 - i];
    EXPECT_EQ(cloud.points[i], (Vec3<double>{-q[0], -q[1], -q[2]})) << i;
  }
  const Vec3<Exact> c = cloud_centroid(cloud);
  EXPECT_EQ(c, (Vec3<Exact>{0, 0, 0}));

  std::vector<std::string> notes;
  const auto s = cloud_contact_points<Exact>(cloud, CloudOptions{}, &notes);  // outward, k = 8
  EXPECT_EQ(s.kind, PointKind::cloud);
  EXPECT_FALSE(s.exact_normals);
  ASSERT_EQ(s.size(), 2000u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.points[i], exact3(cloud.points[i]));
    const Vec3<Exact> n = s.normals[i];
    EXPECT_EQ(n, exact3({-cloud.normals[i][0], -cloud.normals[i][1], -cloud.normals[i][2]}));
    // Inward: exactly towards the centroid, n = (c - p).
    EXPECT_GT(sgn(dot(n, c - s.points[i])), 0) << i;
    EXPECT_EQ(sgn(squared_norm(cross(n, c - s.points[i]))), 0) << i;
  }
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_TRUE(contains(notes[0], "taken as given")) << notes[0];
  EXPECT_TRUE(contains(notes[0], "not exact")) << notes[0];
  check_knn_graph(s, cloud.points, 8);
  // A sample of a smooth surface: neighbours are close (the spiral spacing is about 0.08).
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int e = s.neighbour_offsets[i]; e < s.neighbour_offsets[i + 1]; ++e)
      EXPECT_LT(sq_dist(cloud.points[i], cloud.points[static_cast<std::size_t>(s.neighbours[e])]), 0.2 * 0.2);

  // The double instantiation: the same points, normals and graph, in double.
  const auto d = cloud_contact_points<double>(cloud, CloudOptions{}, nullptr);
  EXPECT_EQ(d.kind, PointKind::cloud);
  EXPECT_FALSE(d.exact_normals);
  EXPECT_EQ(d.points, cloud.points);
  for (std::size_t i = 0; i < d.size(); ++i)
    EXPECT_EQ(d.normals[i], (Vec3<double>{-cloud.normals[i][0], -cloud.normals[i][1], -cloud.normals[i][2]}));
  EXPECT_EQ(d.neighbours, s.neighbours);
  EXPECT_EQ(d.neighbour_offsets, s.neighbour_offsets);
}

TEST(CloudContactPoints, OutwardTakenForInwardThrows) {
  const PointCloud cloud = read_point_cloud(data_file("sphere_cloud.xyz"));
  for (const bool exact : {true, false}) {
    try {
      if (exact)
        cloud_contact_points<Exact>(cloud, inward_options(8), nullptr);
      else
        cloud_contact_points<double>(cloud, inward_options(8), nullptr);
      ADD_FAILURE() << "outward normals taken as inward were accepted";
    } catch (const GeometryError& e) {
      EXPECT_TRUE(contains(e.what(), "2000 of 2000")) << e.what();
      EXPECT_TRUE(contains(e.what(), "declare them outward")) << e.what();
    }
  }
  // A file with inward normals read as outward.
  PointCloud inward = cloud;
  for (auto& n : inward.normals) n = {-n[0], -n[1], -n[2]};
  try {
    cloud_contact_points<double>(inward, CloudOptions{.neighbours = 8, .given = CloudNormals::outward}, nullptr);
    ADD_FAILURE() << "inward normals taken as outward were accepted";
  } catch (const GeometryError& e) {
    EXPECT_TRUE(contains(e.what(), "declare them inward")) << e.what();
  }
  std::vector<std::string> notes;
  const auto s = cloud_contact_points<double>(inward, inward_options(8), &notes);
  EXPECT_EQ(s.normals, inward.normals);
  EXPECT_EQ(notes.size(), 1u);
}

TEST(CloudContactPoints, SomeNormalsAwayFromTheCentroidAreNoted) {
  PointCloud cloud = read_point_cloud(data_file("sphere_cloud.xyz"));
  for (std::size_t i = 0; i < 1000; i += 10) cloud.normals[i] = {-cloud.normals[i][0], -cloud.normals[i][1], -cloud.normals[i][2]};
  std::vector<std::string> notes;
  cloud_contact_points<Exact>(cloud, CloudOptions{}, &notes);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_TRUE(contains(notes[1], "100 of 2000")) << notes[1];
  // Exactly half away is still accepted; one more is not.
  for (std::size_t i = 0; i < 1000; ++i)
    if (i % 10 != 0) cloud.normals[i] = {-cloud.normals[i][0], -cloud.normals[i][1], -cloud.normals[i][2]};
  notes.clear();
  EXPECT_NO_THROW(cloud_contact_points<double>(cloud, CloudOptions{}, &notes));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_TRUE(contains(notes[1], "1000 of 2000")) << notes[1];
  cloud.normals[1500] = {-cloud.normals[1500][0], -cloud.normals[1500][1], -cloud.normals[1500][2]};
  EXPECT_THROW(cloud_contact_points<double>(cloud, CloudOptions{}, &notes), GeometryError);
}

TEST(CloudContactPoints, OrientationDecidedExactlyNearTangent) {
  // Centroid (1/5, 3/5, 0). Points 0-3 face it; point 4 = (1, 3, 0) has c - p4 = -(4/5) p4, and
  // its normal is exactly tangent, then one ulp towards, then one ulp away: n . (c - p4) is 0,
  // then about +-1e-15. Plain double evaluation gets all three wrong (-4.4e-16, 0, ...): only the
  // exact fallback decides them.
  PointCloud c;
  c.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {1, 3, 0}};
  c.normals = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {3, -1, 0}};
  EXPECT_EQ(cloud_centroid(c), (Vec3<Exact>{Exact(1, 5), Exact(3, 5), 0}));
  for (const bool exact : {true, false}) {
    auto run = [&](std::vector<std::string>& notes) {
      notes.clear();
      if (exact)
        cloud_contact_points<Exact>(c, inward_options(1), &notes);
      else
        cloud_contact_points<double>(c, inward_options(1), &notes);
    };
    std::vector<std::string> notes;
    c.normals[4] = {3, -1, 0};  // tangent: not "away"
    run(notes);
    EXPECT_EQ(notes.size(), 1u) << "a tangent normal is not 'away'";
    c.normals[4] = {3, std::nextafter(-1.0, -2.0), 0};  // n . (c - p4) = +(12/5) 2^-52: towards
    run(notes);
    EXPECT_EQ(notes.size(), 1u) << "towards by one ulp";
    c.normals[4] = {3, std::nextafter(-1.0, 0.0), 0};  // -(6/5) 2^-52: away
    run(notes);
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_TRUE(contains(notes[1], "1 of 5")) << notes[1];
  }
}

TEST(CloudCentroid, ExactMean) {
  PointCloud c;
  c.points = {{0.1, 0.2, 0.3}, {-0.1, -0.2, -0.3}, {1e300, -5e-324, 7}, {-1e300, 5e-324, -7}};
  c.normals.assign(4, {1, 0, 0});
  EXPECT_EQ(cloud_centroid(c), (Vec3<Exact>{0, 0, 0}));
  c.points = {{0.1, 0, 1}, {0.2, 0, 1}, {0.4, 0, 2}};
  c.normals.assign(3, {1, 0, 0});
  const Vec3<Exact> m = cloud_centroid(c);
  EXPECT_EQ(m[0], (exact_from_double(0.1) + exact_from_double(0.2) + exact_from_double(0.4)) / 3);
  EXPECT_EQ(m[1], 0);
  EXPECT_EQ(m[2], Exact(4, 3));
  EXPECT_NE(m[0], Exact(7, 30)) << "the mean of the doubles, not of the decimals";
  PointCloud one;
  one.points = {{0.1, -2, 5e-324}};
  one.normals = {{1, 0, 0}};
  EXPECT_EQ(cloud_centroid(one), exact3(one.points[0]));
  EXPECT_THROW(cloud_centroid(PointCloud{}), GeometryError);
  one.points[0][1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(cloud_centroid(one), InputError);
}

// ---------------------------------------------------------------------------------------------
// Writers (mesh_io.hpp)

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(CloudFiles, WritePointsPly) {
  const PointCloud ref = reference_cloud();
  const std::vector<std::array<unsigned char, 3>> colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {1, 2, 3}};
  const std::string p = path("pts.ply");
  write_points_ply(p, ref.points, colors);
  const std::string text = slurp(p);
  EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\n", 0), 0u) << text;
  EXPECT_TRUE(contains(text, "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                             "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"))
      << text;
  EXPECT_FALSE(contains(text, "element face"));
  // Values read back exactly (17 significant digits), colours as given.
  std::istringstream in(text.substr(text.find("end_header\n") + 11));
  for (std::size_t i = 0; i < ref.size(); ++i) {
    std::string x, y, z;
    int r, g, b;
    ASSERT_TRUE(in >> x >> y >> z >> r >> g >> b);
    EXPECT_EQ((Vec3<double>{std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr),
                            std::strtod(z.c_str(), nullptr)}),
              ref.points[i]);
    EXPECT_EQ((std::array<int, 3>{r, g, b}), (std::array<int, 3>{colors[i][0], colors[i][1], colors[i][2]}));
  }
  std::string rest;
  EXPECT_FALSE(in >> rest);
  // It is a PLY without normals: not a cloud certgrasp reads.
  expect_error(p, 4, "no normals");
  // Without colours.
  write_points_ply(p, ref.points, {});
  EXPECT_FALSE(contains(slurp(p), "red"));
  EXPECT_TRUE(contains(slurp(p), "element vertex 4\n"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "pts.ply");
  }
  EXPECT_EQ(entries, 1) << "no temporary file left";
  EXPECT_THROW(write_points_ply(dir_.string() + "/no/such/dir/p.ply", ref.points, colors), FileError);
  std::vector<std::array<unsigned char, 3>> wrong(3);
  try {
    write_points_ply(p, ref.points, wrong);
    ADD_FAILURE() << "3 colours for 4 points were written";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "point colours");
    EXPECT_EQ(e.value(), "3 colours");
    EXPECT_TRUE(contains(e.what(), "one colour per point is needed: there are 4 points")) << e.what();
  }
  write_points_ply(p, {}, {});
  EXPECT_TRUE(contains(slurp(p), "element vertex 0\n"));
}

TEST_F(CloudFiles, WritePlyWithVertexColours) {
  const Mesh m = read_mesh(data_file("tetra.off"));
  std::vector<std::array<unsigned char, 3>> vc = {{10, 20, 30}, {40, 50, 60}, {70, 80, 90}, {255, 255, 255}};
  std::vector<std::array<unsigned char, 3>> fc = {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}};
  const std::string p = path("m.ply");
  write_ply(p, m, nullptr, &vc);
  std::string text = slurp(p);
  EXPECT_TRUE(contains(text, "property double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                             "element face 4\nproperty list uchar int vertex_indices\nend_header\n"))
      << text;
  EXPECT_TRUE(contains(text, "\n1 0 0 40 50 60\n")) << text;
  EXPECT_TRUE(contains(text, "\n3 0 2 1\n")) << text;
  Mesh back = read_mesh(p);
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.faces, m.faces);
  // Both kinds of colour.
  write_ply(p, m, &fc, &vc);
  text = slurp(p);
  EXPECT_TRUE(contains(text, "\n3 0 2 1 1 1 1\n")) << text;
  EXPECT_TRUE(contains(text, "\n0 0 1 255 255 255\n")) << text;
  back = read_mesh(p);
  EXPECT_EQ(back.vertices, m.vertices);
  EXPECT_EQ(back.faces, m.faces);
  // The old signature still works and writes no colour.
  write_ply(p, m);
  EXPECT_FALSE(contains(slurp(p), "red"));
  std::vector<std::array<unsigned char, 3>> wrong(3);
  EXPECT_THROW(write_ply(p, m, nullptr, &wrong), InputError);  // a user error (was InternalError)
  EXPECT_THROW(write_ply(p, m, &wrong, &vc), InputError);
}

}  // namespace
}  // namespace certgrasp
