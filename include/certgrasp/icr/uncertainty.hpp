#pragma once
// Friction and normal-direction uncertainty as pseudo friction coefficients (paper eqs. 3, 12,
// 13; design.md section 4), with certified rational bounds.

#include <optional>
#include <string>

#include "certgrasp/arithmetic.hpp"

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

}  // namespace certgrasp
