// Tests of include/certgrasp/io/output_path.hpp and of write_file_atomically on what is not a
// plain path: an output never replaces anything but a regular file (symbolic links are written
// through, devices and FIFOs written directly, directories refused), and check_output_paths
// refuses, before any work, outputs that are an input or another output or that cannot be created.
// Every test works in a scratch directory; /dev/null and /dev/full are only written, never
// replaced (checked after each test that touches them).

#include "certgrasp/io/output_path.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "support/cli_runner.hpp"
#include "support/fifo_reader.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

namespace fs = std::filesystem;

bool is_char_device(const char* path) {
  struct stat st {};
  return ::lstat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

ino_t inode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
  return st.st_ino;
}

void write_text(const fs::path& p, const std::string& text) {
  write_file_atomically(p.string(), [&](std::ostream& o) { o << text; });
}

/// The FileError message of f(), "" when it does not throw one.
template <class F>
std::string file_error(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

std::string slurp(const fs::path& p) { return test_support::slurp(p.string()); }

class OutputPath : public test_support::TempDirTest {
protected:
  /// The names in directory d, sorted.
  std::vector<std::string> entries(const fs::path& d) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  std::vector<std::string> entries() { return entries(dir_); }
};

TEST_F(OutputPath, RegularAndMissingFilesAreWrittenAtomically) {
  const fs::path p = dir_ / "out.txt";
  const OutputTarget missing = resolve_output_path(p.string());
  EXPECT_EQ(missing.kind, OutputKind::file);
  EXPECT_FALSE(missing.exists);
  write_text(p, "one\n");
  const OutputTarget regular = resolve_output_path(p.string());
  EXPECT_EQ(regular.kind, OutputKind::file);
  EXPECT_TRUE(regular.exists);
  EXPECT_EQ(regular.target, p.string());
  write_text(p, "two\n");
  EXPECT_EQ(slurp(p), "two\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

// The link stays a link; its target (in another directory, named relatively) gets the new text
// through a rename in the target's own directory.
TEST_F(OutputPath, SymlinkIsWrittenThroughToItsTarget) {
  fs::create_directory(dir_ / "real");
  write_text(dir_ / "real" / "t.json", "old\n");
  fs::create_symlink("real/t.json", dir_ / "link1");
  fs::create_symlink("link1", dir_ / "link2");  // a chain of two
  EXPECT_EQ(resolve_output_path((dir_ / "link2").string()).target, (dir_ / "real" / "t.json").string());
  write_text(dir_ / "link2", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link1"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "link2"));
  EXPECT_EQ(slurp(dir_ / "real" / "t.json"), "new\n");
  EXPECT_EQ(entries(dir_ / "real"), std::vector<std::string>{"t.json"});
}

TEST_F(OutputPath, DanglingSymlinkCreatesItsTarget) {
  fs::create_symlink("made.txt", dir_ / "dangling");
  write_text(dir_ / "dangling", "made\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "dangling"));
  EXPECT_EQ(slurp(dir_ / "made.txt"), "made\n");
  // A dangling link into a directory that does not exist: refused, nothing created.
  fs::create_symlink("nowhere/x.txt", dir_ / "lost");
  EXPECT_THROW(write_text(dir_ / "lost", "x"), FileError);
  EXPECT_EQ(entries(), (std::vector<std::string>{"dangling", "lost", "made.txt"}));
}

TEST_F(OutputPath, SymlinkLoopIsRefused) {
  fs::create_symlink("b", dir_ / "a");
  fs::create_symlink("a", dir_ / "b");
  EXPECT_NE(file_error([&] { resolve_output_path((dir_ / "a").string()); }).find("symbolic links"), std::string::npos);
}

// /dev/null is opened and written, never renamed over: it is still the character device after.
TEST_F(OutputPath, DeviceIsWrittenDirectly) {
  const OutputTarget t = resolve_output_path("/dev/null");
  EXPECT_EQ(t.kind, OutputKind::stream);
  write_text("/dev/null", "discarded\n");
  EXPECT_TRUE(is_char_device("/dev/null"));
  // Through a symbolic link to it as well.
  fs::create_symlink("/dev/null", dir_ / "sink");
  write_text(dir_ / "sink", "discarded\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "sink"));
  EXPECT_TRUE(is_char_device("/dev/null"));
  EXPECT_NO_THROW(check_output_paths({}, {"/dev/null", (dir_ / "sink").string()}));  // a device twice: fine
  EXPECT_EQ(entries(), std::vector<std::string>{"sink"});
}

// /dev/full fails every write (ENOSPC): a FileError, and the device is left as it was.
TEST_F(OutputPath, FullDeviceFailsAsFileError) {
  if (!is_char_device("/dev/full")) GTEST_SKIP() << "no /dev/full";
  EXPECT_NE(file_error([] { write_text("/dev/full", "x\n"); }).find("write failed"), std::string::npos);
  EXPECT_TRUE(is_char_device("/dev/full"));
}

// A FIFO receives the output through the pipe and stays a FIFO.
TEST_F(OutputPath, FifoIsWrittenDirectly) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(resolve_output_path(fifo.string()).kind, OutputKind::stream);
  test_support::FifoReader reader(fifo.string());
  write_text(fifo, "through the pipe\n");
  EXPECT_EQ(reader.finish(), "through the pipe\n");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(entries(), std::vector<std::string>{"pipe"});
}

// A path through /proc (what /dev/stdout is) names an open descriptor: written through it
// (appended to a regular file it names), never renamed over.
TEST_F(OutputPath, DescriptorPathIsWrittenThroughTheDescriptor) {
  EXPECT_EQ(resolve_output_path("/dev/stdout").kind, OutputKind::stream);
  const fs::path p = dir_ / "log.txt";
  write_text(p, "first\n");
  const ino_t before = inode_of(p);
  const int fd = ::open(p.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  const std::string via = "/proc/self/fd/" + std::to_string(fd);
  EXPECT_EQ(resolve_output_path(via).kind, OutputKind::stream);
  write_text(via, "second\n");
  ::close(fd);
  EXPECT_EQ(slurp(p), "first\nsecond\n");
  EXPECT_EQ(inode_of(p), before);
}

TEST_F(OutputPath, DirectoryIsRefused) {
  fs::create_directory(dir_ / "d");
  fs::create_symlink("d", dir_ / "to-d");
  for (const std::string p : {(dir_ / "d").string(), (dir_ / "to-d").string(), dir_.string() + "/new/"}) {
    EXPECT_NE(file_error([&] { write_text(p, "x"); }).find("directory"), std::string::npos) << p;
    EXPECT_NE(file_error([&] { check_output_paths({}, {p}); }).find("directory"), std::string::npos) << p;
  }
  EXPECT_TRUE(fs::is_directory(dir_ / "d"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "to-d"));
  EXPECT_TRUE(entries(dir_ / "d").empty());
}

// The same file by device and inode: the same name, another spelling, a symbolic link, a hard
// link. The message names both paths.
TEST_F(OutputPath, OutputThatIsAnInputIsRefused) {
  const std::string mesh = write("mesh.off", "precious\n");
  fs::create_symlink("mesh.off", dir_ / "alias");
  fs::create_hard_link(mesh, dir_ / "hard");
  for (const std::string out : {mesh, (dir_ / "." / "mesh.off").string(), (dir_ / "alias").string(),
                                (dir_ / "hard").string()}) {
    const std::string message = file_error([&] { check_output_paths({"", mesh}, {out}); });
    EXPECT_NE(message.find("same file as the input " + mesh), std::string::npos) << out << ": " << message;
    EXPECT_EQ(message.rfind(out, 0), 0u) << message;
  }
  EXPECT_EQ(slurp(mesh), "precious\n");
  EXPECT_NO_THROW(check_output_paths({mesh, (dir_ / "missing-input").string()}, {path("other.json")}));
}

// Two outputs naming one file, existing or not yet (directory by inode plus name).
TEST_F(OutputPath, TwoOutputsThatAreOneFileAreRefused) {
  fs::create_directory(dir_ / "sub");
  const std::string x = path("x");
  for (const std::string other : {x, (dir_ / "." / "x").string(), (dir_ / "sub" / ".." / "x").string()}) {
    const std::string message = file_error([&] { check_output_paths({}, {x, other}); });
    EXPECT_NE(message.find("same file as the output " + x), std::string::npos) << other << ": " << message;
  }
  write_text(x, "exists\n");
  fs::create_symlink("x", dir_ / "y");
  EXPECT_NE(file_error([&] { check_output_paths({}, {x, path("y")}); }).find("same file as the output"),
            std::string::npos);
  EXPECT_NO_THROW(check_output_paths({}, {x, path("z")}));
  EXPECT_EQ(entries(), (std::vector<std::string>{"sub", "x", "y"}));
}

TEST_F(OutputPath, MissingParentDirectoryIsRefused) {
  const std::string p = (dir_ / "no" / "such" / "out.json").string();
  EXPECT_NE(file_error([&] { check_output_paths({}, {p}); }).find("does not exist"), std::string::npos);
  const std::string file = write("plain", "");
  EXPECT_THROW(check_output_paths({}, {file + "/out.json"}), FileError);
  EXPECT_EQ(entries(), std::vector<std::string>{"plain"});
}

// A directory where no file can be created: /proc refuses new files even to root; a directory
// without write permission refuses them to anyone else. The check creates nothing.
TEST_F(OutputPath, UnwritableDirectoryIsRefused) {
  EXPECT_NE(file_error([] { check_output_paths({}, {"/proc/certgrasp-output-test.json"}); }).find("no file can be created"),
            std::string::npos);
  EXPECT_FALSE(fs::exists("/proc/certgrasp-output-test.json"));
  fs::create_directory(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() != 0)
    EXPECT_THROW(check_output_paths({}, {(dir_ / "ro" / "out.json").string()}), FileError);
  fs::permissions(dir_ / "ro", fs::perms::owner_all);
  check_output_paths({}, {(dir_ / "ro" / "out.json").string()});
  EXPECT_TRUE(entries(dir_ / "ro").empty());  // the probe file is gone
}

}  // namespace
}  // namespace certgrasp
