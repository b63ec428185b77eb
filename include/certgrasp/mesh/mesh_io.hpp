#pragma once
/// @file
/// Reading meshes (OFF, OBJ, PLY, STL; polygon faces split into triangles) and writing ASCII PLY (docs/design.md section 1).

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/mesh/mesh.hpp"

namespace certgrasp {

/// Mesh file formats.
enum class MeshFormat {
  off,  ///< .off: ASCII or binary OFF
  obj,  ///< .obj
  ply,  ///< .ply: ASCII or binary
  stl   ///< .stl: ASCII or binary
};

/// The format of a mesh file by its extension, case-insensitive (.off, .obj, .ply, .stl).
/// Throws FileError(path, 0, reason) when the name has no extension or an unknown one.
MeshFormat mesh_format_of(const std::string& path);

/// Reads a triangle mesh; the format is chosen by the extension, case-insensitive:
/// .off (ASCII or binary OFF), .obj, .ply (ASCII or binary), .stl (ASCII or binary).
/// Parsing is CGAL's. Text coordinates become the nearest double; binary floats are taken as
/// stored (an ASCII PLY property declared `float` is rounded to float, as the file declares).
/// STL corners are merged into vertices by exact coordinate equality (a note says how many).
/// Polygon faces (more than 3 vertices) are split into triangles over their own vertices
/// (docs/design.md section 1, "Polygon faces"); `Mesh::source_faces` maps each triangle to the
/// file's face and a note says how many were split.
/// Throws FileError(path, line, reason) (line 0 when unknown or binary) when the file is missing
/// or unreadable, the extension is unknown, parsing fails, there is no face, a face has fewer than
/// 3 vertices or is a polygon that no triangulation covers facing its way (the message gives its
/// index and vertex count), an STL facet does not have 3, a vertex index is out of range, or a
/// coordinate is NaN or infinite, a text file holds a NUL byte (the message gives its line and
/// column), and beyond `limits` (file_bytes or stream_bytes, line_bytes, mesh_vertices, mesh_faces). A UTF-8
/// byte order mark at the start of a text file is skipped. Vertices no face uses are kept.
Mesh read_mesh(const std::string& path, const InputLimits& limits = InputLimits::from_environment());

/// Reads a triangle mesh of `format` from the rest of `in` (read to its end once, then parsed
/// as read_mesh(path) parses a file's bytes: same result, same errors). `name_for_messages`
/// stands for the file name in errors (e.g. "<stdin>"). A binary format needs a stream that
/// does not translate bytes.
/// Throws FileError(name_for_messages, line, reason) when reading the stream fails, more than
/// limits.stream_bytes bytes are left in it (the reading stops there), and in every case in which read_mesh(path)
/// throws for the same bytes.
Mesh read_mesh(std::istream& in, MeshFormat format, const std::string& name_for_messages,
               const InputLimits& limits = InputLimits::from_environment());

/// Writes `mesh` as ASCII PLY (double coordinates printed with 17 significant digits, so they
/// read back exactly), with per-face `red green blue` when face_colors is given (one per face)
/// and per-vertex `red green blue` when vertex_colors is given (one per vertex; for regions of
/// vertex contact points). Either, both or neither may be given.
/// Atomic: writes path + ".tmp-XXXXXX" in the same directory, then renames it over `path`.
/// Throws FileError when the file cannot be written, InputError (carrying the counts) when a colour
/// vector does not have one colour per face / vertex, a face has a vertex index out of range or a
/// vertex a non-finite coordinate.
void write_ply(const std::string& path, const Mesh& mesh,
               const std::vector<std::array<unsigned char, 3>>* face_colors = nullptr,
               const std::vector<std::array<unsigned char, 3>>* vertex_colors = nullptr);

/// Writes the same bytes as write_ply(path, ...) to `out` (not atomic: the caller owns the
/// stream). Throws FileError("<stream>", 0, ...) when the stream fails, InputError as
/// write_ply(path, ...).
void write_ply(std::ostream& out, const Mesh& mesh,
               const std::vector<std::array<unsigned char, 3>>* face_colors = nullptr,
               const std::vector<std::array<unsigned char, 3>>* vertex_colors = nullptr);

/// Writes a point set as ASCII PLY: a vertex element with double x y z (17 significant digits)
/// and, when `colors` is not empty, uchar red green blue (one colour per point). No faces; for
/// point-cloud regions, viewable in MeshLab. Atomic as write_ply. Throws FileError when the file
/// cannot be written, InputError (carrying the counts) when colors is neither empty nor of
/// points.size(), or a point has a non-finite coordinate.
void write_points_ply(const std::string& path, const std::vector<Vec3<double>>& points,
                      const std::vector<std::array<unsigned char, 3>>& colors);

/// Writes the same bytes as write_points_ply(path, ...) to `out` (not atomic). Throws
/// FileError("<stream>", 0, ...) when the stream fails, InputError as write_points_ply(path, ...).
void write_points_ply(std::ostream& out, const std::vector<Vec3<double>>& points,
                      const std::vector<std::array<unsigned char, 3>>& colors);

}  // namespace certgrasp
