#include "certgrasp/mesh/contact_points.hpp"

#include "certgrasp/errors.hpp"
#include "mesh/point_geometry.hpp"

namespace certgrasp {

namespace {

void check_topology(const Mesh& mesh, const MeshTopology& topo) {
  if (topo.face_neighbour_offsets.size() != mesh.faces.size() + 1 ||
      topo.vertex_neighbour_offsets.size() != mesh.vertices.size() + 1)
    throw InputError("topology", "", "the topology was not computed from this mesh");
  const auto nv = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] < 0 || mesh.faces[f][k] >= nv)
        throw InputError("mesh", std::to_string(mesh.faces[f][k]),
                         "face " + std::to_string(f) + " has a vertex index out of range");
}

// The points and normals of `kind` in the number type T (mesh/point_geometry.hpp).
template <class T>
ContactPointSet<T> points_in(const Mesh& mesh, PointKind kind) {
  ContactPointSet<T> out;
  if (kind == PointKind::faces) {
    out.points.resize(mesh.faces.size());
    out.normals.resize(mesh.faces.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      out.points[f] = internal::face_centroid<T>(mesh, f);
      out.normals[f] = internal::face_normal<T>(mesh, f);
    }
  } else {
    std::vector<int> offsets, faces;
    internal::vertex_faces(mesh, offsets, faces);
    out.points.resize(mesh.vertices.size());
    out.normals.resize(mesh.vertices.size());
    for (std::size_t p = 0; p < mesh.vertices.size(); ++p) {
      out.points[p] = internal::to_scalar<T>(mesh.vertices[p]);
      out.normals[p] = internal::vertex_normal<T>(
          mesh, std::span<const int>(faces.data() + offsets[p], faces.data() + offsets[p + 1]));
    }
  }
  return out;
}

}  // namespace

namespace internal {

void vertex_faces(const Mesh& mesh, std::vector<int>& offsets, std::vector<int>& faces) {
  offsets.assign(mesh.vertices.size() + 1, 0);
  for (const auto& t : mesh.faces)
    for (int k = 0; k < 3; ++k) ++offsets[static_cast<std::size_t>(t[k]) + 1];
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) offsets[v + 1] += offsets[v];
  faces.assign(static_cast<std::size_t>(offsets.back()), 0);
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh.faces[f][k])]++)] = static_cast<int>(f);
}

}  // namespace internal

template <class T>
ContactPointSet<T> contact_points(const Mesh& mesh, const MeshTopology& topology, PointKind kind) {
  if (kind != PointKind::faces && kind != PointKind::vertices)
    throw InputError("points", to_string(kind),
                     "a mesh's contact points are its faces or its vertices; point clouds are read "
                     "with read_point_cloud and cloud_contact_points");
  check_topology(mesh, topology);
  ContactPointSet<T> out;
  out = points_in<T>(mesh, kind);
  out.kind = kind;
  out.exact_normals = kind == PointKind::faces;
  if (kind == PointKind::faces) {
    out.neighbour_offsets = topology.face_neighbour_offsets;
    out.neighbours = topology.face_neighbours;
  } else {
    out.neighbour_offsets = topology.vertex_neighbour_offsets;
    out.neighbours = topology.vertex_neighbours;
  }
  return out;
}

template ContactPointSet<Exact> contact_points<Exact>(const Mesh&, const MeshTopology&, PointKind);
template ContactPointSet<double> contact_points<double>(const Mesh&, const MeshTopology&, PointKind);

}  // namespace certgrasp
