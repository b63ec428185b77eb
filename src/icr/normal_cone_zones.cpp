// Zone tests of a frictionless contact whose normal is known only within a cone (docs/design.md
// section 7, P7.5). The contact applies its force along the TRUE unit normal n', unknown within
// theta of the nominal direction, so no fixed wrench is certified; instead the zone half-space is
// required for the whole image of the cone, bounded below in closed form and decided without roots.
#include <cmath>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/search_zones.hpp"
#include "icr/root_free.hpp"

namespace certgrasp {

namespace {

using internal::exceeds_sum_of_roots;
bool exceeds_sum_of_roots(double A, double X, double Y) { return A > std::sqrt(X) + std::sqrt(Y); }

}  // namespace

template <class T>
bool in_zone_for_every_normal(const SearchZones<T>& z, int facet, const Vec3<T>& lever, const Vec3<T>& N) {
  CERTGRASP_ASSERT(z.normal_cone.has_value(), "normal-cone zone test without a cone");
  const ZoneFacet<T>& f = z.facets[facet];
  const Vec3<T> a_force{f.normal[0], f.normal[1], f.normal[2]};
  const Vec3<T> a_torque{f.normal[3], f.normal[4], f.normal[5]};
  // a . (n', lever x n') = n' . g (triple product).
  const Vec3<T> g = a_force + cross(a_torque, lever);
  const T Ng = dot(N, g);
  const T N2 = squared_norm(N);
  const T A = z.normal_cone->cos_lower * Ng;
  // |N|^2 |g_perp|^2, non-negative by Cauchy-Schwarz (exactly in rationals).
  T perp = squared_norm(g) * N2 - Ng * Ng;
  if constexpr (is_exact_v<T>) {
    CERTGRASP_ASSERT(sgn(perp) >= 0, "Cauchy-Schwarz: |N|^2 |g|^2 >= (N.g)^2");
  } else if (perp < 0) {
    perp = 0;  // rounding
  }
  const T X = z.normal_cone->sin_upper * z.normal_cone->sin_upper * perp;
  T Y;
  if constexpr (is_exact_v<T>) {
    // threshold = Q_r^2 |a|^2, position_term = (dp/rho)^2.
    Y = z.robust() ? T(2 * N2 * (f.threshold + z.position_term * f.torque_norm_sq)) : T(N2 * f.threshold);
  } else {
    // threshold = Q_r |a|, position_term = dp/rho.
    const double t = f.threshold + z.position_term * std::sqrt(f.torque_norm_sq);
    Y = N2 * t * t;
  }
  return exceeds_sum_of_roots(A, X, Y);
}

template <class T>
bool passes_rule_for_every_normal(const SearchZones<T>& z, int contact, const Vec3<T>& lever, const Vec3<T>& N) {
  for (int k : z.contacts[contact].facets)
    if (!in_zone_for_every_normal(z, k, lever, N)) return false;
  return true;
}

template bool in_zone_for_every_normal<Exact>(const SearchZones<Exact>&, int, const Vec3<Exact>&, const Vec3<Exact>&);
template bool in_zone_for_every_normal<Float>(const SearchZones<Float>&, int, const Vec3<Float>&, const Vec3<Float>&);
template bool passes_rule_for_every_normal<Exact>(const SearchZones<Exact>&, int, const Vec3<Exact>&,
                                                  const Vec3<Exact>&);
template bool passes_rule_for_every_normal<Float>(const SearchZones<Float>&, int, const Vec3<Float>&,
                                                  const Vec3<Float>&);

}  // namespace certgrasp
