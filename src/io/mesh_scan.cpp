#include "io/mesh_scan.hpp"

#include <cctype>

#include "certgrasp/errors.hpp"
#include "io/input_bytes.hpp"

namespace certgrasp::internal {

void MeshScan::fail(int line, std::string why) {
  if (error.empty()) {
    error_line = line;
    error = std::move(why);
  }
}

std::string face_size_error(std::size_t face, long long count) {
  return "face " + std::to_string(face) + " has " + std::to_string(count) + " vertices; " +
         (count < 3 ? "a face needs at least 3" : "a polygon face may have at most " + std::to_string(kMaxPolygonVertices));
}

std::string index_error(std::size_t face, long long index, std::size_t nv, bool one_based) {
  return "face " + std::to_string(face) + " uses vertex index " + std::to_string(index) +
         ", out of range (the file has " + std::to_string(nv) + " vertices" +
         (one_based ? ", indices start at 1" : ", indices start at 0") + ")";
}

int line_of(const std::vector<int>& lines, std::size_t i) { return i < lines.size() ? lines[i] : 0; }

void check_mesh_counts(const std::string& name, unsigned long long vertices, unsigned long long faces,
                       const InputLimits& limits) {
  const std::string counts = "the mesh has " + std::to_string(vertices) + " vertices and " + std::to_string(faces) + " faces";
  if (vertices > limits.mesh_vertices)
    throw FileError(name, 0, counts + ", more vertices than " + limit_text("mesh_vertices", limits.mesh_vertices));
  if (faces > limits.mesh_faces)
    throw FileError(name, 0, counts + ", more faces than " + limit_text("mesh_faces", limits.mesh_faces));
}

std::pair<unsigned long long, unsigned long long> count_text_records(std::string_view text, bool obj) {
  unsigned long long v = 0, f = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t end = text.find('\n', i);
    if (end == std::string_view::npos) end = text.size();
    std::size_t a = i;
    while (a < end && (text[a] == ' ' || text[a] == '\t')) ++a;
    std::size_t b = a;
    while (b < end && !std::isspace(static_cast<unsigned char>(text[b]))) ++b;
    const std::string_view tok = text.substr(a, b - a);
    if (obj) {
      v += tok == "v";
      f += tok == "f";
    } else if (tok == "facet") {
      ++f;
    }
    i = end + 1;
  }
  return {v, f};
}

}  // namespace certgrasp::internal
