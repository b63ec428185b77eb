// Tests of include/certgrasp/io/atomic_file.hpp: the output is written whole or not at all;
// a throwing writer leaves the old file intact and no temporary file behind.

#include "certgrasp/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

struct WriterFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class AtomicFile : public test_support::TempDirTest {
protected:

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

// A signal in the middle of a write: the handler a program installs (the CLI's,
// src/cli/interrupt.cpp) calls remove_pending_temporary_files and ends the process. Run in a
// forked child whose writer raises the signal after writing half; the parent sees the child's
// exit code, the old file untouched and no temporary file (the target before and after).
TEST_F(AtomicFile, SignalDuringWriteLeavesNoTemporary) {
  const fs::path p = dir_ / "out.json";
  write_file_atomically(p.string(), [](std::ostream& o) { o << "old\n"; });
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    struct sigaction sa {};
    sa.sa_handler = [](int) {
      remove_pending_temporary_files();
      _exit(130);
    };
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    write_file_atomically(p.string(), [](std::ostream& o) {
      o << "{\"half\": ";
      o.flush();
      raise(SIGINT);
      o << "1}\n";
    });
    _exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

// Completed writes unregister their temporary file: a later call removes nothing (the output
// stays), and several writes in a row each register and release a slot.
TEST_F(AtomicFile, CompletedWritesAreNotPending) {
  for (int i = 0; i < 3 * kMaxPendingTemporaryFiles; ++i) {
    const fs::path p = dir_ / ("out" + std::to_string(i) + ".txt");
    write_file_atomically(p.string(), [&](std::ostream& o) { o << i << "\n"; });
  }
  remove_pending_temporary_files();
  EXPECT_EQ(entries().size(), static_cast<std::size_t>(3 * kMaxPendingTemporaryFiles));
  EXPECT_EQ(slurp(dir_ / "out7.txt"), "7\n");
}

}  // namespace
}  // namespace certgrasp
