#pragma once
// The geometry of a mesh's contact points (docs/design.md section 1), written once over the
// number type S: face centroids (a + b + c) / 3, inward face normals (c - a) x (b - a), vertex
// normals as the sum of the incident faces' normals. The inputs are the mesh's doubles, which
// every S holds exactly, so S = Exact gives the exact values, S = double the rounded ones and an
// interval type (under CGAL::Protect_FPU_rounding) enclosures of the exact values. The object
// model keeps only the doubles and recomputes the rationals of a point when they are asked for.

#include <cstddef>
#include <span>
#include <vector>

#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/vec3.hpp"

namespace certgrasp::internal {

template <class S>
Vec3<S> to_scalar(const Vec3<double>& v) {
  return {S(v[0]), S(v[1]), S(v[2])};
}

/// (c - a) x (b - a) of face f: inward for an outward-oriented face, |n| = twice its area.
template <class S>
Vec3<S> face_normal(const Mesh& mesh, std::size_t f) {
  const auto& t = mesh.faces[f];
  const Vec3<S> a = to_scalar<S>(mesh.vertices[static_cast<std::size_t>(t[0])]);
  const Vec3<S> b = to_scalar<S>(mesh.vertices[static_cast<std::size_t>(t[1])]);
  const Vec3<S> c = to_scalar<S>(mesh.vertices[static_cast<std::size_t>(t[2])]);
  return cross(c - a, b - a);
}

/// (a + b + c) / 3 of face f.
template <class S>
Vec3<S> face_centroid(const Mesh& mesh, std::size_t f) {
  const auto& t = mesh.faces[f];
  Vec3<S> p;
  for (int i = 0; i < 3; ++i)
    p[i] = (S(mesh.vertices[static_cast<std::size_t>(t[0])][i]) + S(mesh.vertices[static_cast<std::size_t>(t[1])][i]) +
            S(mesh.vertices[static_cast<std::size_t>(t[2])][i])) /
           S(3);
  return p;
}

/// CSR of the faces around each vertex: vertex v's faces are faces[offsets[v] .. offsets[v+1]),
/// ascending (a face naming v twice is listed twice). Vertex indices must be in range.
void vertex_faces(const Mesh& mesh, std::vector<int>& offsets, std::vector<int>& faces);

/// The sum of the normals of `faces` (the faces around a vertex, ascending), from zero.
template <class S>
Vec3<S> vertex_normal(const Mesh& mesh, std::span<const int> faces) {
  Vec3<S> n{S(0), S(0), S(0)};
  for (const int f : faces) n = n + face_normal<S>(mesh, static_cast<std::size_t>(f));
  return n;
}

}  // namespace certgrasp::internal
