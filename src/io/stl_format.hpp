#pragma once
// STL files (ASCII and binary): the record scanner and the facet count of a binary file
// (internal to the library).

#include <cstdint>
#include <optional>
#include <string_view>

#include "io/mesh_scan.hpp"

namespace certgrasp::internal {

/// Scans an ASCII STL file: the line of every facet and the first problem (coordinates, corner
/// counts, a facet left open). A file not starting with "solid" is marked binary.
MeshScan scan_stl(std::string_view text);

/// The facet count in the header of a binary STL (at least 84 bytes, not starting with
/// "solid"), in native byte order as CGAL reads it; nothing for an ASCII file.
std::optional<std::uint32_t> binary_stl_facets(std::string_view text);

}  // namespace certgrasp::internal
