#pragma once
// Reading an input (mesh or point-cloud file, or a stream) into memory once, within
// limits::kMaxFileBytes, so that format detection, the scanners, the guards and CGAL all work on
// the same bytes (internal to the library).

#include <iosfwd>
#include <string>
#include <string_view>

namespace certgrasp::internal {

/// The bytes of the file at `path`, read once. `kind` names what the file should be in the
/// directory message ("mesh", "point-cloud").
/// Throws FileError(path, 0, ...) when the file does not exist, is a directory, cannot be
/// opened or read, or holds more than limits::kMaxFileBytes (refused before reading when its
/// size is known; a FIFO or a device is refused once that many bytes have been read).
std::string read_input_file(const std::string& path, std::string_view kind);

/// The bytes left in `in`, read to its end; `name` is used in messages.
/// Throws FileError(name, 0, ...) when reading fails or more than limits::kMaxFileBytes bytes
/// are left.
std::string read_input_stream(std::istream& in, const std::string& name);

}  // namespace certgrasp::internal
