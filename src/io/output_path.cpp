#include "certgrasp/io/output_path.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>

#include "certgrasp/errors.hpp"
#include "io/temporary_file.hpp"

namespace certgrasp {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxLinksInARow = 40;  // as the kernel's MAXSYMLINKS

std::string errno_text(int error) { return std::strerror(error); }

// The links of /proc (/proc/self/fd/N, what /dev/stdout and /dev/fd/N lead to) name open
// descriptors, pipes and sockets included: their text is not always a path.
bool under_proc(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec).lexically_normal();
  auto it = a.begin();
  return !ec && it != a.end() && ++it != a.end() && *it == "proc";
}

fs::path directory_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

// A path through /proc: classified by what it finally names, opened as given.
OutputTarget through_proc(const std::string& path, const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) throw FileError(path, 0, "cannot be an output: " + errno_text(errno));
  if (S_ISDIR(st.st_mode)) throw FileError(path, 0, "is a directory, not a file");
  if (!S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode) && !S_ISBLK(st.st_mode) && !S_ISFIFO(st.st_mode))
    throw FileError(path, 0, "is neither a regular file, a device nor a FIFO (a socket?): cannot be an output");
  return {path, p.string(), OutputKind::stream, true};
}

// A file to create at `p` (nothing there yet).
OutputTarget new_file(const std::string& path, const fs::path& p) {
  const fs::path name = p.filename();
  if (name.empty() || name == "." || name == "..") throw FileError(path, 0, "names a directory, not a file");
  const fs::path dir = directory_of(p);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0)
    throw FileError(path, 0, "the output directory " + dir.string() + " does not exist");
  if (!S_ISDIR(st.st_mode)) throw FileError(path, 0, dir.string() + " is not a directory");
  return {path, p.string(), OutputKind::file, false};
}

// What identifies the file an output changes: device and inode, of the file itself when it
// exists, else of its directory with the name it will have.
struct FileKey {
  dev_t dev;
  ino_t ino;
  std::string name;
  bool operator==(const FileKey&) const = default;
};

std::optional<FileKey> existing_key(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileKey{st.st_dev, st.st_ino, ""};
}

FileKey output_key(const OutputTarget& t) {
  if (t.exists) {
    if (auto k = existing_key(t.target)) return *k;
  }
  const fs::path p = t.target;
  struct stat st {};
  if (::stat(directory_of(p).c_str(), &st) != 0)
    throw FileError(t.path, 0, "the output directory " + directory_of(p).string() + " does not exist");
  return FileKey{st.st_dev, st.st_ino, p.filename().string()};
}

void check_writable(const OutputTarget& t) {
  if (t.kind == OutputKind::stream) {
    if (::access(t.target.c_str(), W_OK) != 0) throw FileError(t.path, 0, "is not writable: " + errno_text(errno));
    return;
  }
  // access() alone would answer yes to root on a directory where nothing can be created (/proc).
  const std::string dir = directory_of(t.target).string();
  const int error = ::access(dir.c_str(), W_OK | X_OK) != 0 ? errno : detail::try_temporary_next_to(t.target);
  if (error != 0)
    throw FileError(t.path, 0, "no file can be created in the output directory " + dir + ": " + errno_text(error));
}

}  // namespace

OutputTarget resolve_output_path(const std::string& path) {
  if (path.empty()) throw FileError(path, 0, "an empty output path");
  fs::path p = path;
  for (int links = 0; links <= kMaxLinksInARow; ++links) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) return new_file(path, p);
      if (errno == ENOTDIR) throw FileError(path, 0, "a component of the path is not a directory");
      throw FileError(path, 0, "cannot be an output: " + errno_text(errno));
    }
    if (S_ISLNK(st.st_mode)) {
      if (under_proc(p)) return through_proc(path, p);
      std::error_code ec;
      const fs::path next = fs::read_symlink(p, ec);
      if (ec) throw FileError(path, 0, "cannot read the symbolic link " + p.string() + ": " + ec.message());
      p = next.is_absolute() ? next : directory_of(p) / next;
      continue;
    }
    if (S_ISREG(st.st_mode)) return {path, p.string(), OutputKind::file, true};
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) || S_ISFIFO(st.st_mode))
      return {path, p.string(), OutputKind::stream, true};
    const std::string via = p.string() == path ? "" : " (" + p.string() + ", through symbolic links)";
    if (S_ISDIR(st.st_mode)) throw FileError(path, 0, "is a directory" + via + ", not a file");
    throw FileError(path, 0, "is neither a regular file, a device nor a FIFO" + via + ": cannot be an output");
  }
  throw FileError(path, 0, "too many levels of symbolic links");
}

void check_output_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  std::vector<std::pair<std::string, FileKey>> in;
  for (const auto& i : inputs)
    if (!i.empty())
      if (auto k = existing_key(i)) in.emplace_back(i, *k);
  std::vector<std::pair<std::string, FileKey>> files;  // the file outputs seen so far
  for (const auto& o : outputs) {
    if (o.empty()) continue;
    const OutputTarget t = resolve_output_path(o);
    check_writable(t);
    if (t.kind == OutputKind::stream) continue;  // devices and FIFOs: nothing is replaced
    const FileKey key = output_key(t);
    for (const auto& [name, k] : in)
      if (k == key)
        throw FileError(o, 0, "is the same file as the input " + name + " (writing it would destroy the input)");
    for (const auto& [name, k] : files)
      if (k == key) throw FileError(o, 0, "is the same file as the output " + name + " (one would overwrite the other)");
    files.emplace_back(o, key);
  }
}

}  // namespace certgrasp
