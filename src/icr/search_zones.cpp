#include "certgrasp/icr/search_zones.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "certgrasp/errors.hpp"
#include "icr/root_free.hpp"
#include "icr/zone_lp.hpp"
#include "numeric/scaled_double.hpp"

namespace certgrasp {

template <class T>
SearchZones<T> search_zones(const ConvexHull<T>& hull, const WrenchSet<T>& w, const Exact& qr_squared,
                            InclusionRule rule, const Exact& dp_over_rho, const RunControl& control) {
  CERTGRASP_ASSERT(hull.affine_rank == 6, "search zones need a full-dimensional hull");
  SearchZones<T> z;
  z.qr_squared = qr_squared;
  z.rule = rule;
  const double qr = std::sqrt(to_double(qr_squared));
  if constexpr (is_exact_v<T>) {
    z.position_term = dp_over_rho * dp_over_rho;
  } else {
    z.position_term = to_double(dp_over_rho);
  }
  for (const auto& f : hull.facets) {
    control.check();
    ZoneFacet<T> zf;
    zf.normal = f.normal;
    zf.offset = f.offset;
    const T norm_sq = dot6(f.normal, f.normal);
    zf.torque_norm_sq = f.normal[3] * f.normal[3] + f.normal[4] * f.normal[4] + f.normal[5] * f.normal[5];
    if constexpr (is_exact_v<T>) {
      zf.threshold = qr_squared * norm_sq;
      // Filter data (numeric/scaled_double.hpp): a 2^-e with |a_i| < 1 at any bit length e,
      // the threshold Q_r^2 |a|^2 scaled by 2^-2e (degree 2); out of range: decided exactly.
      const internal::ScaledVector<6> scaled(f.normal);
      zf.filter_normal = scaled.value;
      const std::optional<double> td = internal::scaled_double(zf.threshold, 2 * scaled.bits, 2);
      zf.filter_threshold = td ? *td : 0.0;
      zf.filter_root_threshold = td ? std::sqrt(*td) : 0.0;
      zf.filter_usable = td.has_value();
      if (rule == InclusionRule::lp) zf.lp_threshold = internal::sqrt_upper_bound(zf.threshold);
    } else {
      zf.threshold = qr * std::sqrt(norm_sq);
      zf.lp_threshold = zf.threshold;
    }
    z.facets.push_back(zf);
  }
  // facets_through[k]: hull facets containing primitive wrench k.
  std::vector<std::vector<int>> facets_through(w.size());
  for (std::size_t k = 0; k < hull.facets.size(); ++k)
    for (int p : hull.facets[k].on_facet) facets_through[p].push_back(static_cast<int>(k));
  z.contacts.resize(w.num_contacts);
  std::vector<int> first_of(w.num_contacts, -1);
  for (std::size_t p = 0; p < w.size(); ++p)
    if (first_of[w.contact_of[p]] < 0) first_of[w.contact_of[p]] = static_cast<int>(p);
  for (int c = 0; c < w.num_contacts; ++c) {
    ContactZones& cz = z.contacts[c];
    std::map<int, int> local;  // global facet -> index in cz.facets
    for (std::size_t p = 0; p < w.size(); ++p) {
      if (w.contact_of[p] != c || facets_through[p].empty()) continue;
      std::vector<int> zone;
      for (int k : facets_through[p]) {
        auto [it, inserted] = local.emplace(k, static_cast<int>(cz.facets.size()));
        if (inserted) cz.facets.push_back(k);
        zone.push_back(it->second);
      }
      cz.primitive_zones.push_back(std::move(zone));
      cz.zone_primitive.push_back(static_cast<int>(p) - first_of[c]);
    }
  }
  return z;
}

namespace {

// The semi-static filter for the exact, non-robust zone test a.x > Q_r |a|, on x rounded to
// double (xd). Inputs: filter_normal = fl(a 2^-e) (numeric/scaled_double.hpp: relative error at
// most 2u, u = 2^-53, plus kScaledFlush for entries flushed to 0) and xd = fl(x) (relative error
// at most 2u; mpq_get_d truncates); the dot product of 6 terms adds at most 6u of
// S = sum |a_i x_i| (gamma_6). So |fl(a.x 2^-e) - a.x 2^-e| <= 11u S (1 + O(u)) + kScaledFlush
// sum |x_i| and the rounded root threshold is within 2u of the true one. The margins below
// (32u S and 8u t) are generous.
// Returns +1 (surely inside), -1 (surely outside) or 0 (undecided: go exact).
int filter_zone_test(const ZoneFacet<Exact>& f, const std::array<double, 6>& xd) {
  if (!f.filter_usable) return 0;
  double a = 0, s = 0, xs = 0;
  for (int i = 0; i < 6; ++i) {
    const double p = f.filter_normal[i] * xd[i];
    a += p;
    s += std::fabs(p);
    xs += std::fabs(xd[i]);
  }
  constexpr double u = 0x1p-53;
  const double err = 32 * u * s + 0x1p-1000 + 2 * internal::kScaledFlush * xs;
  const double t = f.filter_root_threshold;
  if (!std::isfinite(a) || !std::isfinite(s) || !std::isfinite(xs)) return 0;
  if (a - err > t * (1 + 8 * u) + 0x1p-1000) return 1;
  if (a + err < t * (1 - 8 * u)) return -1;
  return 0;
}

std::array<double, 6> to_filter(const Wrench<Exact>& x) {
  std::array<double, 6> d;
  for (int i = 0; i < 6; ++i) d[i] = x[i].get_d();
  return d;
}

bool finite_filter_input(const std::array<double, 6>& d) {
  for (double v : d)
    if (!std::isfinite(v) || (v != 0 && std::fabs(v) < 0x1p-900)) return false;
  return true;
}

}  // namespace

template <class T>
bool in_zone_halfspace(const SearchZones<T>& z, int facet, const Wrench<T>& x, ZoneTestCounters* counters) {
  const ZoneFacet<T>& f = z.facets[facet];
  if (counters) ++counters->tests;
  if constexpr (is_exact_v<T>) {
    if (!z.robust() && z.use_filters && !z.task) {
      const std::array<double, 6> xd = to_filter(x);
      if (finite_filter_input(xd)) {
        const int decided = filter_zone_test(f, xd);
        if (decided != 0) return decided > 0;
      }
      if (counters) ++counters->exact_fallbacks;
    }
  }
  const T A = dot6(f.normal, x) - f.shift;
  if constexpr (is_exact_v<T>) {
    if (sgn(A) <= 0) return false;
    if (!z.robust()) return A * A > f.threshold;
    // X = (dp/rho)^2 |f|^2 |a_tau|^2, Y = Q_r^2 |a|^2.
    const Exact X = z.position_term * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) * f.torque_norm_sq;
    return internal::exceeds_sum_of_roots(A, X, f.threshold);
  } else {
    if (!z.robust()) return A > f.threshold;
    const double force = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    return A - z.position_term * force * std::sqrt(f.torque_norm_sq) > f.threshold;
  }
}

namespace {

// The LP entry of wrench x for facet f: a.x, under position uncertainty a.x minus a rational
// upper bound of (dp / rho) |f| |a_tau|.
template <class T>
T lp_coefficient(const SearchZones<T>& z, const ZoneFacet<T>& f, const Wrench<T>& x) {
  const T A = dot6(f.normal, x);
  if (!z.robust()) return A;
  const T force_sq = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  if constexpr (is_exact_v<T>) {
    // A - u with u >= (dp / rho) |f| |a_tau| (P4.8).
    return A - internal::sqrt_upper_bound(z.position_term * force_sq * f.torque_norm_sq);
  } else {
    return A - z.position_term * std::sqrt(force_sq) * std::sqrt(f.torque_norm_sq);
  }
}

}  // namespace

template <class T>
bool passes_rule(const SearchZones<T>& z, int contact, const std::vector<Wrench<T>>& point_wrenches,
                 ZoneTestCounters* counters) {
  const ContactZones& cz = z.contacts[contact];
  if (z.rule == InclusionRule::paper) {
    for (const auto& x : point_wrenches) {
      bool all = true;
      for (int k : cz.facets)
        if (!in_zone_halfspace(z, k, x, counters)) {
          all = false;
          break;
        }
      if (all) return true;
    }
    return false;
  }
  // primitive and lp rules: every primitive zone must hold some wrench of the point (lp: or a
  // convex combination). Cache the half-space decisions: decided[w * |F(i)| + local facet] =
  // 0 unknown, 1 in, 2 out.
  std::vector<unsigned char> decided(point_wrenches.size() * cz.facets.size(), 0);
  auto inside = [&](std::size_t w, int lf) {
    unsigned char& d = decided[w * cz.facets.size() + lf];
    if (d == 0) d = in_zone_halfspace(z, cz.facets[lf], point_wrenches[w], counters) ? 1 : 2;
    return d == 1;
  };
  std::vector<const std::vector<int>*> open;  // lp: zones left to the LP
  for (const auto& zone : cz.primitive_zones) {
    bool served = false;
    for (std::size_t w = 0; w < point_wrenches.size() && !served; ++w) {
      bool all = true;
      for (int lf : zone)
        if (!inside(w, lf)) {
          all = false;
          break;
        }
      served = all;
    }
    if (served) continue;
    if (z.rule != InclusionRule::lp) return false;
    // Refused without an LP when every wrench is outside one facet's half-space (P4.7).
    for (int lf : zone) {
      bool all_out = true;
      for (std::size_t w = 0; w < point_wrenches.size() && all_out; ++w) all_out = !inside(w, lf);
      if (all_out) return false;
    }
    open.push_back(&zone);
  }
  for (const std::vector<int>* zone : open) {
    if (counters) ++counters->lps;
    std::vector<std::vector<T>> rows;
    std::vector<T> rhs;
    for (int lf : *zone) {
      const ZoneFacet<T>& f = z.facets[cz.facets[lf]];
      std::vector<T> row;
      for (const auto& x : point_wrenches) row.push_back(lp_coefficient(z, f, x));
      rows.push_back(std::move(row));
      rhs.push_back(f.lp_threshold);
    }
    if (sign_of(internal::zone_lp_optimum(rows, rhs)) <= 0) return false;
  }
  return true;
}

template <class T>
void use_task_wrench_space(SearchZones<T>& z, const TaskWrenchSpace& task) {
  z.task = true;
  z.use_filters = false;
  for (ZoneFacet<T>& f : z.facets) {
    if constexpr (is_exact_v<T>) {
      const TaskThreshold h = task_threshold(task, f.normal);
      f.shift = h.shift;
      f.threshold = h.root_argument;
      f.filter_usable = false;
      f.lp_threshold = h.shift + internal::sqrt_upper_bound(h.root_argument);
    } else {
      Wrench<Exact> a;
      for (int i = 0; i < 6; ++i) a[i] = exact_from_double(f.normal[i]);
      const TaskThreshold h = task_threshold(task, a);
      f.threshold = to_double(h.shift) + std::sqrt(to_double(h.root_argument));
      f.lp_threshold = f.threshold;
    }
  }
}

template <class T>
int facet_excluding_task(const SearchZones<T>& z) {
  for (std::size_t k = 0; k < z.facets.size(); ++k) {
    const ZoneFacet<T>& f = z.facets[k];
    if constexpr (is_exact_v<T>) {
      const Exact d = f.offset - f.shift;  // h_T(a) <= b <=> d >= 0 and d^2 >= Y (P3.5)
      if (sgn(d) < 0 || d * d < f.threshold) return static_cast<int>(k);
    } else {
      if (f.threshold > f.offset) return static_cast<int>(k);
    }
  }
  return -1;
}

template void use_task_wrench_space<Exact>(SearchZones<Exact>&, const TaskWrenchSpace&);
template void use_task_wrench_space<Float>(SearchZones<Float>&, const TaskWrenchSpace&);
template int facet_excluding_task<Exact>(const SearchZones<Exact>&);
template int facet_excluding_task<Float>(const SearchZones<Float>&);
template SearchZones<Exact> search_zones<Exact>(const ConvexHull<Exact>&, const WrenchSet<Exact>&,
                                                const Exact&, InclusionRule, const Exact&, const RunControl&);
template SearchZones<Float> search_zones<Float>(const ConvexHull<Float>&, const WrenchSet<Float>&,
                                                const Exact&, InclusionRule, const Exact&, const RunControl&);
template bool in_zone_halfspace<Exact>(const SearchZones<Exact>&, int, const Wrench<Exact>&, ZoneTestCounters*);
template bool in_zone_halfspace<Float>(const SearchZones<Float>&, int, const Wrench<Float>&, ZoneTestCounters*);
template bool passes_rule<Exact>(const SearchZones<Exact>&, int, const std::vector<Wrench<Exact>>&,
                                 ZoneTestCounters*);
template bool passes_rule<Float>(const SearchZones<Float>&, int, const std::vector<Wrench<Float>>&,
                                 ZoneTestCounters*);

}  // namespace certgrasp
