#pragma once
// The primitive generator of docs/design.md section 2, written once over the number type.
//
// generate_primitives<P> holds the formulas (normal scaled to max |N_i| = 1, q N, the tangents
// q_i T_i, the radius factor, the sphere points, the force scale). The policy P says only what
// differs between number types:
//   ExactRoots     rationals; every root is a certified double on a proven side (arithmetic.hpp),
//                  the frame bounds and every inner primitive are re-checked exactly;
//   FloatRoots     doubles with plain roots, taken as exact (h = 1, lambda = 1): no certificate;
//   IntervalRoots  CGAL::Interval_nt enclosures of the ExactRoots values: each certified root is
//                  enclosed by the real root times [1 - 2^-51, 1] or [1, 1 + 2^-51] (lemma of
//                  docs/design.md section 5, P5.6), so every interval contains the exact path's
//                  rational, and a choice the intervals cannot certify (the smallest axis)
//                  gives no answer.
// The exact and float results are what the public contact_primitives<Exact|Float> return; the
// interval results are region growing's filter (src/icr/region_growing.cpp).

#include <CGAL/Interval_nt.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/vec3.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp::internal {

using Interval = CGAL::Interval_nt<false>;

/// [round_down(q), round_up(q)]. Must run outside CGAL::Protect_FPU_rounding.
Interval enclose(const Exact& q);

/// Rationals; certified directed roots; exact self-checks.
struct ExactRoots {
  using Scalar = Exact;
  static constexpr bool proves = true;
  static Exact constant(const Exact& q) { return q; }
  /// 1 / max_i |N_i|; throws GeometryError for a zero normal.
  static std::optional<Exact> range_factor(const Vec3<Exact>& normal);
  static std::optional<int> smallest_axis(const Vec3<Exact>& N);
  static Exact height_squared(const Exact& q, const Exact& s) { return q * q * s; }
  static Exact sqrt_down(const Exact& x) { return certgrasp::sqrt_down(x); }
  static Exact sqrt_up(const Exact& x) { return certgrasp::sqrt_up(x); }
  static Exact inv_sqrt_down(const Exact& x) { return certgrasp::inv_sqrt_down(x); }
  static Exact inv_sqrt_up(const Exact& x) { return certgrasp::inv_sqrt_up(x); }
};

/// Doubles; plain roots taken as exact (h = q |N| = 1), so the normal is not rescaled.
struct FloatRoots {
  using Scalar = double;
  static constexpr bool proves = false;
  static double constant(const Exact& q) { return to_double(q); }
  /// 1 (doubles need no range protection here); throws GeometryError for a zero normal.
  static std::optional<double> range_factor(const Vec3<double>& normal);
  static std::optional<int> smallest_axis(const Vec3<double>& N);
  static double height_squared(double, double) { return 1.0; }
  static double sqrt_down(double x) { return std::sqrt(x); }
  static double sqrt_up(double x) { return std::sqrt(x); }
  static double inv_sqrt_down(double x) { return 1.0 / std::sqrt(x); }
  static double inv_sqrt_up(double x) { return 1.0 / std::sqrt(x); }
};

/// Enclosures of the ExactRoots values. Every call must run under CGAL::Protect_FPU_rounding.
struct IntervalRoots {
  using Scalar = Interval;
  static constexpr bool proves = false;
  /// Outside the protection (the terms are built once per model).
  static Interval constant(const Exact& q) { return enclose(q); }
  /// 1 / max_i |N_i|, or nothing when the normal may be zero.
  static std::optional<Interval> range_factor(const Vec3<Interval>& normal);
  /// The first index of the smallest |N_i| when the intervals prove it, else nothing.
  static std::optional<int> smallest_axis(const Vec3<Interval>& N);
  static Interval height_squared(const Interval& q, const Interval& s) { return CGAL::square(q) * s; }
  static Interval sqrt_down(const Interval& x) { return below(CGAL::sqrt(x)); }
  static Interval sqrt_up(const Interval& x) { return above(CGAL::sqrt(x)); }
  static Interval inv_sqrt_down(const Interval& x) { return below(1 / CGAL::sqrt(x)); }
  static Interval inv_sqrt_up(const Interval& x) { return above(1 / CGAL::sqrt(x)); }
  /// The certified rounding below (above) the real root r lies in r [1 - 2^-51, 1] (r [1, 1 + 2^-51]).
  static Interval below(const Interval& root) { return root * Interval(1 - 0x1p-51, 1); }
  static Interval above(const Interval& root) { return root * Interval(1, 1 + 0x1p-51); }
};

/// The model's constants in the number type S: built once per model (for intervals, outside the
/// rounding-mode protection).
template <class S>
struct GeneratorTerms {
  bool inner = true;
  S mu, mu_t, outer_scale, shrink;
  std::vector<std::array<S, 3>> sphere;
};

template <class P>
GeneratorTerms<typename P::Scalar> generator_terms(const ContactModel& model) {
  GeneratorTerms<typename P::Scalar> t;
  t.inner = model.linearisation() == Linearisation::inner;
  t.mu = P::constant(model.mu());
  t.mu_t = P::constant(model.mu_torsion());
  t.outer_scale = P::constant(model.outer_scale());
  t.shrink = P::constant(model.force_scale());
  for (const auto& sp : model.sphere_points())
    t.sphere.push_back({P::constant(sp[0]), P::constant(sp[1]), P::constant(sp[2])});
  return t;
}

/// One contact's primitives: forces f_j and torsion factors t_j (torsion vector t_j times the
/// given normal), and the factor applied to mu (lambda inner, Lambda outer).
template <class S>
struct GeneratedPrimitives {
  std::vector<Vec3<S>> forces;
  std::vector<S> torsion;
  S mu_scale;
};

/// The generator of docs/design.md section 2.1 (inner) / 2.2 (outer) for the inward `normal`.
/// Nothing when the policy cannot certify a choice (intervals only). Throws GeometryError for a
/// zero normal (exact, float); InternalError when an exact self-check fails.
template <class P>
std::optional<GeneratedPrimitives<typename P::Scalar>> generate_primitives(
    const Vec3<typename P::Scalar>& normal, const ContactModel& model,
    const GeneratorTerms<typename P::Scalar>& terms);

inline bool certainly_zero(const Exact& x) { return sgn(x) == 0; }
inline bool certainly_zero(double x) { return sign_of(x) == 0; }
inline bool certainly_zero(const Interval& x) { return x.inf() == 0 && x.sup() == 0; }

/// The wrench (f, (r x f + t N) / rho) of one primitive at lever arm r = p - c (docs/design.md
/// section 1, paper eq. 2).
template <class S>
Wrench<S> contact_wrench(const Vec3<S>& r, const Vec3<S>& f, const S& torsion, const Vec3<S>& normal,
                         const S& inv_rho) {
  Vec3<S> tau = cross(r, f);
  if (!certainly_zero(torsion)) tau = tau + torsion * normal;
  Wrench<S> w;
  for (int i = 0; i < 3; ++i) {
    w[i] = f[i];
    w[3 + i] = tau[i] * inv_rho;
  }
  return w;
}

}  // namespace certgrasp::internal
