#include "certgrasp/grasp_object.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <set>
#include <type_traits>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mass_properties.hpp"
#include "mesh/point_geometry.hpp"

namespace certgrasp {

GraspObject GraspObject::from_mesh(Mesh mesh, const ObjectOptions& options) {
  GraspObject g;
  if (options.points == PointKind::cloud)
    throw InputError("points", "cloud", "a mesh gives 'faces' or 'vertices' points; use a cloud file for 'cloud'");
  g.kind_ = options.points;
  g.topology_ = mesh_topology(mesh);
  if (g.topology_.closed() && g.topology_.consistently_oriented()) {
    const SolidProperties solid = orient_outward(mesh, &g.topology_);
    if (!options.center) g.center_ = solid.centroid;
  } else if (!options.center) {
    throw GeometryError(
        "the mesh is open or inconsistently oriented (" +
        std::to_string(g.topology_.boundary_edges) + " boundary, " +
        std::to_string(g.topology_.non_manifold_edges) + " non-manifold, " +
        std::to_string(g.topology_.inconsistent_edges) +
        " inconsistently oriented edges): its solid centroid is undefined; give the reference point c (the object option `center`)");
  } else {
    g.notes_.push_back("mesh is open or inconsistently oriented: normals follow the file's face "
                       "order and the reference point is the given centre");
  }
  if (options.center) {
    g.center_ = *options.center;
    g.center_given_ = true;
  }
  g.mesh_ = std::move(mesh);
  for (const auto& n : g.mesh_.notes) g.notes_.push_back(n);
  g.float_points_ = contact_points<Float>(g.mesh_, g.topology_, g.kind_);
  if (g.kind_ == PointKind::vertices) internal::vertex_faces(g.mesh_, g.vertex_face_offsets_, g.vertex_faces_);
  g.find_usable_points();
  if (g.kind_ == PointKind::vertices)
    g.notes_.push_back("vertex normals are area-weighted estimates, not exact surface normals");
  g.set_rho(options);
  return g;
}

GraspObject GraspObject::from_cloud(const PointCloud& cloud, const CloudOptions& cloud_options,
                                    const ObjectOptions& options) {
  GraspObject g;
  g.kind_ = PointKind::cloud;
  g.mesh_.vertices = cloud.points;
  for (const auto& n : cloud.notes) g.notes_.push_back(n);
  g.float_points_ = cloud_contact_points<Float>(cloud, cloud_options, &g.notes_);
  g.find_usable_points();
  if (options.center) {
    g.center_ = *options.center;
    g.center_given_ = true;
  } else {
    g.center_ = cloud_centroid(cloud);
    g.notes_.push_back("reference point: the exact mean of the cloud's points (a cloud has no centre "
                       "of mass; the object option `center` chooses another)");
  }
  g.set_rho(options);
  return g;
}

void GraspObject::set_rho(const ObjectOptions& options) {
  if (options.rho_auto) {
    rho_ = auto_rho(mesh_, center_);
  } else if (options.rho) {
    rho_ = *options.rho;
  }
  if (sgn(rho_) <= 0) throw InputError("rho", to_string(rho_), "must be > 0");
}

template <class T>
Vec3<T> GraspObject::normal_in(int index) const {
  const auto i = static_cast<std::size_t>(index);
  switch (kind_) {
    case PointKind::faces:
      return internal::face_normal<T>(mesh_, i);
    case PointKind::vertices:
      return internal::vertex_normal<T>(
          mesh_, std::span<const int>(vertex_faces_.data() + vertex_face_offsets_[i],
                                      vertex_faces_.data() + vertex_face_offsets_[i + 1]));
    case PointKind::cloud:
      break;
  }
  return internal::to_scalar<T>(float_points_.normals[i]);
}

void GraspObject::find_usable_points() {
  using Interval = CGAL::Interval_nt<false>;
  usable_.assign(num_points(), 0);
  std::vector<int> unsure;
  {
    CGAL::Protect_FPU_rounding<true> upward;
    for (std::size_t i = 0; i < usable_.size(); ++i) {
      const Vec3<Interval> n = normal_in<Interval>(static_cast<int>(i));
      if (std::any_of(n.begin(), n.end(), [](const Interval& x) { return x.inf() > 0 || x.sup() < 0; }))
        usable_[i] = 1;
      else
        unsure.push_back(static_cast<int>(i));
    }
  }
  for (const int i : unsure) usable_[static_cast<std::size_t>(i)] = is_zero(normal_in<Exact>(i)) ? 0 : 1;
}

template <class T>
Contact<T> GraspObject::contact(int index) const {
  if (index < 0 || static_cast<std::size_t>(index) >= num_points())
    throw InputError("contacts", std::to_string(index),
                     "index out of range (the object has " + std::to_string(num_points()) + " " +
                         to_string(kind_) + ")");
  const auto i = static_cast<std::size_t>(index);
  if constexpr (std::is_same_v<T, Float>) {
    return {float_points_.points[i], float_points_.normals[i]};
  } else {
    if (kind_ == PointKind::faces) return {internal::face_centroid<T>(mesh_, i), normal_in<T>(index)};
    return {internal::to_scalar<T>(float_points_.points[i]), normal_in<T>(index)};
  }
}

template <class T>
std::vector<Contact<T>> GraspObject::contacts(const std::vector<int>& indices) const {
  std::set<int> seen;
  std::vector<Contact<T>> out;
  for (int i : indices) {
    if (!seen.insert(i).second) throw InputError("contacts", std::to_string(i), "duplicate contact");
    Contact<T> c = contact<T>(i);
    if (!usable(i))
      throw InputError("contacts", std::to_string(i),
                       "point has a zero normal (degenerate, zero-area face)");
    out.push_back(c);
  }
  return out;
}

template <class T>
TorqueFrame<T> GraspObject::torque_frame() const {
  return {vec3_from_exact<T>(center_), from_exact<T>(rho_)};
}

template Contact<Exact> GraspObject::contact<Exact>(int) const;
template Contact<Float> GraspObject::contact<Float>(int) const;
template Contact<CGAL::Interval_nt<false>> GraspObject::contact<CGAL::Interval_nt<false>>(int) const;
template std::vector<Contact<Exact>> GraspObject::contacts<Exact>(const std::vector<int>&) const;
template std::vector<Contact<Float>> GraspObject::contacts<Float>(const std::vector<int>&) const;
template TorqueFrame<Exact> GraspObject::torque_frame<Exact>() const;
template TorqueFrame<Float> GraspObject::torque_frame<Float>() const;

}  // namespace certgrasp
