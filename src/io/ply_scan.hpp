#pragma once
// The record scanners of PLY data after the header (io/ply_header.hpp): one for meshes (line
// numbers for messages), one for point clouds (checks every ASCII record); internal to the
// library.

#include <string>
#include <string_view>
#include <vector>

#include "io/mesh_scan.hpp"
#include "io/ply_header.hpp"

namespace certgrasp::internal {

/// Scans a PLY mesh whose header is `h`: the first header problem the mesh reader reports
/// (signature, format, element lines, end_header) and, for ASCII data, the line of every vertex
/// and face record (one non-blank line each).
MeshScan scan_ply_mesh(std::string_view text, const PlyHeader& h);

/// Checks the ASCII data of a point-cloud PLY record by record (one record per line): token
/// counts, list lengths, and the values of x y z nx ny nz (finite; a `float` property within
/// float range). Returns the line of every vertex record. Throws FileError(path, line, ...)
/// naming the record.
std::vector<int> scan_ply_cloud_records(const std::string& path, std::string_view text, const PlyHeader& h);

}  // namespace certgrasp::internal
