#pragma once
// The k-nearest-neighbour graph of a point cloud's contact points (cloud_contact_points in
// certgrasp/mesh/point_cloud.hpp documents its properties); internal to the library.

#include <vector>

#include "certgrasp/vec3.hpp"

namespace certgrasp::internal {

/// The symmetric k-nearest-neighbour graph of `pts` as sorted CSR: i ~ j iff j is among the k
/// nearest points of i or i among the k nearest of j (CGAL's Orthogonal_k_neighbor_search on a
/// Kd_tree, exact search in double). Row i, adjacency[offsets[i] .. offsets[i+1]), is
/// ascending, without repetitions and without i. Requires 1 <= k < pts.size().
void knn_graph(const std::vector<Vec3<double>>& pts, int k, std::vector<int>& offsets, std::vector<int>& adjacency);

}  // namespace certgrasp::internal
