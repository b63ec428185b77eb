// Tests of the output rules of the certgrasp commands (include/certgrasp/io/output_path.hpp,
// docs/robustness.md section "Output files"), run as a user would: an output that is an input or
// another output, or that cannot be created, ends the run with exit code 2 before any work and
// leaves every file as it was; an output that is a symbolic link, a device or a FIFO is written
// through, never replaced. All files live in a scratch directory; /dev/null and /dev/full are
// only written to, and checked to still be character devices after.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "support/cli_runner.hpp"
#include "support/fifo_reader.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;
using test_support::run_cli;
using test_support::shell_quote;
using test_support::slurp;

const std::string kData = std::string(CERTGRASP_SOURCE_DIR) + "/data/";
const std::string kBoxStart = "2140,2212,2408,2646";

bool is_char_device(const char* path) {
  struct stat st {};
  return ::lstat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

class OutputFilesCli : public test_support::TempDirTest {
protected:
  /// A copy of data/NAME in the scratch directory, as `as`.
  std::string copy(const std::string& name, const std::string& as) {
    fs::copy_file(kData + name, path(as));
    return path(as);
  }
  /// Runs certgrasp ARGS in the scratch directory; the exit code, stderr kept in err_.
  int cli(const std::string& args) {
    const test_support::CliRun r = run_cli(args, dir_.string());
    err_ = r.err;
    return r.code;
  }
  std::string quality_dump(const std::string& dump) {
    return "quality --wrenches " + shell_quote(kData + "cross_polytope.txt") + " --dump-wrenches " + shell_quote(dump);
  }
  std::string icr_box(const std::string& outputs) {
    return "icr --mesh " + shell_quote(kData + "box.off") + " --contacts " + kBoxStart +
           " --mu 1/2 --edges 4 --alpha 1/2 --quiet " + outputs;
  }
  /// Expects exit code 2 with a one-line message naming `a` and `b`.
  void expect_refused(int code, const std::string& a, const std::string& b, const std::string& what) {
    EXPECT_EQ(code, 2) << err_;
    EXPECT_EQ(err_.rfind("certgrasp: error: ", 0), 0u) << err_;
    EXPECT_NE(err_.find(a), std::string::npos) << err_;
    EXPECT_NE(err_.find(b), std::string::npos) << err_;
    EXPECT_NE(err_.find(what), std::string::npos) << err_;
  }
  std::string err_;
};

TEST_F(OutputFilesCli, IcrOutThatIsTheMeshIsRefused) {
  const std::string mesh = copy("box.off", "same.off");
  const std::string before = slurp(mesh);
  expect_refused(cli("icr --mesh same.off --contacts " + kBoxStart + " --mu 1/2 --alpha 1/2 --out same.off"),
                 "same.off", "same file as the input", "same.off (writing");
  expect_refused(cli("icr --mesh same.off --contacts " + kBoxStart + " --mu 1/2 --alpha 1/2 --out r.json --ply ./same.off"),
                 "./same.off", "same file as the input same.off", "input");
  EXPECT_EQ(slurp(mesh), before);
  EXPECT_FALSE(fs::exists(path("r.json")));
}

TEST_F(OutputFilesCli, IcrOutAndPlyThatAreOneFileAreRefused) {
  copy("box.off", "box.off");
  expect_refused(cli("icr --mesh box.off --contacts " + kBoxStart + " --mu 1/2 --alpha 1/2 --out x --ply ./x"),
                 "./x", "same file as the output x", "overwrite");
  EXPECT_FALSE(fs::exists(path("x")));
}

TEST_F(OutputFilesCli, QualityDumpThatIsTheWrenchFileIsRefused) {
  const std::string cp = copy("cross_polytope.txt", "cp.txt");
  const std::string before = slurp(cp);
  expect_refused(cli("quality --wrenches cp.txt --dump-wrenches cp.txt"), "cp.txt", "same file as the input cp.txt",
                 "destroy");
  EXPECT_EQ(slurp(cp), before);
}

TEST_F(OutputFilesCli, RenderPngThatIsTheResultIsRefused) {
  const std::string r = write("r.json", "{\"command\": \"icr\"}\n");
  expect_refused(cli("render r.json --png r.json"), "r.json", "same file as the input r.json", "destroy");
  EXPECT_EQ(slurp(r), "{\"command\": \"icr\"}\n");
}

// The output locations are checked first: with a mesh that does not exist, the message is about
// the output (the mesh was not even read); with a real mesh and --contacts auto, the run ends at
// once instead of after the search. A bad --ply does not cost the valid --out its run either:
// nothing is written.
TEST_F(OutputFilesCli, OutputLocationsAreCheckedBeforeAnyWork) {
  expect_refused(cli("icr --mesh missing.off --contacts auto --mu 1/2 --alpha 1/2 --out /nonexistent/r.json"),
                 "/nonexistent/r.json", "does not exist", "output directory");
  expect_refused(cli("icr --mesh " + shell_quote(kData + "box.off") +
                     " --contacts auto --mu 1/2 --alpha 1/2 --out /nonexistent/r.json"),
                 "/nonexistent/r.json", "does not exist", "output directory");
  expect_refused(cli("icr --mesh missing.off --contacts " + kBoxStart +
                     " --mu 1/2 --alpha 1/2 --out good.json --ply /nonexistent/p.ply"),
                 "/nonexistent/p.ply", "does not exist", "output directory");
  EXPECT_FALSE(fs::exists(path("good.json")));
  expect_refused(cli("quality --wrenches missing.txt --dump-wrenches /proc/certgrasp-test-w.txt"),
                 "/proc/certgrasp-test-w.txt", "no file can be created", "/proc");
  fs::create_directory(dir_ / "d");
  expect_refused(cli("quality --wrenches missing.txt --dump-wrenches d"), "d", "is a directory", "not a file");
  expect_refused(cli("render missing.json --png d"), "d", "is a directory", "not a file");
  EXPECT_TRUE(fs::is_directory(dir_ / "d"));
}

// --out through a symbolic link: the link stays, its target gets the result (the same bytes
// as a run writing the file directly).
TEST_F(OutputFilesCli, SymlinkOutputIsWrittenThrough) {
  fs::create_directory(dir_ / "results");
  fs::create_symlink("results/r.json", dir_ / "latest.json");  // dangling until the run
  ASSERT_EQ(cli(quality_dump("latest.json")), 0) << err_;
  ASSERT_EQ(cli(quality_dump("plain.txt")), 0) << err_;
  EXPECT_TRUE(fs::is_symlink(dir_ / "latest.json"));
  EXPECT_EQ(slurp(path("results/r.json")), slurp(path("plain.txt")));
  ASSERT_EQ(cli(quality_dump("latest.json")), 0) << err_;  // the target exists now: replaced
  EXPECT_TRUE(fs::is_symlink(dir_ / "latest.json"));
  EXPECT_EQ(slurp(path("results/r.json")), slurp(path("plain.txt")));
  EXPECT_EQ(fs::directory_iterator(dir_ / "results")->path().filename(), "r.json");
}

TEST_F(OutputFilesCli, DeviceOutputsAreWrittenNotReplaced) {
  ASSERT_EQ(cli(quality_dump("/dev/null")), 0) << err_;
  EXPECT_TRUE(is_char_device("/dev/null"));
  ASSERT_EQ(cli(icr_box("--out /dev/null --ply /dev/null")), 0) << err_;  // one device twice is fine
  EXPECT_TRUE(is_char_device("/dev/null"));
  if (is_char_device("/dev/full")) {
    EXPECT_EQ(cli(quality_dump("/dev/full")), 2) << err_;
    EXPECT_NE(err_.find("write failed"), std::string::npos) << err_;
    EXPECT_TRUE(is_char_device("/dev/full"));
  }
}

TEST_F(OutputFilesCli, FifoOutputIsWrittenThroughThePipe) {
  ASSERT_EQ(::mkfifo(path("pipe").c_str(), 0600), 0);
  test_support::FifoReader reader(path("pipe"));
  const int code = cli(quality_dump("pipe"));
  const std::string received = reader.finish();
  ASSERT_EQ(code, 0) << err_;
  ASSERT_EQ(cli(quality_dump("plain.txt")), 0) << err_;
  EXPECT_EQ(received, slurp(path("plain.txt")));
  struct stat st {};
  ASSERT_EQ(::lstat(path("pipe").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

}  // namespace
}  // namespace certgrasp
