#pragma once
/// @file
/// Output files are written whole or not at all: into a temporary file in the target's directory,
/// flushed, then renamed over the target.

#include <functional>
#include <iosfwd>
#include <string>

namespace certgrasp {

/// Calls write(stream) on a temporary file next to `path`, then renames it to `path`.
/// On any exception (from write or from I/O) the temporary file is removed and the exception
/// propagates; `path` is left untouched. Throws FileError on I/O failure.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace certgrasp
