#include "mesh/polygon_triangulation.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <utility>

#include "certgrasp/arithmetic.hpp"

namespace certgrasp::internal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Vec3<Exact> exact_of(const Vec3<double>& v) { return {Exact(v[0]), Exact(v[1]), Exact(v[2])}; }

}  // namespace

PolygonTriangles triangulate_polygon(const std::vector<Vec3<double>>& vertices, const std::vector<std::size_t>& polygon) {
  PolygonTriangles out;
  const std::size_t n = polygon.size();
  std::vector<std::size_t> sorted = polygon;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    out.refusal = "it lists a vertex twice";
    return out;
  }
  std::vector<Kernel::Point_3> points;
  points.reserve(n);
  for (std::size_t i : polygon) points.emplace_back(vertices[i][0], vertices[i][1], vertices[i][2]);

  std::vector<CGAL::Triple<int, int, int>> found;
  CGAL::Polygon_mesh_processing::triangulate_hole_polyline(points, std::back_inserter(found));

  // The polygon's Newell normal (twice its vector area), exactly.
  std::vector<Vec3<Exact>> p;
  p.reserve(n);
  for (std::size_t i : polygon) p.push_back(exact_of(vertices[i]));
  Vec3<Exact> newell{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) newell = newell + cross(p[i], p[(i + 1) % n]);

  if (found.size() != n - 2) {
    out.refusal = "CGAL's hole filling found no triangulation of it without degenerate triangles";
    return out;
  }
  // A triangulation of the polygon by diagonals: each side in one triangle, each diagonal in two.
  std::map<std::pair<int, int>, int> uses;
  std::vector<std::array<int, 3>> corners;
  for (const auto& t : found) {
    std::array<int, 3> c{t.first, t.second, t.third};
    std::sort(c.begin(), c.end());  // the polygon's cyclic order: oriented as the polygon
    if (c[0] < 0 || c[2] >= static_cast<int>(n) || c[0] == c[1] || c[1] == c[2]) {
      out.refusal = "CGAL's hole filling returned a triangle that is not one of the polygon's";
      return out;
    }
    for (int k = 0; k < 3; ++k) ++uses[{std::min(c[k], c[(k + 1) % 3]), std::max(c[k], c[(k + 1) % 3])}];
    corners.push_back(c);
  }
  for (const auto& [edge, count] : uses) {
    const bool side = edge.second - edge.first == 1 || (edge.first == 0 && edge.second == static_cast<int>(n) - 1);
    if (count != (side ? 1 : 2)) {
      out.refusal = "CGAL's hole filling returned triangles that do not tile the polygon";
      return out;
    }
  }
  for (const auto& c : corners) {
    const Vec3<Exact> normal = cross(p[c[1]] - p[c[0]], p[c[2]] - p[c[0]]);
    if (sgn(dot(normal, newell)) <= 0) {
      out.triangles.clear();
      out.refusal = "no triangulation found has every triangle facing the way the polygon faces (it folds over, "
                    "crosses itself or is degenerate)";
      return out;
    }
    out.triangles.push_back({static_cast<int>(polygon[c[0]]), static_cast<int>(polygon[c[1]]),
                             static_cast<int>(polygon[c[2]])});
  }
  return out;
}

}  // namespace certgrasp::internal
