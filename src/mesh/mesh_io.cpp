#include "certgrasp/mesh/mesh_io.hpp"

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string_view>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"
#include "io/buffer_stream.hpp"
#include "io/cgal_guards.hpp"
#include "io/input_bytes.hpp"
#include "io/mesh_scan.hpp"
#include "io/obj_format.hpp"
#include "io/off_format.hpp"
#include "io/ply_header.hpp"
#include "io/ply_scan.hpp"
#include "io/stl_format.hpp"
#include "io/text_scan.hpp"
#include "mesh/polygon_triangulation.hpp"

namespace certgrasp {

MeshFormat mesh_format_of(const std::string& path) {
  const std::string ext = internal::lower(std::filesystem::path(path).extension().string());
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  throw FileError(path, 0,
                  (ext.empty() ? std::string("the file name has no extension")
                               : "unknown mesh format '" + ext + "'") +
                      " (expected .off, .obj, .ply or .stl, any case)");
}

namespace {

using Point = CGAL::Simple_cartesian<double>::Point_3;
using Polygon = std::vector<std::size_t>;
using internal::MeshScan;

const char* name_of(MeshFormat f) {
  switch (f) {
    case MeshFormat::off: return "OFF";
    case MeshFormat::obj: return "OBJ";
    case MeshFormat::ply: return "PLY";
    case MeshFormat::stl: return "STL";
  }
  return "?";
}

// CGAL parses the bytes from a stream over them, in the modes its file readers open files with.
bool cgal_read(MeshFormat f, std::string_view bytes, std::vector<Point>& points, std::vector<Polygon>& polygons) {
  const auto np = CGAL::parameters::verbose(false);
  internal::BufferStream in(bytes);
  switch (f) {
    case MeshFormat::off: return CGAL::IO::read_OFF(in, points, polygons, np);
    case MeshFormat::obj:
      CGAL::IO::set_mode(in, CGAL::IO::ASCII);
      return CGAL::IO::read_OBJ(in, points, polygons, np);
    case MeshFormat::ply:
      CGAL::IO::set_mode(in, CGAL::IO::BINARY);
      return CGAL::IO::read_PLY(in, points, polygons, np);
    case MeshFormat::stl: {
      // As CGAL's file reader: binary first, then again as ASCII from the start.
      CGAL::IO::set_mode(in, CGAL::IO::BINARY);
      if (CGAL::IO::read_STL(in, points, polygons, np)) return true;
      points.clear();
      polygons.clear();
      internal::BufferStream again(bytes);
      CGAL::IO::set_mode(again, CGAL::IO::ASCII);
      return CGAL::IO::read_STL(again, points, polygons, CGAL::parameters::verbose(false).use_binary_mode(false));
    }
  }
  return false;
}

// Reads a mesh of `format` from its bytes; `name` is the file name (or what stands for it) in
// messages. The checks that must precede CGAL (limits, the guards of io/cgal_guards.hpp, the
// OFF scanner) run first, on the same bytes. A NUL byte or a line beyond the limit in the text
// of a text format is refused before anything else reads it.
Mesh read_mesh_bytes(const std::string& name, MeshFormat format, std::string_view text, const InputLimits& limits) {
  // A UTF-8 byte order mark: skipped by the text formats (an ASCII STL only; a binary STL
  // header is 80 arbitrary bytes).
  if (const std::string_view t = internal::skip_bom(text);
      format != MeshFormat::stl || t.substr(0, 5) == "solid")
    text = t;
  std::optional<MeshScan> scanned;
  std::optional<internal::PlyHeader> ply;
  if (format == MeshFormat::obj) internal::check_text_lines(name, text, limits);
  if (format == MeshFormat::off) {
    internal::check_off_counts(name, text, limits);
    scanned = internal::scan_off(text);
    if (!scanned->binary) internal::check_text_lines(name, text, limits);
    if (!scanned->error.empty()) throw FileError(name, scanned->error_line, scanned->error);
    if (scanned->binary) internal::check_binary_off(name, text);
  }
  if (format == MeshFormat::ply) {
    ply = internal::parse_ply_header(text);
    if (ply->ended) internal::check_text_lines(name, text.substr(0, ply->data_offset), limits);
    if (ply->ended && ply->format == "ascii") internal::check_text_lines(name, text.substr(ply->data_offset), limits, ply->header_lines + 1);
    internal::check_ply_property_order(name, *ply);
    internal::check_ply_mesh_lists(name, text, *ply, limits);
    internal::check_ply_vertex_coordinate_types(name, *ply);
  }
  if (format == MeshFormat::stl) {
    internal::check_binary_stl(name, text);
    if (const auto facets = internal::binary_stl_facets(text))
      internal::check_mesh_counts(name, 0, *facets, limits);  // corners are merged: vertices are checked after reading
  }
  if (format == MeshFormat::obj || (format == MeshFormat::stl && !internal::binary_stl_facets(text))) {
    const auto [v, f] = internal::count_text_records(text, format == MeshFormat::obj);
    internal::check_mesh_counts(name, v, f, limits);
  }
  // The scanner's findings, for messages once CGAL or the validation below refuses the file.
  auto scan = [&]() -> const MeshScan& {
    if (!scanned) {
      switch (format) {
        case MeshFormat::off: scanned = internal::scan_off(text); break;
        case MeshFormat::obj: scanned = internal::scan_obj(text); break;
        case MeshFormat::ply: scanned = internal::scan_ply_mesh(text, *ply); break;
        case MeshFormat::stl: scanned = internal::scan_stl(text); break;
      }
    }
    return *scanned;
  };

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  std::string cgal_error;
  try {
    ok = cgal_read(format, text, points, polygons);
  } catch (const std::exception& e) {
    ok = false;
    cgal_error = e.what();
  }
  if (!ok) {
    const MeshScan& s = scan();
    if (!s.error.empty()) throw FileError(name, s.error_line, s.error);
    std::string why = std::string("cannot parse the file as ") + name_of(format);
    if (s.binary) why += " (binary)";
    if (!cgal_error.empty()) why += ": " + cgal_error;
    throw FileError(name, 0, why);
  }
  if (polygons.empty()) throw FileError(name, 0, "the mesh has no faces");

  // A validation failure: prefer the scanner's first problem (file order, with its line), else
  // report `why` at the line of vertex / face i.
  auto reject = [&](bool vertex, std::size_t i, const std::string& why) {
    const MeshScan& s = scan();
    if (!s.error.empty()) throw FileError(name, s.error_line, s.error);
    const int line = (vertex && format == MeshFormat::stl) ? 0 : internal::line_of(vertex ? s.vertex_lines : s.face_lines, i);
    throw FileError(name, line, why);
  };

  internal::check_mesh_counts(name, points.size(), polygons.size(), limits);
  Mesh mesh;
  if (points.size() > static_cast<std::size_t>(INT_MAX) || polygons.size() > static_cast<std::size_t>(INT_MAX) / 3)
    throw FileError(name, 0, "the mesh is too large (more than 2^31 vertices or faces)");
  mesh.vertices.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    Vec3<double> v{p.x(), p.y(), p.z()};
    for (double x : v)
      if (!std::isfinite(x))
        reject(true, i, "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                            format_double(v[0]) + ", " + format_double(v[1]) + ", " +
                            format_double(v[2]) + ")");
    mesh.vertices.push_back(v);
  }
  mesh.faces.reserve(polygons.size());
  std::size_t split = 0, largest = 0;
  for (std::size_t j = 0; j < polygons.size(); ++j) {
    const Polygon& poly = polygons[j];
    if (const auto corners = static_cast<long long>(poly.size()); !internal::valid_face_size(corners))
      reject(false, j, internal::face_size_error(j, corners));
    for (std::size_t index : poly)
      // CGAL stores OBJ's 1-based and relative indices 0-based; report the stored value.
      if (index >= points.size()) reject(false, j, internal::index_error(j, static_cast<long long>(index), points.size(), false));
    if (poly.size() == 3) {
      mesh.faces.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[1]), static_cast<int>(poly[2])});
      if (split) mesh.source_faces.push_back(static_cast<int>(j));
      continue;
    }
    const internal::PolygonTriangles t = internal::triangulate_polygon(mesh.vertices, poly);
    if (!t.refusal.empty())
      reject(false, j, "face " + std::to_string(j) + " (a polygon of " + std::to_string(poly.size()) +
                           " vertices) cannot be split into triangles: " + t.refusal);
    if (split++ == 0)  // the first polygon: the triangles before it come from faces 0, 1, ...
      for (std::size_t f = 0; f < mesh.faces.size(); ++f) mesh.source_faces.push_back(static_cast<int>(f));
    largest = std::max(largest, poly.size());
    for (const auto& tri : t.triangles) {
      mesh.faces.push_back(tri);
      mesh.source_faces.push_back(static_cast<int>(j));
    }
  }
  if (mesh.faces.size() > static_cast<std::size_t>(INT_MAX) / 3)
    throw FileError(name, 0, "the mesh is too large (more than 2^31 triangles)");
  if (split)
    mesh.notes.push_back(std::string(name_of(format)) + ": " + std::to_string(split) + " of the file's " +
                         std::to_string(polygons.size()) + " faces are polygons (up to " + std::to_string(largest) +
                         " vertices), split into " + std::to_string(mesh.faces.size() - (polygons.size() - split)) +
                         " triangles by CGAL's hole filling over their own vertices (none added); face indices "
                         "count the " + std::to_string(mesh.faces.size()) + " triangles");
  if (format == MeshFormat::stl)
    mesh.notes.push_back("STL: " + std::to_string(3 * mesh.faces.size()) +
                         " facet corners merged into " + std::to_string(mesh.vertices.size()) +
                         " vertices by exact coordinate equality");
  return mesh;
}

}  // namespace

Mesh read_mesh(const std::string& path, const InputLimits& limits) {
  const MeshFormat format = mesh_format_of(path);
  return read_mesh_bytes(path, format, internal::read_input_file(path, "mesh", limits, format != MeshFormat::stl), limits);
}

Mesh read_mesh(std::istream& in, MeshFormat format, const std::string& name_for_messages, const InputLimits& limits) {
  return read_mesh_bytes(name_for_messages, format, internal::read_input_stream(in, name_for_messages, limits, true, format != MeshFormat::stl), limits);
}

}  // namespace certgrasp
