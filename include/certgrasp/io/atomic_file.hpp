#pragma once
/// @file
/// Output files are written whole or not at all: into a temporary file in the target's directory,
/// flushed, then renamed over the target. Only a regular file (or nothing) is ever replaced: a
/// symbolic link is written through to its target, a device or FIFO written directly
/// (include/certgrasp/io/output_path.hpp).

#include <functional>
#include <iosfwd>
#include <string>

namespace certgrasp {

/// Calls write(stream) on a temporary file next to `path`, then renames it to `path`.
/// On any exception (from write or from I/O) the temporary file is removed and the exception
/// propagates; `path` is left untouched. `path` is first resolved by resolve_output_path: a
/// symbolic link is followed and its final target replaced (or created); for a device, a FIFO
/// or a path through /proc (/dev/stdout) the whole output is produced in memory and then written
/// to it directly, without a temporary file (nothing is written when `write` throws).
/// Throws FileError on I/O failure and when resolve_output_path refuses `path` (a directory, a
/// missing directory, ...).
/// While the write is in progress the temporary file's name is registered (with SIGINT, SIGTERM
/// and SIGHUP blocked in the calling thread from its creation to its registration), so that
/// remove_pending_temporary_files can delete it if the process is ended by a signal.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Deletes the temporary files of every write_file_atomically in progress (any thread).
/// Async-signal-safe (only unlink(2) on preregistered names): meant for a signal handler that
/// ends the process right after, as the CLI's SIGINT / SIGTERM handler does. At most
/// kMaxPendingTemporaryFiles concurrent writes with names shorter than kMaxTemporaryPath bytes
/// are registered; others are still written atomically but not removed on a signal.
void remove_pending_temporary_files() noexcept;

inline constexpr int kMaxPendingTemporaryFiles = 16;
inline constexpr int kMaxTemporaryPath = 4096;

}  // namespace certgrasp
