// Input size limits (include/certgrasp/io/input_limits.hpp): absurd inputs get
// a clear one-line error (FileError in the library, CLI exit 2) before the memory is allocated,
// never an out-of-memory. Every file here is small or sparse: the counts are announced, not
// written, except where the format has no counts (OBJ, a wrench file), which are written just
// beyond the limit.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/mesh/point_cloud.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

using test_support::shell_quote;

class InputLimits : public test_support::TempDirTest {
protected:
  /// Runs the CLI; returns the exit code, stderr in `err`.
  int cli(const std::string& args, std::string& err) const {
    const test_support::CliRun r = test_support::run_cli(args);
    err = r.err;
    return r.code;
  }
  /// A FileError whose message contains `part`, from the library and exit 2 + one line from the CLI.
  void expect_refused_mesh(const std::string& file, const std::string& part) const {
    try {
      read_mesh(file);
      ADD_FAILURE() << "accepted " << file;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    std::string err;
    EXPECT_EQ(cli("quality --mesh " + shell_quote(file) + " --contacts 0 --mu 1/2", err), 2) << err;
    EXPECT_EQ(err.rfind("certgrasp: error: ", 0), 0u) << err;
    EXPECT_NE(err.find(part), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
};

TEST_F(InputLimits, AnnouncedMeshCountsBeyondTheLimit) {
  const std::string tet = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string many = std::to_string(limits::kMaxMeshFaces + 1);
  expect_refused_mesh(write("faces.off", "OFF\n4 " + many + " 0\n" + tet), "the limit is");
  expect_refused_mesh(write("vertices.off", "OFF\n" + std::to_string(limits::kMaxMeshVertices + 1) + " 4 0\n" + tet),
                      "the limit is");
  // PLY: a count larger than the file is refused as such; a 3 MB comment makes the file large
  // enough for the count, so the limit is what refuses it.
  const std::string pad = "comment " + std::string(3'000'000, 'x') + "\n";
  expect_refused_mesh(write("faces.ply", "ply\nformat ascii 1.0\n" + pad + "element vertex 4\nproperty double x\nproperty double y\n"
                                         "property double z\nelement face " + many +
                                         "\nproperty list uchar int vertex_indices\nend_header\n" + tet),
                      "the limit is");
  // Binary STL: the facet count in the header.
  std::string stl(80, ' ');
  const std::uint32_t n = static_cast<std::uint32_t>(limits::kMaxMeshFaces + 1);
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(100, '\0');
  expect_refused_mesh(write("facets.stl", stl), "the limit is");
}

TEST_F(InputLimits, CountedObjVerticesBeyondTheLimit) {
  std::string obj;
  obj.reserve(8 * (limits::kMaxMeshVertices + 1) + 64);
  for (std::size_t i = 0; i <= limits::kMaxMeshVertices; ++i) obj += "v 0 0 0\n";
  obj += "f 1 2 3\n";
  expect_refused_mesh(write("many.obj", obj), "the limit is");
}

TEST_F(InputLimits, FilesBeyondTheSizeLimit) {
  // Sparse files one byte above the limit: no disk space is used.
  for (const char* name : {"big.off", "big.xyz", "big.txt"}) {
    SCOPED_TRACE(name);
    const std::string p = (dir_ / name).string();
    { std::ofstream(p) << "OFF\n"; }
    fs::resize_file(p, limits::kMaxFileBytes + 1);
    const std::string part = "more than the limit";
    try {
      if (std::string(name) == "big.off") read_mesh(p);
      else if (std::string(name) == "big.xyz") read_point_cloud(p);
      else read_wrench_file(p);
      ADD_FAILURE() << "accepted";
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
  std::string err;
  EXPECT_EQ(cli("quality --mesh " + shell_quote((dir_ / "big.off").string()) + " --contacts 0 --mu 1/2", err), 2) << err;
  EXPECT_NE(err.find("more than the limit"), std::string::npos) << err;
  EXPECT_EQ(cli("quality --wrenches " + shell_quote((dir_ / "big.txt").string()), err), 2) << err;
  EXPECT_NE(err.find("more than the limit"), std::string::npos) << err;
}

TEST_F(InputLimits, CloudCountBeyondTheLimit) {
  const std::string pad = "comment " + std::string(3'000'000, 'x') + "\n";
  const std::string p = write("many.ply", "ply\nformat ascii 1.0\n" + pad + "element vertex " +
                                              std::to_string(limits::kMaxCloudPoints + 1) +
                                              "\nproperty float x\nproperty float y\nproperty float z\n"
                                              "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
                                              "0 0 0 0 0 1\n");
  try {
    read_point_cloud(p);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("the limit is"), std::string::npos) << e.what();
  }
}

TEST_F(InputLimits, WrenchFileBeyondTheLimit) {
  std::string text;
  for (std::size_t i = 0; i <= limits::kMaxWrenches; ++i) text += "1 0 0 0 0 0\n";
  const std::string p = write("many.txt", text);
  try {
    read_wrench_file(p);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("wrenches"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), static_cast<int>(limits::kMaxWrenches + 1));
  }
  // Exactly at the limit is accepted.
  text.resize(text.size() - 12);
  EXPECT_EQ(read_wrench_file(write("limit.txt", text)).size(), limits::kMaxWrenches);
}

TEST_F(InputLimits, TooManyPrimitivesPerContact) {
  const std::string mesh = std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off";
  std::string err;
  // (2K - 1) J + 2 = 1023 * 4096 + 2 primitives: refused at once (was minutes and gigabytes).
  EXPECT_EQ(cli("quality --mesh " + shell_quote(mesh) + " --contacts 8,10,0,2,4,6 --model sfe --mu 1/2 "
                "--mu-torsion 1/5 --J 4096 --K 512",
                err),
            2)
      << err;
  EXPECT_NE(err.find("exceed the limit of 4096"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // Beyond the per-option bounds: exit 2 as well.
  EXPECT_EQ(cli("quality --mesh " + shell_quote(mesh) + " --contacts 8,10,0,2,4,6 --mu 1/2 --edges 100000", err), 2)
      << err;
  // Within the limit: (2*2 - 1) * 8 + 2 = 26 primitives per contact.
  EXPECT_EQ(cli("quality --mesh " + shell_quote(mesh) + " --contacts 8,10,0,2,4,6 --model sfe --mu 1/2 "
                "--mu-torsion 1/5 --J 8 --K 2",
                err),
            0)
      << err;
}

}  // namespace
}  // namespace certgrasp
