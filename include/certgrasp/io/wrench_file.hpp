#pragma once
/// @file
/// Wrench files: one wrench per line, six numbers (decimal or exact rational p/q), '#' starts a
/// comment, blank lines ignored. An optional leading integer column (the contact index) is
/// accepted when a line has seven fields, as written by --dump-wrenches.

#include <iosfwd>
#include <string>

#include "certgrasp/wrench.hpp"

namespace certgrasp {

/// Reads a wrench file exactly. Throws FileError (with the line number) on malformed numbers,
/// NaN/inf, wrong column counts, or an empty file.
WrenchSet<Exact> read_wrench_file(const std::string& path);
/// Same, from a stream; `name` is used in error messages.
WrenchSet<Exact> parse_wrenches(std::istream& in, const std::string& name);

/// Writes `contact f1 f2 f3 t1 t2 t3` per line with exact rationals.
void write_wrenches(std::ostream& out, const WrenchSet<Exact>& w);

}  // namespace certgrasp
