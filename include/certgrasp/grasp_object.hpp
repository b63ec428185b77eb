#pragma once
/// @file
/// The object model shared by quality, ICR and synthesis: a mesh, its contact points (faces or
/// vertices) with inward normals and neighbours, the reference point c and the torque scale rho
/// (docs/design.md section 1). Immutable once built; safe to share between threads.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "certgrasp/contact/contact.hpp"
#include "certgrasp/mesh/contact_points.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/mesh/point_cloud.hpp"

namespace certgrasp {

/// How a GraspObject is built from a mesh (docs/design.md section 1).
struct ObjectOptions {
  PointKind points = PointKind::faces;
  std::optional<Vec3<Exact>> center;  ///< required for open or inconsistently oriented meshes
  std::optional<Exact> rho;           ///< torque scale, mesh units; default 1
  bool rho_auto = false;              ///< rho = max distance from c to a vertex, rounded up
};

/// A grasped object: its contact points p_i (mesh units) with inward normals N_i, neighbours, the
/// reference point c of the torques and the torque scale rho (paper eq. 2: w = (f, (p - c) x f /
/// rho)). Built once by from_mesh or from_cloud.
class GraspObject {
public:
  /// Builds the model. Repairs it only by reorienting an inward-facing closed mesh (noted).
  /// Throws GeometryError for an open or inconsistent mesh without a centre, zero volume, or
  /// rho <= 0.
  static GraspObject from_mesh(Mesh mesh, const ObjectOptions& options = {});
  /// Builds the model of a point cloud with normals (paper: "a cloud or a mesh of points"):
  /// neighbours by k nearest neighbours, normals as given (estimates, noted), reference point the
  /// exact mean of the points unless options.center is given (a cloud has no centre of mass).
  /// options.points is ignored (the kind is `cloud`).
  static GraspObject from_cloud(const PointCloud& cloud, const CloudOptions& cloud_options,
                                const ObjectOptions& options = {});

  /// The mesh; for a point cloud, its points as vertices and no faces.
  const Mesh& mesh() const { return mesh_; }
  const MeshTopology& topology() const { return topology_; }
  PointKind point_kind() const { return kind_; }
  /// The points in double (points rounded, normals rounded; the neighbour arrays). The model
  /// keeps no rationals per point: contact<Exact>(i) recomputes point i exactly from the mesh's
  /// (or cloud's) doubles when asked, so memory per point is that of the doubles.
  const ContactPointSet<Float>& float_points() const { return float_points_; }
  std::size_t num_points() const { return float_points_.size(); }
  /// True when normals are the surface normals themselves (faces), false for estimates
  /// (vertices, cloud).
  bool exact_normals() const { return float_points_.exact_normals; }
  /// The neighbours of point i, ascending, without i (a view of row i of the CSR neighbour
  /// arrays: points sharing an edge for meshes, the symmetric k-nearest-neighbour graph for
  /// clouds). Requires 0 <= i < num_points().
  std::span<const int> neighbours(int i) const {
    const auto& p = float_points_;
    return {p.neighbours.data() + p.neighbour_offsets[i], p.neighbours.data() + p.neighbour_offsets[i + 1]};
  }
  /// True when point i can be a contact: its exact normal is not the zero vector (false for a
  /// zero-area face or a vertex no face uses; decided exactly when the object is built).
  /// Requires 0 <= i < num_points().
  bool usable(int i) const { return usable_[static_cast<std::size_t>(i)] != 0; }

  const Vec3<Exact>& center() const { return center_; }
  bool center_given() const { return center_given_; }
  const Exact& rho() const { return rho_; }
  /// Human-readable notes: repairs done, estimates used (vertex normals are not exact).
  const std::vector<std::string>& notes() const { return notes_; }

  /// Contacts at the given point indices. Throws InputError for an index out of range, a
  /// duplicate index, or a point with a zero normal (degenerate face).
  /// (Contact = exact or double point and inward normal; T = Exact or Float.)
  template <class T>
  std::vector<Contact<T>> contacts(const std::vector<int>& indices) const;
  /// The contact at one point (no validation beyond the range check). T = Float: the stored
  /// doubles. T = Exact: computed from the doubles on each call (centroid (a + b + c) / 3 and
  /// (c - a) x (b - a) of the face, the vertex, or the cloud's values). Also instantiated, for
  /// the library's filters, for CGAL::Interval_nt<false>: enclosures of the exact values, to be
  /// called under CGAL::Protect_FPU_rounding.
  template <class T>
  Contact<T> contact(int index) const;
  /// The reference point c and torque scale rho, converted to T.
  template <class T>
  TorqueFrame<T> torque_frame() const;

private:
  GraspObject() = default;
  void set_rho(const ObjectOptions& options);
  Mesh mesh_;
  MeshTopology topology_;
  PointKind kind_ = PointKind::faces;
  /// The normal of point i in T (as contact<T>, without the point).
  template <class T>
  Vec3<T> normal_in(int index) const;
  /// The exact test of usable() for every point, through an interval filter.
  void find_usable_points();
  ContactPointSet<Float> float_points_;
  std::vector<unsigned char> usable_;
  /// Vertex points: the faces around each vertex (CSR), for the exact vertex normals.
  std::vector<int> vertex_face_offsets_, vertex_faces_;
  Vec3<Exact> center_{0, 0, 0};
  bool center_given_ = false;
  Exact rho_ = 1;
  std::vector<std::string> notes_;
};

}  // namespace certgrasp
