#pragma once
// What the mesh scanners (io/off_format.hpp, io/obj_format.hpp, io/stl_format.hpp,
// io/ply_scan.hpp) find in a file, and the checks and messages they share. CGAL parses; the
// scanners only locate records (the line of vertex i / face j) for error messages and, when
// CGAL rejects a file, find the first problem (internal to the library).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "certgrasp/io/input_limits.hpp"

namespace certgrasp::internal {

struct MeshScan {
  std::vector<int> vertex_lines, face_lines;  ///< line of vertex i / face j (text formats)
  bool binary = false;                        ///< no line information
  int error_line = 0;
  std::string error;  ///< first problem found (empty if none)
  /// Records the problem unless an earlier one was recorded.
  void fail(int line, std::string why);
};

/// The most vertices of a polygon face: its split into triangles (CGAL's hole filling) takes
/// time cubic and memory quadratic in them.
inline constexpr std::size_t kMaxPolygonVertices = 1000;
/// True for a vertex count a face may have: 3 to kMaxPolygonVertices.
inline bool valid_face_size(long long count) { return count >= 3 && count <= static_cast<long long>(kMaxPolygonVertices); }
/// "face j has n vertices; a face needs at least 3" (or "... at most kMaxPolygonVertices").
std::string face_size_error(std::size_t face, long long count);
/// "face j uses vertex index i, out of range (...)".
std::string index_error(std::size_t face, long long index, std::size_t nv, bool one_based);
/// lines[i], or 0 when there is no such line.
int line_of(const std::vector<int>& lines, std::size_t i);

/// Throws FileError(name, 0, ...) when vertices or faces exceed limits.mesh_vertices /
/// limits.mesh_faces.
void check_mesh_counts(const std::string& name, unsigned long long vertices, unsigned long long faces,
                       const InputLimits& limits);

/// Vertex and face records of a text OBJ or STL file, counted without parsing them: lines whose
/// first token is "v" / "f" (OBJ) or "facet" (STL faces; its merged vertices are checked after
/// reading).
std::pair<unsigned long long, unsigned long long> count_text_records(std::string_view text, bool obj);

}  // namespace certgrasp::internal
