#pragma once
// Polygon faces of a mesh file split into triangles (internal to the library; docs/design.md
// section 1, "Polygon faces").

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "certgrasp/vec3.hpp"

namespace certgrasp::internal {

/// The triangles of one polygon face, as vertex indices of the mesh, or an explanation of why
/// the polygon is refused.
struct PolygonTriangles {
  std::vector<std::array<int, 3>> triangles;  ///< polygon.size() - 2 triangles when accepted
  std::string refusal;                        ///< empty when accepted
};

/// Splits the polygon `polygon` (indices into `vertices`, at least 3, in the file's order) into
/// triangles with CGAL's hole filling over the polygon's own vertices: no vertex is added or
/// moved. Each triangle lists its corners in the polygon's cyclic order, so it is oriented as the
/// polygon. Accepted only when every triangle faces the polygon's side, exactly: the dot product
/// of its normal with the polygon's Newell normal, computed in rationals, is positive. A polygon
/// with a repeated vertex, or one that no triangulation covers that way (a fold, a bow tie, all
/// corners on a line), is refused.
PolygonTriangles triangulate_polygon(const std::vector<Vec3<double>>& vertices, const std::vector<std::size_t>& polygon);

}  // namespace certgrasp::internal
