#pragma once
/// @file
/// A triangle mesh as read from a file (docs/design.md section 1) and its edge topology.
///
/// Vertex coordinates are doubles and are exact rationals from there on: nothing in certgrasp
/// perturbs them. Faces are index triples into `vertices`; a face (a, b, c) is counter-clockwise
/// seen from outside when the mesh is outward oriented, so its inward normal is (c-a) x (b-a).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <gmpxx.h>

#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// A triangle soup with shared vertices. Units are those of the file (usually metres or mm).
struct Mesh {
  std::vector<Vec3<double>> vertices;     ///< finite coordinates, one entry per vertex
  std::vector<std::array<int, 3>> faces;  ///< vertex indices, each in [0, vertices.size())
  std::vector<std::string> notes;         ///< repairs done, human readable, in order
  /// For each face, the index of the file's face it comes from when the file had polygon faces
  /// (split into triangles on reading); empty when every face of the file was a triangle.
  std::vector<int> source_faces;

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_faces() const { return faces.size(); }
};

/// Edge adjacency of a mesh. An (undirected) edge is a pair of distinct vertices that are
/// consecutive in some face. Faces with a repeated vertex index (e.g. (a, a, b), zero area)
/// contribute no edges and have no neighbours; they are counted in `repeated_vertex_faces`.
struct MeshTopology {
  /// CSR: the faces sharing an edge with face f are
  /// face_neighbours[face_neighbour_offsets[f] .. face_neighbour_offsets[f+1]), ascending,
  /// without repetitions and without f itself. Size of offsets: num_faces + 1.
  std::vector<int> face_neighbour_offsets, face_neighbours;
  /// CSR: the vertices sharing an edge with vertex v, ascending, without repetitions.
  /// Size of offsets: num_vertices + 1.
  std::vector<int> vertex_neighbour_offsets, vertex_neighbours;
  std::size_t num_edges = 0;           ///< distinct undirected edges
  std::size_t boundary_edges = 0;      ///< edges used by exactly one face
  std::size_t non_manifold_edges = 0;  ///< edges used by three or more faces
  /// Edges used by two or more faces that are not traversed equally often in both directions
  /// (for a manifold edge: both faces traverse it the same way).
  std::size_t inconsistent_edges = 0;
  std::size_t repeated_vertex_faces = 0;  ///< faces skipped because two indices coincide

  /// Every edge is shared by exactly two faces (watertight 2-manifold edges).
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  /// Every edge shared by several faces is traversed equally often in both directions.
  bool consistently_oriented() const { return inconsistent_edges == 0; }

  int num_face_neighbours(int f) const {
    return face_neighbour_offsets[f + 1] - face_neighbour_offsets[f];
  }
  int num_vertex_neighbours(int v) const {
    return vertex_neighbour_offsets[v + 1] - vertex_neighbour_offsets[v];
  }
};

/// Builds the edge topology. O(F log F). Requires valid face indices (as read_mesh guarantees);
/// throws InputError if a face index is out of range.
MeshTopology mesh_topology(const Mesh& mesh);

}  // namespace certgrasp
