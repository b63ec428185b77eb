// Input limits (include/certgrasp/io/input_limits.hpp): absurd inputs get a clear one-line error
// naming the limit (FileError or InputError in the library, CLI exit 2) while reading, before
// the memory or the time is spent, never an out-of-memory or an hour of silent work. Every file
// here is small or sparse: the counts are announced, not written, except where the format has no
// counts (OBJ, a wrench file), which are written just beyond the limit; endless inputs are
// symlinks to /dev/zero; limits are lowered (InputLimits fields or CERTGRASP_MAX_* variables)
// where a default-sized input would be slow to write.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/mesh/point_cloud.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp::limits_test {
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
  const std::string many = std::to_string(certgrasp::InputLimits{}.mesh_faces + 1);
  expect_refused_mesh(write("faces.off", "OFF\n4 " + many + " 0\n" + tet), "the limit mesh_");
  expect_refused_mesh(write("vertices.off", "OFF\n" + std::to_string(certgrasp::InputLimits{}.mesh_vertices + 1) + " 4 0\n" + tet),
                      "the limit mesh_");
  // PLY: a count larger than the file is refused as such; 3 MB of comments make the file large
  // enough for the count, so the limit is what refuses it.
  std::string pad;
  for (int i = 0; i < 3000; ++i) pad += "comment " + std::string(1000, 'x') + "\n";
  expect_refused_mesh(write("faces.ply", "ply\nformat ascii 1.0\n" + pad + "element vertex 4\nproperty double x\nproperty double y\n"
                                         "property double z\nelement face " + many +
                                         "\nproperty list uchar int vertex_indices\nend_header\n" + tet),
                      "the limit mesh_");
  // Binary STL: the facet count in the header.
  std::string stl(80, ' ');
  const std::uint32_t n = static_cast<std::uint32_t>(certgrasp::InputLimits{}.mesh_faces + 1);
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(100, '\0');
  expect_refused_mesh(write("facets.stl", stl), "the limit mesh_");
}

TEST_F(InputLimits, CountedObjVerticesBeyondTheLimit) {
  std::string obj;
  obj.reserve(8 * (certgrasp::InputLimits{}.mesh_vertices + 1) + 64);
  for (std::size_t i = 0; i <= certgrasp::InputLimits{}.mesh_vertices; ++i) obj += "v 0 0 0\n";
  obj += "f 1 2 3\n";
  expect_refused_mesh(write("many.obj", obj), "the limit mesh_");
}

TEST_F(InputLimits, FilesBeyondTheSizeLimit) {
  // Sparse files one byte above the limit: no disk space is used.
  for (const char* name : {"big.off", "big.xyz", "big.txt"}) {
    SCOPED_TRACE(name);
    const std::string p = (dir_ / name).string();
    { std::ofstream(p) << "OFF\n"; }
    fs::resize_file(p, certgrasp::InputLimits{}.file_bytes + 1);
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
  std::string pad;
  for (int i = 0; i < 3000; ++i) pad += "comment " + std::string(1000, 'x') + "\n";
  const std::string p = write("many.ply", "ply\nformat ascii 1.0\n" + pad + "element vertex " +
                                              std::to_string(certgrasp::InputLimits{}.cloud_points + 1) +
                                              "\nproperty float x\nproperty float y\nproperty float z\n"
                                              "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
                                              "0 0 0 0 0 1\n");
  try {
    read_point_cloud(p);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("the limit cloud_points"), std::string::npos) << e.what();
  }
}

TEST_F(InputLimits, WrenchFileBeyondTheLimit) {
  std::string text;
  for (std::size_t i = 0; i <= certgrasp::InputLimits{}.wrenches; ++i) text += "1 0 0 0 0 0\n";
  const std::string p = write("many.txt", text);
  try {
    read_wrench_file(p);
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("wrenches"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), static_cast<int>(certgrasp::InputLimits{}.wrenches + 1));
  }
  // Exactly at the limit is accepted.
  text.resize(text.size() - 12);
  EXPECT_EQ(read_wrench_file(write("limit.txt", text)).size(), certgrasp::InputLimits{}.wrenches);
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
  EXPECT_NE(err.find("the limit primitives_per_contact = 4096 (set CERTGRASP_MAX_PRIMITIVES_PER_CONTACT"),
            std::string::npos)
      << err;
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

// ------------------------------------------------------------------ checked while reading

/// The FileError of `f`, or a test failure.
template <class F>
FileError file_error(F&& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception: " << e.what();
    return FileError("?", -1, "wrong type");
  }
  ADD_FAILURE() << "accepted";
  return FileError("?", -1, "accepted");
}

/// Sets an environment variable for the life of the object (the CLI runs inherit it).
class ScopedEnv {
public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
  const char* name_;
};

TEST_F(InputLimits, EndlessDeviceIsRefusedAtOnce) {
  // A wrench file, a mesh and a cloud that are /dev/zero: refused in their first line (a NUL in
  // a text format or a text header), never read on (this took gigabytes). STL (binary from its
  // first byte) reads on to stream_bytes, lowered here to 4 MiB; the default is the same path.
  const std::string txt = path("zero.txt"), off = path("zero.off"), xyz = path("zero.xyz"), stl = path("zero.stl");
  for (const auto& p : {txt, off, xyz, stl}) fs::create_symlink("/dev/zero", p);
  FileError e = file_error([&] { read_wrench_file(txt); });
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(std::string(e.what()).find("a NUL byte (\\0) at column 1"), std::string::npos) << e.what();
  e = file_error([&] { read_mesh(off); });
  EXPECT_NE(std::string(e.what()).find("NUL byte"), std::string::npos) << e.what();
  e = file_error([&] { read_point_cloud(xyz); });
  EXPECT_NE(std::string(e.what()).find("NUL byte"), std::string::npos) << e.what();
  e = file_error([&] { read_mesh(stl, certgrasp::InputLimits{.stream_bytes = 4u << 20}); });
  EXPECT_NE(std::string(e.what()).find("more bytes than the limit stream_bytes = 4194304"), std::string::npos)
      << e.what();
  // The same from a stream (std::cin in the CLI, a pipe).
  std::ifstream in("/dev/zero", std::ios::binary);
  e = file_error([&] { read_mesh(in, MeshFormat::stl, "<stdin>", certgrasp::InputLimits{.stream_bytes = 4u << 20}); });
  EXPECT_NE(std::string(e.what()).find("stream_bytes"), std::string::npos) << e.what();
  e = file_error([&] { read_mesh(in, MeshFormat::ply, "<stdin>"); });
  EXPECT_NE(std::string(e.what()).find("NUL byte"), std::string::npos) << e.what();
  std::string err;
  EXPECT_EQ(cli("quality --wrenches " + shell_quote(txt), err), 2) << err;
  EXPECT_NE(err.find("zero.txt:1: a NUL byte"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  {
    const ScopedEnv small("CERTGRASP_MAX_STREAM_BYTES", "4194304");
    EXPECT_EQ(cli("quality --mesh " + shell_quote(stl) + " --contacts 0 --mu 1/2", err), 2) << err;
    EXPECT_NE(err.find("set CERTGRASP_MAX_STREAM_BYTES to raise it"), std::string::npos) << err;
  }
}

TEST_F(InputLimits, RandomBytesStlIsRefused) {
  std::mt19937_64 rng(7);
  std::string bytes(1 << 20, '\0');
  for (char& c : bytes) c = static_cast<char>(rng());
  const FileError e = file_error([&] { read_mesh(write("random.stl", bytes)); });
  EXPECT_EQ(e.path(), path("random.stl"));
}

TEST_F(InputLimits, LongLinesAreRefusedWhileReading) {
  const std::size_t max = certgrasp::InputLimits{}.line_bytes;
  // One line of 10 MB (was 295 MB of memory): refused at the limit, naming it.
  const std::string line(10'000'000, '1');
  FileError e = file_error([&] { read_wrench_file(write("long.txt", "1 0 0 0 0 0\n" + line + "\n")); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("the line has more bytes than the limit line_bytes = " + std::to_string(max)),
            std::string::npos)
      << e.what();
  e = file_error([&] { read_mesh(write("long.off", "OFF\n# " + line + "\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("line_bytes"), std::string::npos) << e.what();
  e = file_error([&] { read_point_cloud(write("long.xyz", "0 0 0 0 0 1 " + line + "\n")); });
  EXPECT_EQ(e.line(), 1);
  // A line of exactly the limit is read (and then refused for its content only).
  std::istringstream at(std::string(max - 11, ' ') + "1 0 0 0 0 0\n");
  EXPECT_EQ(parse_wrenches(at, "at.txt").size(), 1u);
  // Lowered by the environment.
  const ScopedEnv small("CERTGRASP_MAX_LINE_BYTES", "8");
  e = file_error([&] { read_wrench_file(write("nine.txt", "1 0 0 0 0 0\n")); });
  EXPECT_NE(std::string(e.what()).find("line_bytes = 8 (set CERTGRASP_MAX_LINE_BYTES to raise it)"),
            std::string::npos)
      << e.what();
}

TEST_F(InputLimits, NumberDigitsAndExponents) {
  const std::size_t digits = certgrasp::InputLimits{}.number_digits;
  // A 1,000,000-digit integer (ran past 60 s): refused at once, the message cut short.
  const std::string million = "1" + std::string(999'999, '0');
  const auto t0 = std::chrono::steady_clock::now();
  FileError e = file_error([&] { read_wrench_file(write("million.txt", million + " 0 0 0 0 0\n")); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(e.line(), 1);
  EXPECT_NE(std::string(e.what()).find("1000000 digits, more than the limit number_digits = " + std::to_string(digits) +
                                       " (set CERTGRASP_MAX_NUMBER_DIGITS to raise it)"),
            std::string::npos)
      << e.what();
  EXPECT_LT(std::string(e.what()).size(), 400u);
  // At the limit: exact; one digit more: refused, in p, q, a decimal or its power of ten.
  const std::string at(digits, '7');
  const std::string ten_at = "1" + std::string(digits - 1, '0');  // 10^(digits - 1): `digits` digits
  const mpz_class value(at, 10), power(ten_at, 10);
  EXPECT_EQ(parse_rational(at), Exact(value));
  EXPECT_EQ(parse_rational("-" + at + "/" + at), Exact(-1));
  EXPECT_EQ(parse_rational("1e" + std::to_string(digits - 1)), Exact(power));
  Exact quarter_power(mpz_class(25), power);
  quarter_power.canonicalize();
  EXPECT_EQ(parse_rational("2.5e-" + std::to_string(digits - 2)), quarter_power);
  EXPECT_EQ(parse_rational("0." + std::string(digits - 2, '0') + "1"), Exact(mpz_class(1), power));
  for (const std::string& bad : {at + "7", at + ".5", "1/" + at + "7", at + "7/3", "1e" + std::to_string(digits),
                                 "1e-" + std::to_string(digits), "0." + std::string(digits - 1, '0') + "1",
                                 at + "e1", std::string("1e1000000"), std::string("1e99999999999999999999999")}) {
    try {
      parse_rational(bad, "mu");
      ADD_FAILURE() << bad.size();
    } catch (const InputError& x) {
      EXPECT_NE(std::string(x.what()).find("digits, more than the limit number_digits"), std::string::npos) << x.what();
    }
  }
  // Every value read within the limit is written back within it (the largest: 10^(digits-1)).
  EXPECT_EQ(parse_rational(to_string(parse_rational("-1e-" + std::to_string(digits - 1)))),
            Exact(mpz_class(-1), power));
  // Raised by a value or the environment.
  EXPECT_EQ(parse_rational("1e5000", "x", certgrasp::InputLimits{.number_digits = 5001}),
            Exact(mpz_class("1" + std::string(5000, '0'))));
  const ScopedEnv more("CERTGRASP_MAX_NUMBER_DIGITS", std::to_string(digits + 1));
  EXPECT_EQ(parse_rational(at + "7"), Exact(mpz_class(at + "7", 10)));
}

TEST_F(InputLimits, BadEnvironmentValueIsAClearError) {
  for (const char* bad : {"", "0", "-5", "12abc", "1e6", "99999999999999999999"}) {
    const ScopedEnv v("CERTGRASP_MAX_WRENCHES", bad);
    try {
      certgrasp::InputLimits::from_environment();
      ADD_FAILURE() << "'" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "CERTGRASP_MAX_WRENCHES");
      EXPECT_NE(std::string(e.what()).find("positive decimal integer"), std::string::npos) << e.what();
    }
  }
  const ScopedEnv v("CERTGRASP_MAX_WRENCHES", "3");
  EXPECT_EQ(certgrasp::InputLimits::from_environment().wrenches, 3u);
  const FileError e = file_error([&] { read_wrench_file(write("four.txt", "1 0 0 0 0 0\n2 0 0 0 0 0\n3 0 0 0 0 0\n4 0 0 0 0 0\n")); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("more wrenches than the limit wrenches = 3"), std::string::npos) << e.what();
}

TEST_F(InputLimits, ByteOrderMarkIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  const WrenchSet<Exact> w = read_wrench_file(write("bom.txt", bom + "1 2 3 4 5 6\n-1 0 0 0 0 0\n"));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w.wrenches[0][0], 1);
  const std::string tet = "4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  EXPECT_EQ(read_mesh(write("bom.off", bom + "OFF\n" + tet)).faces, read_mesh(write("plain.off", "OFF\n" + tet)).faces);
  EXPECT_EQ(read_point_cloud(write("bom.xyz", bom + "0 0 0 0 0 1\n")).points.size(), 1u);
}

TEST_F(InputLimits, NulBytesAreReportedWithLineAndColumn) {
  // The message names the byte and goes on after it (a NUL used to end the message).
  const std::string text = std::string("1 0 0 0 0 0\n1 2 3", 17) + std::string(1, '\0') + " 4 5 6\n";
  FileError e = file_error([&] { read_wrench_file(write("nul.txt", text)); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("a NUL byte (\\0) at column 6: not a text file"), std::string::npos) << e.what();
  e = file_error([&] { read_mesh(write("nul.off", std::string("OFF\n3 1 0\n0 0 0\n1 0 ") + std::string(1, '\0') + "0\n0 1 0\n3 0 1 2\n")); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("column 5"), std::string::npos) << e.what();
  e = file_error([&] { read_mesh(write("nul.obj", std::string("v 0 0 0\n", 8) + std::string(1, '\0') + "\n")); });
  EXPECT_EQ(e.line(), 2);
  // A NUL inside a number given as a value (an option, a JSON string): shown as \x00.
  try {
    parse_rational(std::string("1\0" "2", 3), "mu");
    ADD_FAILURE();
  } catch (const InputError& x) {
    EXPECT_EQ(x.value(), "1\\x002");
  }
  std::string err;
  EXPECT_EQ(cli("quality --wrenches " + shell_quote(path("nul.txt")), err), 2) << err;
  EXPECT_NE(err.find("column 6: not a text file\n"), std::string::npos) << err;
}

TEST_F(InputLimits, InconsistentWrenchColumnsNameTheLine) {
  // A 7-number row among 6-number rows was read as contact + 6 numbers.
  FileError e = file_error([&] { read_wrench_file(write("67.txt", "1 0 0 0 0 0\n0 1 0 0 0 0\n2 0 0 1 0 0 0\n")); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("7 columns, but line 1 has 6"), std::string::npos) << e.what();
  e = file_error([&] { read_wrench_file(write("76.txt", "# header\n0 1 0 0 0 0 0\n\n1 0 1 0 0 0\n")); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("6 columns, but line 2 has 7"), std::string::npos) << e.what();
}

TEST_F(InputLimits, GraspHullSizeIsRefusedAtOnce) {
  const certgrasp::InputLimits d;
  const std::string mesh = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
  std::string err;
  // --edges 4096 on four contacts (ran past 60 s at 390 MB): refused before any work.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(cli("quality --mesh " + shell_quote(mesh) + " --contacts 2140,2212,2408,2646 --mu 1/2 --edges 4096", err), 2)
      << err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  EXPECT_NE(err.find("4 contacts x 4096 primitives"), std::string::npos) << err;
  EXPECT_NE(err.find("the limit grasp_wrenches = " + std::to_string(d.grasp_wrenches) +
                     " (set CERTGRASP_MAX_GRASP_WRENCHES to raise it)"),
            std::string::npos)
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // 400 contacts x 8 edges (ran past 60 s): refused too.
  std::string many;
  for (int i = 0; i < 400; ++i) many += (i ? "," : "") + std::to_string(i * 7);
  EXPECT_EQ(cli("quality --mesh " + shell_quote(mesh) + " --contacts " + many + " --mu 1/2", err), 2) << err;
  EXPECT_NE(err.find("grasp_wrenches"), std::string::npos) << err;
  // grasp: 200 fingers x 8 edges, before the search starts.
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(cli("grasp --mesh " + shell_quote(mesh) + " --fingers 200 --mu 1/2 -q", err), 2) << err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 20.0);
  EXPECT_NE(err.find("200 contacts x 8 primitives"), std::string::npos) << err;
  // The library check itself: at the limit accepted, one primitive beyond refused.
  EXPECT_NO_THROW(check_grasp_size(4, d.grasp_wrenches / 4, d));
  EXPECT_THROW(check_grasp_size(4, d.grasp_wrenches / 4 + 1, d), InputError);
  EXPECT_THROW(check_grasp_size(1, d.primitives_per_contact + 1, d), InputError);
}

}  // namespace
}  // namespace certgrasp::limits_test
