#pragma once
/// @file
/// Where an output path leads, and the checks made on every output before any work: an output
/// never replaces anything but a regular file, is never one of the inputs, and two outputs are
/// never the same file (docs/robustness.md, section "Output files").

#include <string>
#include <vector>

namespace certgrasp {

/// How an output is written.
enum class OutputKind {
  file,   ///< a regular file or nothing yet: written atomically (temporary file, renamed over it)
  stream  ///< a character or block device or a FIFO (also /dev/stdout): opened and written directly
};

/// An output path with its symbolic links followed.
struct OutputTarget {
  std::string path;    ///< the path as given
  std::string target;  ///< file: the path renamed over (symbolic links resolved); stream: the path opened
  OutputKind kind = OutputKind::file;
  bool exists = false;  ///< file: a regular file is there now (a stream always exists)
};

/// Follows the symbolic links of `path` to what a write would change. A symbolic link is written
/// through: its final target is replaced (or created, for a dangling link, in the directory the
/// link names). A path through /proc (/dev/stdout, /dev/fd/N) is a stream, whatever it names.
/// Throws FileError when the path is empty, names a directory, a socket or another non-regular
/// file that is not a device or a FIFO, has more than 40 links in a row, or when the directory
/// of a file to create does not exist or is not a directory.
OutputTarget resolve_output_path(const std::string& path);

/// The checks made on the outputs of a run before it computes anything: each output is resolved
/// (resolve_output_path), the directory of each file output is writable (a temporary file is
/// created in it and removed) and a stream is writable; no file output is the same file as an
/// input (same device and inode, after symbolic links and hard links) nor as another file output
/// (for files that do not exist yet: the same directory, by device and inode, and name). Devices
/// and FIFOs may be named several times (e.g. /dev/null twice). Empty entries of either list
/// stand for files not given and are skipped, as are inputs that do not exist (their reader
/// reports them).
/// Throws FileError naming the output (and the other path) when a check fails.
void check_output_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

}  // namespace certgrasp
