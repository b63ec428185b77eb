#pragma once
// OBJ files: the record scanner (internal to the library).

#include <string_view>

#include "io/mesh_scan.hpp"

namespace certgrasp::internal {

/// Scans an OBJ file: the line of every vertex and face statement and the first problem
/// (coordinates, face sizes, vertex references, unsupported statements, no faces).
MeshScan scan_obj(std::string_view text);

}  // namespace certgrasp::internal
