// One named test per finding of the fuzz targets ("every crash found becomes a
// regression test"). The inputs are also kept in fuzz/corpus/regressions/<target>/, which
// FuzzSmoke.RegressionCorpus replays through the fuzz target bodies. Findings that are not fixed
// have DISABLED_ tests here stating the input, the expected and the observed behaviour.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/mesh/point_cloud.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

class FuzzRegression : public test_support::TempDirTest {
protected:
  /// Exit code of `certgrasp quality --mesh FILE --contacts 0 --mu 1/2` (128 + signal on a crash)
  /// and its stderr.
  std::pair<int, std::string> cli(const std::string& mesh) const {
    const test_support::CliRun r = test_support::run_cli({"quality", "--mesh", mesh, "--contacts", "0", "--mu", "1/2"});
    return {r.code, r.err};
  }
  /// read_mesh refuses the file with a FileError quickly (well under the seconds and gigabytes
  /// the unfixed reader took) and the CLI exits 2.
  void expect_refused_fast(const std::string& file, const std::string& part) const {
    const auto start = std::chrono::steady_clock::now();
    try {
      read_mesh(file);
      ADD_FAILURE() << file << " accepted";
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
    const auto [code, err] = cli(file);
    EXPECT_EQ(code, 2) << err;
  }
  static std::string be32(std::int32_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    return {static_cast<char>(u >> 24), static_cast<char>(u >> 16), static_cast<char>(u >> 8), static_cast<char>(u)};
  }
  template <class T>
  static std::string raw(const std::vector<T>& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

// Finding 1 (fixed in src/io/cgal_guards.cpp, check_ply_property_order): a PLY header with a `property`
// line before any `element` line crashed CGAL 5.5's PLY reader (PLY_reader::init calls
// m_elements.back() on an empty vector): SIGSEGV in read_mesh and in the CLI. Found by
// FuzzSmoke.MeshPly (an `element` keyword mangled by a mutation). Expected and now: FileError
// at line 3, CLI exit 2.
TEST_F(FuzzRegression, PlyPropertyBeforeElementIsAnErrorNotACrash) {
  const std::string file = write("p.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n");
  try {
    read_mesh(file);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("property line before any element"), std::string::npos) << e.what();
  }
  const auto [code, err] = cli(file);
  EXPECT_EQ(code, 2) << err;
  EXPECT_EQ(err.rfind("certgrasp: error: ", 0), 0u) << err;
  // Binary PLY: the header is text, the same check applies.
  const std::string bin = write("b.ply", "ply\nformat binary_little_endian 1.0\nproperty float x\nend_header\n");
  EXPECT_THROW(read_mesh(bin), FileError);
}

// Finding 2 (fixed in src/io/cgal_guards.cpp, check_ply_mesh_lists): CGAL 5.5's PLY reader resizes a
// buffer to every list length before reading the items. A 150-byte ASCII PLY whose face says
// "4000000000 0 1 2" under `property list uint int vertex_indices` took 15.6 GB and 167 s before
// "cannot parse"; the binary form the same. Expected and now: FileError at once, CLI exit 2.
TEST_F(FuzzRegression, PlyHugeListLengthIsRefusedBeforeAllocating) {
  const std::string head =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n";
  expect_refused_fast(write("a.ply", "ply\nformat ascii 1.0\n" + head + "property list uint int vertex_indices\n"
                                     "end_header\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"),
                      "list length of 4000000000");
  const std::vector<float> v = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> face = {4000000000u, 0, 1, 2};
  expect_refused_fast(write("b.ply", "ply\nformat binary_little_endian 1.0\n" + head +
                                         "property list uint int vertex_indices\nend_header\n" + raw(v) + raw(face)),
                      "list length of 4000000000");
  // CGAL drops a list whose length type is not an integer type (here float), and a property
  // of an unknown type: the element is then without properties (finding 6).
  const std::vector<float> minus_one = {-1.0f};
  const std::vector<std::int32_t> idx = {0, 1, 2};
  expect_refused_fast(write("c.ply", "ply\nformat binary_little_endian 1.0\n" + head +
                                         "property list float int vertex_indices\nend_header\n" + raw(v) +
                                         raw(minus_one) + raw(idx)),
                      "no properties");
}

// Finding 3 (fixed in src/io/cgal_guards.cpp, check_ply_cloud_lists): the same CGAL resize in
// the elements the point-cloud reader ignores. A binary cloud PLY with a face element whose
// list says 2000000000 took 7.8 GB and 66 s before "cannot parse". Expected and now: FileError
// naming the record, at once.
TEST_F(FuzzRegression, CloudPlyHugeListInAnIgnoredElement) {
  const std::vector<float> pts = {1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};
  const std::vector<std::uint32_t> face = {2000000000u, 0, 1, 2};
  const std::string file = write(
      "cloud.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
                   "property list uint int vertex_indices\nend_header\n" + raw(pts) + raw(face));
  const auto start = std::chrono::steady_clock::now();
  try {
    read_point_cloud(file);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("of length 2000000000"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

// Finding 4 (fixed in src/io/: the OFF scanner now runs before CGAL, and
// check_binary_off): CGAL 5.5 resizes each polygon to the vertex count it reads. An ASCII face
// "2000000000 0 1 2" took 15.6 GB and 64 s; a binary OFF whose face count field was mutated
// (FuzzSmoke.MeshOff) 8.3 GB and 51 s; a count 1e300 is a double-to-size_t cast (undefined).
// Expected and now: FileError at once (the line for ASCII), CLI exit 2.
TEST_F(FuzzRegression, OffHugeFaceVertexCountIsRefusedBeforeAllocating) {
  expect_refused_fast(write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n"), "2000000000 vertices");
  expect_refused_fast(write("e.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1e300 0 1 2\n"), "expected a vertex count");
  const std::vector<float> v = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // zeros: the same in both byte orders
  expect_refused_fast(write("b.off", "OFF BINARY\n" + be32(3) + be32(1) + be32(0) + raw(v) + be32(875444581) +
                                         be32(0) + be32(1) + be32(2)),
                      "875444581 vertices");
  expect_refused_fast(write("c.off", "OFF BINARY\n" + be32(2147483647) + be32(2147483647) + be32(0) + raw(v)),
                      "more than the");
  expect_refused_fast(write("d.off", "OFF BINARY\n" + be32(-5) + be32(1) + be32(0) + raw(v)), "more than the");
}

// Finding 5 (fixed in src/io/cgal_guards.cpp, off_colour_problem, in the OFF scanner): CGAL 5.5 reads a
// single colour value of a COFF record as an index into a 149-entry colour map without a lower
// bound: "0 0 0 -1" read out of bounds (UBSan: index -1 out of bounds for type 'Color [149]'),
// and the mutated file from FuzzSmoke.MeshOff ("1 0 0 -214700483649") crashed with SIGSEGV.
// Three or four values out of 0..255 (or 0..1) are an undefined cast, and a record without
// colours after one with colours is read past the end of its values. Expected and now:
// FileError at the line, CLI exit 2.
TEST_F(FuzzRegression, CoffColourValuesCgalCannotRead) {
  const std::string tail = "1 0 0 0\n0 1 0 0\n3 0 1 2\n";
  expect_refused_fast(write("a.off", "COFF\n3 1 0\n0 0 0 -1\n" + tail), "colour");
  expect_refused_fast(write("b.off", "COFF\n3 1 0\n0 0 0 -214700483649\n" + tail), "colour");
  expect_refused_fast(write("c.off", "COFF\n3 1 0\n0 0 0 300 0 0\n" + tail), "colour");
  expect_refused_fast(write("d.off", "COFF\n3 1 0\n0 0 0 255 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "colour");
  expect_refused_fast(write("e.off", "COFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2 -3\n"), "colour");
  // Valid colours still read: an index, bytes, fractions, RGBA.
  const std::string ok = write("ok.off", "COFF\n3 1 0\n0 0 0 5\n1 0 0 255 0 0\n0 1 0 0.5 0.25 1 1\n3 0 1 2 0 0 255\n");
  EXPECT_EQ(read_mesh(ok).faces.size(), 1u);
}

// Finding V1 of the valgrind soak (fixed in src/io/cgal_guards.cpp): CGAL 5.5's binary PLY reader
// does not check its reads, so in a file whose data ends before the declared records it took an
// uninitialised list length (memcheck: "conditional jump depends on uninitialised value" in
// vector::resize, up to 2^32 items for a uint length) before reporting "cannot parse". Expected
// and now: FileError naming the element and record, before CGAL reads; a whole file still reads.
TEST_F(FuzzRegression, BinaryPlyEndingInsideARecordIsRefusedBeforeCgal) {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 4\n"
                           "property list uchar int vertex_indices\nend_header\n";
  const std::vector<float> v = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<std::vector<std::int32_t>> faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string body = raw(v);
  for (const auto& f : faces) body += std::string(1, '\3') + raw(f);
  const std::string whole = write("whole.ply", head + body);
  EXPECT_EQ(read_mesh(whole).faces.size(), 4u);
  // Three of the four face records; then a record cut inside its list.
  const std::size_t record = 1 + 3 * sizeof(std::int32_t);
  expect_refused_fast(write("short.ply", head + body.substr(0, body.size() - record)),
                      "ends inside record 3 of element 'face'");
  expect_refused_fast(write("cut.ply", head + body.substr(0, body.size() - 5)), "ends inside record 3 of element 'face'");
  // The point-cloud reader: a vertex record cut in its normal.
  const std::vector<float> pts = {1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0};
  const std::string cloud = write("cloud.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
                                               "property float x\nproperty float y\nproperty float z\n"
                                               "property float nx\nproperty float ny\nproperty float nz\n"
                                               "end_header\n" + raw(pts).substr(0, 40));
  try {
    read_point_cloud(cloud);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("ends inside record 1 of element 'vertex'"), std::string::npos) << e.what();
  }
}

// Finding 6 (fixed in src/io/cgal_guards.cpp, check_ply_mesh_lists): a PLY element with a count but
// no property lines makes CGAL 5.5 loop over the count pushing default points, with or without
// end_header. The mutated seed "element vertex -1" (-1 read as 2^64 - 1, no properties follow)
// grew to 12.6 GB in 113 s (FuzzSmoke.MeshPly at CERTGRASP_FUZZ_SMOKE_SCALE=50).
// Expected and now: FileError at once.
TEST_F(FuzzRegression, PlyElementWithoutPropertiesIsRefused) {
  expect_refused_fast(write("a.ply", "ply\nformat ascii 1.0\nelement vertex -1\n-1 -1 1\n3 0 1 2\n"), "no properties");
  expect_refused_fast(write("b.ply", "ply\nformat ascii 1.0\nelement vertex 5\nend_header\n"), "no properties");
  expect_refused_fast(write("c.ply", "ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nend_header\n"),
                      "more than the file can hold");
}

// The libFuzzer run (scripts/fuzz.sh 60, fuzz_mesh_ply: oom-6ef0f5e6..., over 2 GB) found a
// header whose lines were mangled into "property floatproperty list uint8 int32
// vertex_indexlement face 1": CGAL drops the property of unknown type "floatproperty", so the
// vertex element keeps only "property list uint int vertex_indices", whose length it reads from
// the float bytes (4194304000). It went through the first version of finding 2's fix, which did
// not drop unknown types as CGAL does (now it does).
TEST_F(FuzzRegression, PlyLibFuzzerOomUnknownPropertyType) {
  const std::string oom =
      std::string(CERTGRASP_SOURCE_DIR) + "/fuzz/corpus/regressions/mesh_ply/libfuzzer-oom-unknown-property-type.ply";
  expect_refused_fast(oom, "list length of 4194304000");
}

// Finding 7 (fixed in src/io/cgal_guards.cpp, check_binary_off): CGAL 5.5 reads the int32 counts
// of a binary OFF without checking the stream, so at the end of a truncated file the count is
// an uninitialised variable that it then resizes to (code inspection of File_scanner_OFF and
// read_OFF; the truncated seed took 1.4 s in FuzzSmoke.MeshOff). Binary OFF with per-vertex
// attributes (COFF BINARY, ...) cannot be walked safely and is now refused as unsupported.
TEST_F(FuzzRegression, BinaryOffTruncatedOrWithAttributes) {
  const std::vector<float> v = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::string head = "OFF BINARY\n" + be32(3) + be32(2) + be32(0) + raw(v);
  expect_refused_fast(write("a.off", head + be32(3) + be32(0) + be32(1) + be32(2) + be32(3)), "ends after 1 of 2 faces");
  expect_refused_fast(write("b.off", "OFF BINARY\n" + be32(3)), "header is truncated");
  expect_refused_fast(write("c.off", "COFF BINARY\n" + be32(3) + be32(1) + be32(0) + raw(v) + raw(v)), "not supported");
  // A complete plain binary OFF triangle still reads.
  const std::string ok = write("ok.off", "OFF BINARY\n" + be32(3) + be32(1) + be32(0) + raw(v) + be32(3) + be32(0) +
                                             be32(1) + be32(2));
  EXPECT_EQ(read_mesh(ok).faces.size(), 1u);
}

// Finding 9 (fixed in src/io/cgal_guards.cpp, check_ply_vertex_coordinate_types; F8 of
// docs/robustness.md is the hostile-mesh STL finding): CGAL 5.5's PLY mesh reader takes the
// vertex coordinates as float or double whatever their declared type; a mutated seed declaring "property int x" crashed read_mesh with SIGSEGV (a null pointer in
// PLY_element::assign; found by a differential run of the readers over mutated corpus seeds).
// Expected and now: FileError at the property line, CLI exit 2.
TEST_F(FuzzRegression, PlyIntegerVertexCoordinateIsAnErrorNotACrash) {
  const std::string body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  for (const std::string& x : {std::string("property int x\n"), std::string("property list uchar int x\n")}) {
    const std::string file = write("int.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + x +
                                                  "property double y\nproperty double z\n" + face + body);
    try {
      read_mesh(file);
      ADD_FAILURE() << "accepted";
    } catch (const FileError& e) {
      EXPECT_EQ(e.line(), 4);
      EXPECT_NE(std::string(e.what()).find("vertex coordinates must be float or double"), std::string::npos) << e.what();
    }
    const auto [code, err] = cli(file);
    EXPECT_EQ(code, 2) << err;
  }
  // Integer properties with other names are ignored as before; float coordinates still read.
  const std::string ok = write("ok.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                         "property float z\nproperty int w\n" + face +
                                         "end_header\n0 0 0 7\n1 0 0 7\n0 1 0 7\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(ok).faces.size(), 1u);
}

}  // namespace
}  // namespace certgrasp
