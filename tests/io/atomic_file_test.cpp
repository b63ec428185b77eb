// Tests of include/certgrasp/io/atomic_file.hpp: the output is written whole or not at all;
// a throwing writer leaves the old file intact and no temporary file behind.

#include "certgrasp/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

struct WriterFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class AtomicFile : public ::testing::Test {
protected:
  void SetUp() override {
    char tmpl[] = "/tmp/certgrasp-atomic-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::vector<std::string> entries() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesNewFile) {
  const fs::path p = dir_ / "out.txt";
  write_file_atomically(p.string(), [](std::ostream& o) { o << "hello\n" << 42 << '\n'; });
  EXPECT_EQ(slurp(p), "hello\n42\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFile, ReplacesExistingFileWhole) {
  const fs::path p = dir_ / "out.txt";
  std::ofstream(p) << "old content that is longer than the new one\n";
  write_file_atomically(p.string(), [](std::ostream& o) { o << "new\n"; });
  EXPECT_EQ(slurp(p), "new\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFile, ThrowingWriterLeavesOldFileAndNoTemporary) {
  const fs::path p = dir_ / "out.txt";
  std::ofstream(p) << "precious\n";
  EXPECT_THROW(write_file_atomically(p.string(),
                                     [](std::ostream& o) {
                                       o << "half written garbage";
                                       o.flush();
                                       throw WriterFailure("boom");
                                     }),
               WriterFailure);  // the writer's own exception propagates unchanged
  EXPECT_EQ(slurp(p), "precious\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFile, ThrowingWriterCreatesNothing) {
  const fs::path p = dir_ / "never.txt";
  EXPECT_THROW(write_file_atomically(p.string(), [](std::ostream&) { throw InputError("x", "y", "z"); }),
               InputError);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, MissingDirectoryIsFileError) {
  const fs::path p = dir_ / "no" / "such" / "dir" / "out.txt";
  bool called = false;
  EXPECT_THROW(write_file_atomically(p.string(), [&](std::ostream&) { called = true; }), FileError);
  EXPECT_FALSE(called);
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(AtomicFile, LargeOutputIsComplete) {
  const fs::path p = dir_ / "big.txt";
  write_file_atomically(p.string(), [](std::ostream& o) {
    for (int i = 0; i < 200000; ++i) o << i << '\n';
  });
  std::ifstream in(p);
  int last = -1, n = 0;
  for (int v; in >> v; ++n) last = v;
  EXPECT_EQ(n, 200000);
  EXPECT_EQ(last, 199999);
  EXPECT_EQ(entries(), std::vector<std::string>{"big.txt"});
}

// Files written atomically get the mode a plain ofstream would give (0666 & ~umask), not
// mkstemp's 0600 (regression).
TEST_F(AtomicFile, NewFileGetsUmaskMode) {
  const mode_t mask = umask(0);
  umask(mask);
  const fs::path p = dir_ / "out.txt";
  write_file_atomically(p.string(), [](std::ostream& o) { o << "x\n"; });
  struct stat st {};
  ASSERT_EQ(stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask) << std::oct << (st.st_mode & 0777);
}

}  // namespace
}  // namespace certgrasp
