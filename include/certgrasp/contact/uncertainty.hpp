#pragma once
/// @file
/// Friction and normal-direction uncertainty as pseudo friction coefficients (paper eqs. 3, 12,
/// 13; docs/design.md section 7), with certified rational bounds.

#include <optional>
#include <string>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/contact/contact_model.hpp"

namespace certgrasp {

/// The uncertainty a user declares. kappa >= 1 (friction reduction, eq. 3), theta >= 0 (degrees,
/// half-angle of the cone of possible normals, eqs. 12-13), dp >= 0 (radius of the ball of
/// possible contact positions, mesh units, eqs. 8-11).
struct Uncertainty {
  Exact kappa = 1;
  Exact theta_degrees = 0;
  Exact dp = 0;
  bool any() const { return kappa != 1 || sgn(theta_degrees) != 0 || sgn(dp) != 0; }
  bool friction_changes() const { return kappa != 1 || sgn(theta_degrees) != 0; }
  /// Throws InputError for kappa < 1, theta < 0 or theta >= 90, dp < 0.
  void validate() const;
};

/// A rational upper bound of tan(theta) for theta in degrees, 0 <= theta < 90, proven with
/// alternating-series bounds of sin and cos and a rational upper bound of pi (relative error
/// below 1e-25).
Exact tan_degrees_upper(const Exact& theta_degrees);
/// A rational lower bound of tan(theta), same method.
Exact tan_degrees_lower(const Exact& theta_degrees);

/// mu_min = tan(atan(mu / kappa) - theta) as a rational provably <= the real value; nullopt
/// when theta >= atan(mu / kappa) (no friction is left, or it cannot be proven positive).
std::optional<Exact> certified_mu_min(const Exact& mu, const Uncertainty& u);

/// mu_max = tan(atan(mu) + theta) as a rational provably >= the real value (maximal regions are
/// not certified; the bound only makes them no smaller); nullopt when atan(mu) + theta >= 90 deg.
std::optional<Exact> mu_max_upper(const Exact& mu, const Uncertainty& u);

/// The force scale of the minimal model under normal uncertainty theta (docs/design.md section 7,
/// proof P7): a rational s, 0 < s <= 1, with s <= cos(beta) / cos(max(beta - theta, 0)) where
/// beta = atan(mu_min), proven exactly. Then a primitive f = h n_hat + t (h <= 1, |t| <= mu_min h)
/// scaled by s satisfies s f.n' <= 1 for every unit n' within theta of n_hat. s = 1 for theta = 0.
Exact normal_cone_force_scale(const Exact& mu_min, const Exact& theta_degrees);

/// Rational bounds cos_lower <= cos(theta) and sin_upper >= sin(theta) for theta in degrees,
/// 0 <= theta < 90 (docs/design.md P7.1); cos_lower > 0 is proven. Throws InputError outside the
/// range or when cos_lower cannot be proven positive.
struct NormalConeBounds {
  Exact cos_lower, sin_upper;
};
NormalConeBounds normal_cone_bounds(const Exact& theta_degrees);

/// The certified model of minimal regions and of a single grasp's quality under uncertainty u
/// (docs/design.md section 7): the nominal (inner) model with mu_min, and under theta > 0 also the
/// force scale of normal_cone_force_scale and, for SFL and SFE, the force primitives only
/// (ContactModel::force_only). Its primitives lie in the true contact set, truncated at f.n' <= 1,
/// of every normal n' within theta and every friction >= mu / kappa. nullopt when no friction is
/// left (certified_mu_min is nullopt) and, for the frictionless model, under theta > 0 (no force
/// lies along every admissible normal; docs/design.md P7.5). A frictionless model is its own
/// minimal model without theta (kappa changes nothing). Throws InputError for an outer model
/// when u changes the friction.
std::optional<ContactModel> minimal_model(const ContactModel& nominal, const Uncertainty& u);

}  // namespace certgrasp
