#pragma once
/// @file
/// Wrench files: one wrench per line, six numbers (decimal or exact rational p/q), '#' starts a
/// comment, blank lines ignored; a UTF-8 byte order mark at the start is skipped. A leading
/// integer column (the contact index, as written by write_wrenches) is accepted when the first
/// row has seven fields; then every row must have seven, otherwise every row six.

#include <iosfwd>
#include <string>

#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

/// Reads a wrench file exactly. Throws FileError (with the line number) on malformed numbers,
/// NaN/inf, wrong or inconsistent column counts, a NUL byte (with its column), an empty file, and
/// an input beyond `limits` (file_bytes or, for a stream or a device, stream_bytes, line_bytes,
/// number_digits, wrenches).
WrenchSet<Exact> read_wrench_file(const std::string& path,
                                  const InputLimits& limits = InputLimits::from_environment());
/// Same, from a stream (read line by line: an endless stream stops at a limit); `name` is used
/// in error messages.
WrenchSet<Exact> parse_wrenches(std::istream& in, const std::string& name,
                                const InputLimits& limits = InputLimits::from_environment());

/// Writes `contact f1 f2 f3 t1 t2 t3` per line with exact rationals.
void write_wrenches(std::ostream& out, const WrenchSet<Exact>& w);

}  // namespace certgrasp
