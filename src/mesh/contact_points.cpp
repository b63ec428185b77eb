#include "certgrasp/mesh/contact_points.hpp"

#include "certgrasp/errors.hpp"
#include "mesh/scaled_integer.hpp"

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

// (c-a) x (b-a) on integer coordinates, written into n.
void integer_inward_normal(const Vec3<mpz_class>& a, const Vec3<mpz_class>& b,
                           const Vec3<mpz_class>& c, Vec3<mpz_class>& u, Vec3<mpz_class>& v,
                           Vec3<mpz_class>& n) {
  for (int i = 0; i < 3; ++i) {
    mpz_sub(u[i].get_mpz_t(), c[i].get_mpz_t(), a[i].get_mpz_t());
    mpz_sub(v[i].get_mpz_t(), b[i].get_mpz_t(), a[i].get_mpz_t());
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    mpz_mul(n[i].get_mpz_t(), u[j].get_mpz_t(), v[k].get_mpz_t());
    mpz_submul(n[i].get_mpz_t(), u[k].get_mpz_t(), v[j].get_mpz_t());
  }
}

ContactPointSet<Exact> exact_points(const Mesh& mesh, PointKind kind) {
  ContactPointSet<Exact> out;
  ScaledIntegerVertices iv = scaled_integer_vertices(mesh);
  const long e = iv.exponent;
  Vec3<mpz_class> u, v, n;
  auto face_vertex = [&](std::size_t f, int k) -> const Vec3<mpz_class>& {
    return iv.coords[static_cast<std::size_t>(mesh.faces[f][k])];
  };
  if (kind == PointKind::faces) {
    out.points.resize(mesh.faces.size());
    out.normals.resize(mesh.faces.size());
    mpz_class s;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const auto &a = face_vertex(f, 0), &b = face_vertex(f, 1), &c = face_vertex(f, 2);
      for (int i = 0; i < 3; ++i) {
        mpz_add(s.get_mpz_t(), a[i].get_mpz_t(), b[i].get_mpz_t());
        mpz_add(s.get_mpz_t(), s.get_mpz_t(), c[i].get_mpz_t());
        out.points[f][i] = times_power_of_two(s, e) / Exact(3);
      }
      integer_inward_normal(a, b, c, u, v, n);
      for (int i = 0; i < 3; ++i) out.normals[f][i] = times_power_of_two(n[i], 2 * e);
    }
  } else {
    std::vector<Vec3<mpz_class>> sums(mesh.vertices.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      integer_inward_normal(face_vertex(f, 0), face_vertex(f, 1), face_vertex(f, 2), u, v, n);
      for (int k = 0; k < 3; ++k) {
        auto& acc = sums[static_cast<std::size_t>(mesh.faces[f][k])];
        for (int i = 0; i < 3; ++i) mpz_add(acc[i].get_mpz_t(), acc[i].get_mpz_t(), n[i].get_mpz_t());
      }
    }
    out.points.resize(mesh.vertices.size());
    out.normals.resize(mesh.vertices.size());
    for (std::size_t p = 0; p < mesh.vertices.size(); ++p)
      for (int i = 0; i < 3; ++i) {
        out.points[p][i] = times_power_of_two(iv.coords[p][i], e);
        out.normals[p][i] = times_power_of_two(sums[p][i], 2 * e);
      }
  }
  return out;
}

ContactPointSet<double> double_points(const Mesh& mesh, PointKind kind) {
  ContactPointSet<double> out;
  auto normal_of = [&](std::size_t f) {
    const auto& a = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][0])];
    const auto& b = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][1])];
    const auto& c = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][2])];
    return cross(c - a, b - a);
  };
  if (kind == PointKind::faces) {
    out.points.resize(mesh.faces.size());
    out.normals.resize(mesh.faces.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const auto& a = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][0])];
      const auto& b = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][1])];
      const auto& c = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][2])];
      for (int i = 0; i < 3; ++i) out.points[f][i] = (a[i] + b[i] + c[i]) / 3.0;
      out.normals[f] = normal_of(f);
    }
  } else {
    out.points = mesh.vertices;
    out.normals.assign(mesh.vertices.size(), Vec3<double>{0.0, 0.0, 0.0});
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const Vec3<double> n = normal_of(f);
      for (int k = 0; k < 3; ++k) {
        auto& acc = out.normals[static_cast<std::size_t>(mesh.faces[f][k])];
        acc = acc + n;
      }
    }
  }
  return out;
}

}  // namespace

template <class T>
ContactPointSet<T> contact_points(const Mesh& mesh, const MeshTopology& topology, PointKind kind) {
  if (kind != PointKind::faces && kind != PointKind::vertices)
    throw InputError("points", to_string(kind),
                     "a mesh's contact points are its faces or its vertices; point clouds are read "
                     "with read_point_cloud and cloud_contact_points");
  check_topology(mesh, topology);
  ContactPointSet<T> out;
  if constexpr (is_exact_v<T>)
    out = exact_points(mesh, kind);
  else
    out = double_points(mesh, kind);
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
