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
  const ContactPointSet<Exact>& exact_points() const { return exact_points_; }
  const ContactPointSet<Float>& float_points() const { return float_points_; }
  std::size_t num_points() const { return exact_points_.size(); }
  /// The neighbours of point i, ascending, without i (a view of row i of the CSR neighbour
  /// arrays of exact_points(): points sharing an edge for meshes, the symmetric k-nearest-
  /// neighbour graph for clouds). Requires 0 <= i < num_points().
  std::span<const int> neighbours(int i) const {
    const auto& p = exact_points_;
    return {p.neighbours.data() + p.neighbour_offsets[i], p.neighbours.data() + p.neighbour_offsets[i + 1]};
  }
  /// True when point i can be a contact: its exact normal is not the zero vector (false for a
  /// zero-area face or a vertex no face uses). Requires 0 <= i < num_points().
  bool usable(int i) const { return !is_zero(exact_points_.normals[i]); }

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
  /// The contact at one point (no validation beyond the range check).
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
  ContactPointSet<Exact> exact_points_;
  ContactPointSet<Float> float_points_;
  Vec3<Exact> center_{0, 0, 0};
  bool center_given_ = false;
  Exact rho_ = 1;
  std::vector<std::string> notes_;
};

}  // namespace certgrasp
