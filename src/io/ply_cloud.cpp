#include "io/ply_cloud.hpp"

#include <CGAL/IO/read_ply_points.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <climits>
#include <iterator>
#include <utility>

#include "certgrasp/errors.hpp"
#include "io/buffer_stream.hpp"
#include "io/cgal_guards.hpp"
#include "io/cloud_values.hpp"
#include "io/ply_header.hpp"
#include "io/ply_scan.hpp"

namespace certgrasp::internal {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;

}  // namespace

PointCloud read_ply_cloud(const std::string& path, std::string_view text, const InputLimits& limits) {
  PointCloud cloud;
  const PlyHeader h = parse_ply_header(text);
  if (h.ended) check_text_lines(path, text.substr(0, h.data_offset), limits);
  if (h.ended && h.format == "ascii") check_text_lines(path, text.substr(h.data_offset), limits, h.header_lines + 1);
  if (h.problem) throw FileError(path, h.problem->line, h.problem->message);

  // The vertex element and its properties.
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : h.elements) {
    if (!is_vertex_element(e.name)) continue;
    if (vertex) throw FileError(path, e.line, "more than one vertex element");
    vertex = &e;
  }
  if (!vertex) throw FileError(path, 0, "the PLY file has no vertex element");
  const PlyProperty* found[6] = {};
  static const char* const names[] = {"x", "y", "z", "nx", "ny", "nz"};
  std::vector<std::string> ignored_properties;
  for (const PlyProperty& p : vertex->properties) {
    bool used = false;
    for (int k = 0; k < 6; ++k)
      if (p.name == names[k]) {
        if (found[k]) throw FileError(path, p.line, "vertex property '" + p.name + "' declared twice");
        found[k] = &p;
        used = true;
      }
    if (!used) ignored_properties.push_back(p.name);
  }
  for (int k = 0; k < 3; ++k)
    if (!found[k]) throw FileError(path, vertex->line, std::string("the vertex element has no '") + names[k] + "' property");
  if (!found[3] || !found[4] || !found[5])
    throw FileError(path, vertex->line, "no normals: the vertex element lacks nx ny nz properties; " +
                                            std::string(kNeedColumns) + " (x y z nx ny nz)");
  for (const PlyProperty* p : found)
    if (p->list || !is_float_type(p->type))
      throw FileError(path, p->line, "vertex property '" + p->name + "' is declared " +
                                         (p->list ? "a list" : "'" + p->type + "'") +
                                         "; point coordinates and normals must be float or double");
  if (vertex->count == 0) throw FileError(path, vertex->line, "the file holds no points");
  if (vertex->count >= INT_MAX) throw FileError(path, vertex->line, "too many points (more than 2^31 - 1)");
  check_cloud_size(path, vertex->line, static_cast<unsigned long long>(vertex->count), limits);

  const bool ascii = h.format == "ascii";
  std::vector<int> vertex_lines;
  if (ascii) vertex_lines = scan_ply_cloud_records(path, text, h);
  else check_ply_cloud_lists(path, text, h);

  using PV = std::pair<Point, Vector>;
  std::vector<PV> read;
  read.reserve(static_cast<std::size_t>(std::min<unsigned long long>(vertex->count, 1 << 24)));
  bool ok = false;
  std::string cgal_error;
  try {
    // From a stream over the bytes, in the mode CGAL's file reader opens files with.
    BufferStream in(text);
    CGAL::IO::set_mode(in, CGAL::IO::BINARY);
    ok = CGAL::IO::read_PLY(in, std::back_inserter(read),
                            CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PV>())
                                .normal_map(CGAL::Second_of_pair_property_map<PV>()));
  } catch (const std::exception& e) {
    cgal_error = e.what();
  }
  if (!ok || read.size() != static_cast<std::size_t>(vertex->count))
    throw FileError(path, 0, "cannot parse the file as PLY (" + h.format + ")" +
                                 (cgal_error.empty() ? std::string(": the data ends early or is malformed")
                                                     : ": " + cgal_error));
  auto where = [&](std::size_t i) { return ascii && i < vertex_lines.size() ? vertex_lines[i] : 0; };
  cloud.points.reserve(read.size());
  cloud.normals.reserve(read.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    const Vec3<double> p{read[i].first.x(), read[i].first.y(), read[i].first.z()};
    const Vec3<double> n{read[i].second.x(), read[i].second.y(), read[i].second.z()};
    if (!finite(p) || !finite(n))
      throw FileError(path, where(i), "vertex " + std::to_string(i) + " has a non-finite value: point " +
                                          format_vec(p) + ", normal " + format_vec(n));
    if (zero(n)) throw FileError(path, where(i), "vertex " + std::to_string(i) + ": the normal is the zero vector");
    cloud.points.push_back(p);
    cloud.normals.push_back(n);
  }
  for (const PlyElement& e : h.elements)
    if (&e != vertex)
      cloud.notes.push_back("PLY: ignored the '" + e.name + "' element (" + std::to_string(e.count) +
                            " records); only the vertices are read as a point cloud");
  if (!ignored_properties.empty()) {
    std::string list;
    for (const auto& n : ignored_properties) list += (list.empty() ? "" : " ") + n;
    cloud.notes.push_back("PLY: ignored the vertex properties " + list);
  }
  return cloud;
}

}  // namespace certgrasp::internal
