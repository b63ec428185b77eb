#pragma once
/// @file
/// Search zones of Algorithm 1 (paper step 4a, docs/design.md section 4) and the exact zone tests.
///
/// A facet k of CH(W) is a . x = b with a pointing out of the hull; its zone half-space is
/// H_k = {x : a . x > Q_r |a|}, decided without roots as a . x > 0 and (a . x)^2 > Q_r^2 |a|^2.
/// Under position uncertainty dp the robust half-space is
/// {x : a . x - (dp |f| / rho) |a_tau| > Q_r |a|}, f the force part of x and a_tau the torque part
/// of a, decided exactly as A > sqrt(X) + sqrt(Y) <=> A > 0, D = A^2 - X - Y > 0, D^2 > 4 X Y.
/// The `lp` rule asks for a convex combination of the point's wrenches in each primitive zone, an
/// exact LP against rational upper bounds of the thresholds (docs/design.md P4.7).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/enum_names.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/quality/task_wrench_space.hpp"
#include "certgrasp/run_control.hpp"
#include "certgrasp/vec3.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

enum class InclusionRule {
  primitive,  ///< every primitive zone S_ij holds a wrench of the point (default, larger regions)
  paper,      ///< one wrench of the point in S_i = intersection of H_k over F(i) (Algorithm 1, 4d)
  lp          ///< every S_ij holds a convex combination of the point's wrenches (exact LP, P4.7)
};
/// Names "primitive", "paper" and "lp" (to_string(InclusionRule)).
template <>
struct EnumNames<InclusionRule> {
  static constexpr std::string_view field = "rule";
  static constexpr std::array<EnumName<InclusionRule>, 3> names{{
      {InclusionRule::primitive, "primitive"}, {InclusionRule::paper, "paper"}, {InclusionRule::lp, "lp"}}};
};
/// Parses "primitive", "paper" or "lp"; throws InputError otherwise.
inline InclusionRule parse_inclusion_rule(std::string_view text) { return parse_enum<InclusionRule>(text); }

/// The zones of one contact i: F(i) as indices into SearchZones::facets, and one primitive zone
/// per primitive wrench of contact i on the hull boundary, as indices into `facets` (local).
struct ContactZones {
  std::vector<int> facets;
  std::vector<std::vector<int>> primitive_zones;
  std::vector<int> zone_primitive;  ///< the primitive j (0-based within the contact) of each zone
};

/// Precomputed per-facet data for the zone tests. Shape: facets x 6.
template <class T>
struct ZoneFacet {
  Wrench<T> normal;   ///< a (exact: integers; float: unit)
  T offset;           ///< b
  T threshold;        ///< exact: Q_r^2 |a|^2; float: Q_r |a|
  T torque_norm_sq;   ///< |a_tau|^2
  /// Task wrench space (P4.9): the test is a.x - shift > sqrt(threshold); 0 otherwise.
  T shift = T(0);
  /// Rule lp only: exact, a rational upper bound t >= Q_r |a| (t^2 >= Q_r^2 |a|^2, P4.8); float, Q_r |a|.
  T lp_threshold = T(0);
  /// Exact mode only, a semi-static filter in front of the exact test: a scaled by a power of
  /// two 2^-e so that |a_i| <= 1, rounded to double, and sqrt(Q_r^2 |a|^2 2^-2e) rounded.
  std::array<double, 6> filter_normal{};
  double filter_threshold = 0;       ///< Q_r^2 |a|^2 2^-2e, within one ulp (when filter_usable)
  double filter_root_threshold = 0;
  bool filter_usable = false;
};

/// Normal uncertainty for frictionless contacts (docs/design.md P7.5): c <= cos(theta) and
/// s >= sin(theta) (exact: proven rational bounds; float: the doubles).
template <class T>
struct NormalCone {
  T cos_lower, sin_upper;
};

template <class T>
struct SearchZones {
  std::vector<ZoneFacet<T>> facets;   ///< all hull facets (the global list)
  std::vector<ContactZones> contacts; ///< in grasp order
  Exact qr_squared;                   ///< Q_r^2 (float mode: the rational of the double)
  InclusionRule rule = InclusionRule::primitive;
  /// Position uncertainty: the robust test uses c = (dp / rho)^2 (exact) or dp / rho (float).
  T position_term = T(0);
  bool robust() const { return sign_of(position_term) != 0; }
  /// Exact mode only: the double and interval filters answer first (Arithmetic::filtered);
  /// false decides every zone test in rationals (Arithmetic::exact). The same regions.
  bool use_filters = false;
  /// Set for frictionless contacts under normal uncertainty: a point passes when its unit force
  /// along EVERY normal within theta of its own lies in the zone (in_zone_for_every_normal).
  std::optional<NormalCone<T>> normal_cone;
  /// Zones of a task wrench space T (h_T(a) instead of Q_r |a|): decided in rationals only.
  bool task = false;
};

/// Builds the zones from the hull of the starting grasp's wrenches `w`.
/// qr: Q_r^2 (exact) and Q_r as a double (float mode uses the double). dp_over_rho: dp / rho.
/// `control` is polled per facet: throws Cancelled when its token asks.
template <class T>
SearchZones<T> search_zones(const ConvexHull<T>& hull, const WrenchSet<T>& w, const Exact& qr_squared,
                            InclusionRule rule, const Exact& dp_over_rho = Exact(0), const RunControl& control = {});

/// Replaces the thresholds Q_r |a| by the support function h_T(a) of a task wrench space
/// (docs/design.md section 4.3): exact, shift and threshold as in task_threshold, lp thresholds
/// shift + an upper bound of the root; float, threshold = h_T(a) in double.
template <class T>
void use_task_wrench_space(SearchZones<T>& z, const TaskWrenchSpace& task);

/// The first facet k with h_T(a_k) > b_k (T not inside the start hull), -1 when T ⊆ CH(W).
template <class T>
int facet_excluding_task(const SearchZones<T>& z);

/// Counts of zone tests (exact mode: how many the double filter could not decide).
struct ZoneTestCounters {
  std::size_t tests = 0;
  std::size_t exact_fallbacks = 0;
  std::size_t lps = 0;  ///< rule lp: zones neither served by one wrench nor refused by one facet
};

/// Whether wrench x lies in the (robust) half-space of facet k. Exact mode decides exactly
/// (the filter, when used, only answers when its error bound proves the sign).
template <class T>
bool in_zone_halfspace(const SearchZones<T>& z, int facet, const Wrench<T>& x,
                       ZoneTestCounters* counters = nullptr);

/// Whether the wrench (n', lever x n') lies in the (robust) half-space of facet k for every unit
/// n' within z.normal_cone of the direction of N (docs/design.md P7.5): with g = a_f + a_tau x
/// lever, cos_lower (N.g) > sin_upper sqrt(|g|^2 |N|^2 - (N.g)^2) + |N| (Q_r |a| + (dp/rho) |a_tau|),
/// the last sum bounded by sqrt(2 (Q_r^2 |a|^2 + (dp/rho)^2 |a_tau|^2)) when dp > 0. lever = (p - c)/rho.
template <class T>
bool in_zone_for_every_normal(const SearchZones<T>& z, int facet, const Vec3<T>& lever, const Vec3<T>& N);

/// Contact i's rule for a frictionless point under normal uncertainty: every facet of F(i) passes
/// in_zone_for_every_normal (a frictionless contact has one primitive, so both rules ask this).
template <class T>
bool passes_rule_for_every_normal(const SearchZones<T>& z, int contact, const Vec3<T>& lever, const Vec3<T>& N);

/// Whether a point whose primitive wrenches are `point_wrenches` passes the rule for contact i.
/// Rule lp: each primitive zone is served by one wrench (the primitive test), refused when one of
/// its facets has every wrench outside, and otherwise decided by the exact LP (P4.7).
template <class T>
bool passes_rule(const SearchZones<T>& z, int contact, const std::vector<Wrench<T>>& point_wrenches,
                 ZoneTestCounters* counters = nullptr);

}  // namespace certgrasp
