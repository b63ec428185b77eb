#pragma once
/// @file
/// From positions to contact indices: the object's usable contact point nearest to each query
/// point, for grasps that come as positions (another planner, a camera) rather than indices.

#include <vector>

#include "certgrasp/grasp_object.hpp"
#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// For each query (mesh units), the index of the usable contact point of `object` nearest to it:
/// for face points the face whose triangle is closest to the query (CGAL's AABB tree), for
/// vertex and cloud points the nearest point (CGAL's k-d tree). Distances are computed in double:
/// a helper for choosing indices, not a certified claim (the quality of the chosen indices is).
/// Throws InputError for a query that is not finite (naming it) and GeometryError when the
/// object has no usable point.
std::vector<int> nearest_points(const GraspObject& object, const std::vector<Vec3<double>>& queries);

}  // namespace certgrasp
