#pragma once
// OFF files (ASCII and binary; internal to the library): the record scanner and the check of the
// announced counts, both run on the bytes before CGAL reads them.

#include <string>
#include <string_view>

#include "io/mesh_scan.hpp"

namespace certgrasp::internal {

/// Scans an OFF file: the line of every vertex and face record and the first problem (header,
/// counts, coordinates, face sizes and indices, colours CGAL 5.5 cannot read). For binary OFF
/// only `binary` is set. CGAL resizes each ASCII polygon to its vertex count (a face
/// "2000000000 0 1 2" took 16 GB), so the scan runs, and its problem is refused, before CGAL.
MeshScan scan_off(std::string_view text);

/// Refuses announced vertex and face counts beyond the mesh limits, or absurd for the size of
/// the bytes (a vertex needs at least 6 bytes, a face 8; the slack of 1 MiB leaves small
/// truncated files to the scanner's more precise message), before CGAL allocates them.
/// Throws FileError(name, 0, ...).
void check_off_counts(const std::string& name, std::string_view text, const InputLimits& limits);

}  // namespace certgrasp::internal
