#pragma once
/// @file
/// Candidate contact points on a mesh with their inward normals and neighbourhoods
/// (docs/design.md section 1): face centroids (the default) or mesh vertices. Point clouds build the
/// same structure in certgrasp/mesh/point_cloud.hpp (kind `cloud`).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/enum_names.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// Which mesh elements are contact points.
enum class PointKind {
  faces,    ///< face centroids with exact inward face normals; neighbours share an edge
  vertices, ///< mesh vertices with area-weighted normals (an estimate); neighbours share an edge
  cloud     ///< points of a point cloud with the file's normals (estimates); neighbours by
            ///< k nearest neighbours (cloud_contact_points in point_cloud.hpp, not contact_points)
};

/// Names "faces", "vertices" and "cloud" (to_string(PointKind)); meshes give the first two.
template <>
struct EnumNames<PointKind> {
  static constexpr std::string_view field = "points";
  static constexpr std::string_view expected = "expected 'faces' or 'vertices' (or 'cloud')";
  static constexpr std::array<EnumName<PointKind>, 3> names{{
      {PointKind::faces, "faces"}, {PointKind::vertices, "vertices"}, {PointKind::cloud, "cloud"}}};
};
/// Parses "faces", "vertices" or "cloud"; throws InputError otherwise.
inline PointKind parse_point_kind(std::string_view text) { return parse_enum<PointKind>(text); }

/// The contact points of a mesh. Point i is points[i] (file units) with normal normals[i].
template <class T>
struct ContactPointSet {
  PointKind kind = PointKind::faces;
  std::vector<Vec3<T>> points;
  /// Inward, NOT unit. Faces: (c-a) x (b-a), |n| = twice the face area. Vertices: the sum of the
  /// incident faces' inward normals. Cloud: the file's normal, oriented inward, never zero.
  /// A zero vector marks a degenerate point (zero area or no incident face): callers must check
  /// (see is_zero).
  std::vector<Vec3<T>> normals;
  /// True when normals[i] is the surface normal itself (faces), false when it is an estimate
  /// (vertices, cloud). For T = double the values are rounded either way.
  bool exact_normals = true;
  /// CSR: the neighbours of point i are neighbours[neighbour_offsets[i] .. neighbour_offsets[i+1]),
  /// ascending. Size of neighbour_offsets: size() + 1.
  std::vector<int> neighbour_offsets, neighbours;

  std::size_t size() const { return points.size(); }
  int num_neighbours(int i) const { return neighbour_offsets[i + 1] - neighbour_offsets[i]; }
};

/// Builds the contact points of `mesh` (whose topology is `topology = mesh_topology(mesh)`).
/// T = Exact: exact rationals from the double coordinates. T = double: computed in double.
/// Throws InputError for kind == cloud (a mesh is not a point cloud; see point_cloud.hpp).
/// Explicitly instantiated for Exact and double.
template <class T>
ContactPointSet<T> contact_points(const Mesh& mesh, const MeshTopology& topology, PointKind kind);

/// True when all three components are zero.
template <class T>
bool is_zero(const Vec3<T>& v) {
  return sign_of(v[0]) == 0 && sign_of(v[1]) == 0 && sign_of(v[2]) == 0;
}

}  // namespace certgrasp
