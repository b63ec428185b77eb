// Writing ASCII PLY (the public write_ply and write_points_ply of certgrasp/mesh/mesh_io.hpp).

#include <array>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/mesh/mesh_io.hpp"

namespace certgrasp {

namespace {

// Writes `out` whole or not at all (io/atomic_file.hpp: a temporary file next to path, renamed
// over it; removed again if the process is ended by a signal in the CLI).
void write_text_atomically(const std::string& path, const std::string& out) {
  write_file_atomically(path, [&](std::ostream& o) { o.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

void append_point(std::string& out, const Vec3<double>& v) {
  out += format_double(v[0]);
  out += ' ';
  out += format_double(v[1]);
  out += ' ';
  out += format_double(v[2]);
}

void append_color(std::string& out, const std::array<unsigned char, 3>& c) {
  out += ' ' + std::to_string(c[0]) + ' ' + std::to_string(c[1]) + ' ' + std::to_string(c[2]);
}

constexpr const char* kColorProperties = "property uchar red\nproperty uchar green\nproperty uchar blue\n";

// Colours are given one per element: `count` of them for `elements` faces, vertices or points.
void check_color_count(const char* field, std::size_t count, std::size_t elements, const char* element,
                       const char* elements_name) {
  if (count != elements)
    throw InputError(field, std::to_string(count) + " colours",
                     std::string("one colour per ") + element + " is needed: there are " + std::to_string(elements) +
                         " " + elements_name);
}

// A mesh or point set built by hand may hold any index or coordinate: the file would then not be
// one that read_mesh reads (it refuses non-finite coordinates).
void check_finite(const std::vector<Vec3<double>>& points, const char* field, const char* element) {
  for (std::size_t i = 0; i < points.size(); ++i)
    for (double x : points[i])
      if (!std::isfinite(x))
        throw InputError(field, format_double(x),
                         std::string(element) + " " + std::to_string(i) + " has a non-finite coordinate");
}

void check_face_indices(const Mesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  for (std::size_t j = 0; j < mesh.faces.size(); ++j)
    for (int v : mesh.faces[j])
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        throw InputError("mesh", std::to_string(v),
                         "face " + std::to_string(j) + " has a vertex index outside [0, " + std::to_string(n) + ")");
}

// The ASCII PLY text of a mesh.
std::string mesh_ply(const Mesh& mesh, const std::vector<std::array<unsigned char, 3>>* face_colors,
                     const std::vector<std::array<unsigned char, 3>>* vertex_colors) {
  if (face_colors) check_color_count("face colours", face_colors->size(), mesh.faces.size(), "face", "faces");
  if (vertex_colors) check_color_count("vertex colours", vertex_colors->size(), mesh.vertices.size(), "vertex",
                                       "vertices");
  check_finite(mesh.vertices, "mesh", "vertex");
  check_face_indices(mesh);
  std::string out;
  out.reserve(64 * (mesh.vertices.size() + mesh.faces.size()) + 512);
  out += "ply\nformat ascii 1.0\ncomment written by certgrasp\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (vertex_colors) out += kColorProperties;
  out += "element face " + std::to_string(mesh.faces.size()) + "\n";
  out += "property list uchar int vertex_indices\n";
  if (face_colors) out += kColorProperties;
  out += "end_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    append_point(out, mesh.vertices[i]);
    if (vertex_colors) append_color(out, (*vertex_colors)[i]);
    out += '\n';
  }
  for (std::size_t j = 0; j < mesh.faces.size(); ++j) {
    const auto& f = mesh.faces[j];
    out += "3 " + std::to_string(f[0]) + ' ' + std::to_string(f[1]) + ' ' + std::to_string(f[2]);
    if (face_colors) append_color(out, (*face_colors)[j]);
    out += '\n';
  }
  return out;
}

// The ASCII PLY text of a point set.
std::string points_ply(const std::vector<Vec3<double>>& points, const std::vector<std::array<unsigned char, 3>>& colors) {
  if (!colors.empty()) check_color_count("point colours", colors.size(), points.size(), "point", "points");
  check_finite(points, "points", "point");
  const bool with_colors = !colors.empty();
  std::string out;
  out.reserve(64 * points.size() + 256);
  out += "ply\nformat ascii 1.0\ncomment written by certgrasp\n";
  out += "element vertex " + std::to_string(points.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (with_colors) out += kColorProperties;
  out += "end_header\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    append_point(out, points[i]);
    if (with_colors) append_color(out, colors[i]);
    out += '\n';
  }
  return out;
}

void write_to_stream(std::ostream& out, const std::string& text) {
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw FileError("<stream>", 0, "cannot write to the stream");
}

}  // namespace

void write_ply(const std::string& path, const Mesh& mesh,
               const std::vector<std::array<unsigned char, 3>>* face_colors,
               const std::vector<std::array<unsigned char, 3>>* vertex_colors) {
  write_text_atomically(path, mesh_ply(mesh, face_colors, vertex_colors));
}

void write_ply(std::ostream& out, const Mesh& mesh,
               const std::vector<std::array<unsigned char, 3>>* face_colors,
               const std::vector<std::array<unsigned char, 3>>* vertex_colors) {
  write_to_stream(out, mesh_ply(mesh, face_colors, vertex_colors));
}

void write_points_ply(const std::string& path, const std::vector<Vec3<double>>& points,
                      const std::vector<std::array<unsigned char, 3>>& colors) {
  write_text_atomically(path, points_ply(points, colors));
}

void write_points_ply(std::ostream& out, const std::vector<Vec3<double>>& points,
                      const std::vector<std::array<unsigned char, 3>>& colors) {
  write_to_stream(out, points_ply(points, colors));
}

}  // namespace certgrasp
