#pragma once
/// @file
/// Primitive wrenches of a grasp (docs/design.md sections 1-2): for each contact point p with inward
/// normal N (not unit), the model's primitive forces f and torsions tau about n, mapped to
/// w = (f, ((p - c) x f + tau n_hat) / rho).
///
/// Exact mode certifies the generator (docs/design.md section 2): n_hat is replaced by q N with a
/// rational q proven <= 1/|N| (inner) or >= 1/|N| (outer); tangents q1 (N x a), q2 (N x (N x a))
/// are exactly orthogonal to N with norms proven <= 1 (inner) or >= q|N| (outer); the inner radius
/// factor lambda satisfies lambda^2 <= q^2 |N|^2. Every primitive is then re-checked against the
/// model's inequality about the exact normal with squared rational tests.

#include <vector>

#include "certgrasp/contact/contact.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/vec3.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

/// Per-contact report of the certified generator (exact mode).
struct GeneratorReport {
  /// For each contact, the factor actually applied to mu: lambda (inner, <= 1, about 1 - 1e-16)
  /// or the model's growth factor Lambda (outer, >= 1/cos(pi/m) for the cone).
  std::vector<Exact> mu_scale;
  /// mu times the worst (smallest for inner, largest for outer) scale: the effective mu.
  Exact mu_effective;
};

/// The primitive force/torsion pairs of one contact: force f (3), torsion factor t such that the
/// torsion vector is t N (a rational multiple of the exact normal). Shape: primitives x (3 + 1).
template <class T>
struct ContactPrimitives {
  std::vector<Vec3<T>> forces;
  std::vector<T> torsion;  ///< torsion vector = torsion[j] * N
  Exact mu_scale = 1;      ///< exact mode only
};

/// The model's primitives at one contact (independent of position): eq. 1 (hard), eq. 7 (SFL) or
/// eq. 6 (SFE) in the certified local frame of `normal` (inward, any positive length).
/// Throws GeometryError if N is zero.
template <class T>
ContactPrimitives<T> contact_primitives(const Vec3<T>& normal, const ContactModel& model);

/// Appends the wrenches w = (f, ((p - c) x f + tau) / rho) of one contact to `out` under contact
/// index `contact_index` (docs/design.md section 1; paper eq. 2).
template <class T>
void append_contact_wrenches(const Contact<T>& contact, const ContactPrimitives<T>& prims,
                             const TorqueFrame<T>& frame, int contact_index, WrenchSet<T>& out);

/// All primitive wrenches W of a grasp (total primitives x 6, grouped by contact in order): the
/// generating set whose convex hull is the grasp wrench space of eq. 2. `report` (exact mode)
/// receives the certified mu scale per contact and the effective mu. Throws GeometryError for a
/// zero normal.
template <class T>
WrenchSet<T> primitive_wrenches(const std::vector<Contact<T>>& contacts, const ContactModel& model,
                                const TorqueFrame<T>& frame, GeneratorReport* report = nullptr);

/// Exact containment check of one force/torsion primitive in the model's ideal set about the
/// exact normal N: inner = inside the set with f.n_hat <= 1. Used by the generator's self-check
/// and by tests.
bool primitive_inside_ideal_set(const Vec3<Exact>& normal, const Vec3<Exact>& force,
                                const Exact& torsion_factor, const ContactModel& model);

}  // namespace certgrasp
