#pragma once
// Reading an input (mesh or point-cloud file, or a stream) into memory once, within the
// InputLimits, so that format detection, the scanners, the guards and CGAL all work on the same
// bytes; the line reader of the wrench files; the checks of text inputs and the wording of
// refusals shared by the readers (internal to the library).

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

#include "certgrasp/io/input_limits.hpp"

namespace certgrasp::internal {

/// The bytes of the file at `path`, read once. `kind` names what the file should be in the
/// directory message ("mesh", "point-cloud"); `text_head`: the first line must be text (see
/// read_input_stream).
/// Throws FileError(path, 0, ...) when the file does not exist, is a directory, cannot be
/// opened or read, holds more than limits.file_bytes (refused before reading), or, not being a
/// regular file (a FIFO, a device), more than limits.stream_bytes (refused once that many bytes
/// have been read), and as read_input_stream for `text_head`.
std::string read_input_file(const std::string& path, std::string_view kind, const InputLimits& limits,
                            bool text_head);

/// The bytes left in `in`, read to its end; `name` is used in messages. With `text_head` (every
/// format but STL: its first line is text in every variant), a first line with a NUL byte or
/// longer than limits.line_bytes is refused as soon as it has been read (/dev/zero at once).
/// Throws FileError(name, ...) when reading fails, more than limits.stream_bytes (`stream`) or
/// limits.file_bytes bytes are left (reading stops there), and for the first line as said.
std::string read_input_stream(std::istream& in, const std::string& name, const InputLimits& limits, bool stream,
                              bool text_head);

/// The lines of a text stream, one at a time, within limits.line_bytes and limits.file_bytes; a
/// UTF-8 byte order mark at the start is skipped.
class LineReader {
public:
  /// `stream`: the input's size is not known (limits.stream_bytes applies, else file_bytes).
  LineReader(std::istream& in, std::string name, const InputLimits& limits, bool stream);
  /// The next line (without its '\n' or "\r\n") into `line`; false at the end of the input.
  /// Throws FileError(name, line, ...) for a NUL byte (with its column), a line longer than
  /// limits.line_bytes, or more bytes than the limit.
  bool next(std::string& line);
  int line_number() const { return number_; }

private:
  std::istream& in_;
  std::string name_;
  const InputLimits& limits_;
  bool stream_;
  std::uintmax_t bytes_ = 0;
  int number_ = 0;
};

/// Throws FileError(path, 0, ...) if the regular file at `path` is larger than `max_bytes` (a
/// file whose size cannot be read, such as a device or a pipe, is left to the reader, which
/// stops at limits.stream_bytes).
void check_file_size(const std::string& path, std::uintmax_t max_bytes);

/// `text` without a UTF-8 byte order mark at its start.
std::string_view skip_bom(std::string_view text);

/// Throws FileError(name, line, ...) for the first NUL byte of `text` (naming its line and
/// column) or the first line longer than limits.line_bytes. Line numbers count from
/// `first_line`.
void check_text_lines(const std::string& name, std::string_view text, const InputLimits& limits, int first_line = 1);

/// "the limit NAME = V (set CERTGRASP_MAX_NAME to raise it)": the end of every refusal.
std::string limit_text(std::string_view name, std::uintmax_t value);

/// `text` for a message: its first 40 bytes, bytes outside printable ASCII as \xNN (a NUL never
/// cuts a message), and "... (N bytes)" when cut.
std::string shown(std::string_view text);

}  // namespace certgrasp::internal
