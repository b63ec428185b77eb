#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/icr/region_growing.hpp"

#include <CGAL/Interval_nt.h>

#include <array>
#include <cmath>
#include <deque>
#include <optional>

#include "certgrasp/errors.hpp"

namespace certgrasp {

template <class T>
std::vector<Wrench<T>> point_wrenches(const GraspObject& object, const ContactModel& model, int index) {
  const Contact<T> c = object.contact<T>(index);
  WrenchSet<T> w;
  append_contact_wrenches(c, contact_primitives<T>(c.normal, model), object.torque_frame<T>(), 0, w);
  return std::move(w.wrenches);
}

namespace {

// ----------------------------------------------------------------------------------------------
// Interval filter of the exact zone tests (T = Exact, zones without position uncertainty).
//
// The exact path builds each point's certified primitives in rationals (contact_primitives<Exact>)
// and tests them exactly. Here the same formulas run in interval arithmetic (CGAL::Interval_nt,
// upward rounding) on enclosures of the exact inputs; each certified rounding of the generator
// (inv_sqrt_down and friends: the nearest double on a known side of a square root) is enclosed
// by the root times [1 - 2^-51, 1] or [1, 1 + 2^-51]. The intervals therefore contain the exact
// primitive wrenches, and a zone test whose interval decides is the exact answer. The rule is
// evaluated in three-valued logic; a point the intervals cannot settle is decided by the exact
// path, so the region is the exact one.

using Interval = CGAL::Interval_nt<false>;

Interval enclose(const Exact& q) { return Interval(round_down(q), round_up(q)); }

Interval below_root(const Interval& root) { return root * Interval(1 - 0x1p-51, 1); }
Interval above_root(const Interval& root) { return root * Interval(1, 1 + 0x1p-51); }

using IVec3 = std::array<Interval, 3>;

IVec3 cross(const IVec3& a, const IVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Interval squared(const IVec3& a) { return CGAL::square(a[0]) + CGAL::square(a[1]) + CGAL::square(a[2]); }

/// Enclosures of the per-region constants: model coefficients, sphere points, frame, facets.
struct IntervalZones {
  IntervalZones(const GraspObject& object, const ContactModel& model, const SearchZones<Exact>& zones, int contact)
      : inner(model.linearisation() == Linearisation::inner), cz(zones.contacts[contact]), rule(zones.rule) {
    mu = enclose(model.mu());
    mu_t = enclose(model.mu_torsion());
    outer_scale = enclose(model.outer_scale());
    shrink = enclose(model.force_scale());
    for (const auto& sp : model.sphere_points()) sphere.push_back({enclose(sp[0]), enclose(sp[1]), enclose(sp[2])});
    const TorqueFrame<Exact> frame = object.torque_frame<Exact>();
    for (int i = 0; i < 3; ++i) center[i] = enclose(frame.center[i]);
    inv_rho = enclose(Exact(1) / frame.rho);
    // Facet data scaled by 2^-bits (|a_i| <= 1) and truncated or rounded to double: the exact
    // scaled value lies within one ulp, so [prev, next] encloses it.
    auto around = [](double d) { return Interval(std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL)); };
    for (int k : cz.facets) {
      const ZoneFacet<Exact>& f = zones.facets[k];
      long bits = 0;
      for (const auto& x : f.normal)
        bits = std::max<long>(bits, static_cast<long>(mpz_sizeinbase(x.get_num_mpz_t(), 2)));
      std::array<Interval, 6> a;
      for (int i = 0; i < 6; ++i) {
        long e = 0;
        const double m = mpz_get_d_2exp(&e, f.normal[i].get_num_mpz_t());
        a[i] = around(std::ldexp(m, static_cast<int>(std::max<long>(e - bits, -2000))));
      }
      Exact t = f.threshold;
      mpq_div_2exp(t.get_mpq_t(), t.get_mpq_t(), static_cast<unsigned long>(2 * bits));
      normals.push_back(a);
      thresholds.push_back(around(t.get_d()));
    }
  }
  bool inner;
  const ContactZones& cz;
  InclusionRule rule;
  Interval mu, mu_t, outer_scale, shrink, inv_rho;
  std::vector<std::array<Interval, 3>> sphere;
  IVec3 center;
  std::vector<std::array<Interval, 6>> normals;  ///< facets of F(i), scaled by 2^-bits
  std::vector<Interval> thresholds;             ///< Q_r^2 |a|^2 scaled by 2^-2 bits
};

/// Enclosures of the exact primitive wrenches of the contact with enclosed `point` and `normal`
/// (contact_primitives<Exact> followed by append_contact_wrenches, formula for formula); nothing
/// when a choice of the exact generator (the smallest axis of N) cannot be certified.
/// The caller holds CGAL::Protect_FPU_rounding (enclose() must run outside it).
std::optional<std::vector<std::array<Interval, 6>>> interval_wrenches(const IVec3& point, const IVec3& normal,
                                                                     const IntervalZones& z) {
  // N = normal / max |normal_i| (unit_max_factor).
  Interval m = CGAL::abs(normal[0]);
  for (int i = 1; i < 3; ++i) m = CGAL::max(m, CGAL::abs(normal[i]));
  if (!(m.inf() > 0)) return std::nullopt;
  IVec3 N;
  for (int i = 0; i < 3; ++i) N[i] = normal[i] / m;
  // smallest_axis(N): the first index of the smallest |N_i|, certified.
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (CGAL::abs(N[i]).sup() < CGAL::abs(N[axis]).inf()) axis = i;
  for (int i = 0; i < 3; ++i) {
    if (i == axis) continue;
    const Interval ai = CGAL::abs(N[axis]), bi = CGAL::abs(N[i]);
    const bool ok = i < axis ? ai.sup() < bi.inf() : ai.sup() <= bi.inf();
    if (!ok) return std::nullopt;
  }
  const Interval s = squared(N);
  const Interval q = z.inner ? below_root(1 / CGAL::sqrt(s)) : above_root(1 / CGAL::sqrt(s));
  const Interval h2 = CGAL::square(q) * s;
  IVec3 n, e{Interval(0), Interval(0), Interval(0)};
  for (int i = 0; i < 3; ++i) n[i] = q * N[i];
  e[axis] = Interval(1);
  const IVec3 T1 = cross(N, e), T2 = cross(N, T1);
  const Interval t1s = squared(T1), t2s = squared(T2);
  const Interval q1 = z.inner ? below_root(1 / CGAL::sqrt(t1s)) : above_root(CGAL::sqrt(h2 / t1s));
  const Interval q2 = z.inner ? below_root(1 / CGAL::sqrt(t2s)) : above_root(CGAL::sqrt(h2 / t2s));
  const Interval scale = z.inner ? below_root(CGAL::sqrt(h2)) : z.outer_scale;
  const Interval tangential = z.mu * scale, torsional = z.mu_t * scale * q;
  const Interval k = 1 / m;
  IVec3 r;
  for (int i = 0; i < 3; ++i) r[i] = point[i] - z.center[i];
  std::vector<std::array<Interval, 6>> out;
  out.reserve(z.sphere.size());
  for (const auto& sp : z.sphere) {
    IVec3 f;
    for (int i = 0; i < 3; ++i) f[i] = z.shrink * (n[i] + tangential * (sp[0] * q1 * T1[i] + sp[1] * q2 * T2[i]));
    IVec3 tau = cross(r, f);
    const Interval t = z.shrink * torsional * sp[2] * k;  // the generator stores t k, applied to the normal
    if (!(sp[2].inf() == 0 && sp[2].sup() == 0))
      for (int i = 0; i < 3; ++i) tau[i] += t * normal[i];
    std::array<Interval, 6> w;
    for (int i = 0; i < 3; ++i) w[i] = f[i], w[3 + i] = tau[i] * z.inv_rho;
    out.push_back(w);
  }
  return out;
}

enum class Tri : unsigned char { unknown, yes, no, untested };

/// The zone test a.w > 0 and (a.w)^2 > Q_r^2 |a|^2 on enclosures.
Tri interval_zone_test(const std::array<Interval, 6>& a, const Interval& threshold, const std::array<Interval, 6>& w) {
  Interval A = a[0] * w[0];
  for (int i = 1; i < 6; ++i) A += a[i] * w[i];
  if (A.sup() <= 0) return Tri::no;
  const Interval A2 = CGAL::square(A);
  if (A.inf() > 0 && A2.inf() > threshold.sup()) return Tri::yes;
  if (A2.sup() <= threshold.inf()) return Tri::no;
  return Tri::unknown;
}

/// passes_rule in three-valued logic on the enclosures (Kleene's AND / OR). The caller holds
/// CGAL::Protect_FPU_rounding.
Tri interval_passes_rule(const IntervalZones& z, const std::vector<std::array<Interval, 6>>& w, ZoneTestCounters& counters) {
  const std::size_t nf = z.cz.facets.size();
  std::vector<Tri> decided(w.size() * nf, Tri::untested);
  auto test = [&](std::size_t j, std::size_t lf) {
    Tri& d = decided[j * nf + lf];
    if (d == Tri::untested) {
      ++counters.tests;
      d = interval_zone_test(z.normals[lf], z.thresholds[lf], w[j]);
    }
    return d;
  };
  // AND over the local facets `zone` for wrench j.
  auto all_in = [&](std::size_t j, auto&& facets) {
    Tri r = Tri::yes;
    for (const auto lf : facets) {
      const Tri t = test(j, static_cast<std::size_t>(lf));
      if (t == Tri::no) return Tri::no;
      if (t == Tri::unknown) r = Tri::unknown;
    }
    return r;
  };
  auto some_wrench = [&](auto&& facets) {
    Tri r = Tri::no;
    for (std::size_t j = 0; j < w.size(); ++j) {
      const Tri t = all_in(j, facets);
      if (t == Tri::yes) return Tri::yes;
      if (t == Tri::unknown) r = Tri::unknown;
    }
    return r;
  };
  if (z.rule == InclusionRule::paper) {
    std::vector<std::size_t> every(nf);
    for (std::size_t lf = 0; lf < nf; ++lf) every[lf] = lf;
    return some_wrench(every);
  }
  Tri r = Tri::yes;
  for (const auto& zone : z.cz.primitive_zones) {
    const Tri t = some_wrench(zone);
    if (t == Tri::no) return Tri::no;
    if (t == Tri::unknown) r = Tri::unknown;
  }
  return r;
}

bool has_zero_normal(const GraspObject& object, int index) {
  const auto& n = object.exact_points().normals[index];
  return sgn(n[0]) == 0 && sgn(n[1]) == 0 && sgn(n[2]) == 0;
}

}  // namespace

template <class T>
bool point_in_zone(const GraspObject& object, const ContactModel& model, const SearchZones<T>& zones,
                   int contact, int index) {
  if (has_zero_normal(object, index)) return false;
  return passes_rule(zones, contact, point_wrenches<T>(object, model, index));
}

template <class T>
std::vector<int> grow_region(const GraspObject& object, const ContactModel& model,
                             const SearchZones<T>& zones, int contact, int start, bool keep_start,
                             GrowthStats* stats) {
  CERTGRASP_ASSERT(contact >= 0 && contact < static_cast<int>(zones.contacts.size()), "contact index");
  const std::size_t n = object.num_points();
  if (start < 0 || static_cast<std::size_t>(start) >= n)
    throw InputError("contacts", std::to_string(start), "start point out of range");
  GrowthStats local;
  GrowthStats& st = stats ? *stats : local;
  // Exact mode without position uncertainty: the interval filter answers first.
  std::optional<IntervalZones> filter;
  if constexpr (is_exact_v<T>) {
    if (!zones.robust() && zones.use_filters) filter.emplace(object, model, zones, contact);
  }
  auto passes = [&](int s) {
    if constexpr (is_exact_v<T>) {
      if (filter) {
        const Contact<Exact> c = object.contact<Exact>(s);
        IVec3 point, normal;
        for (int i = 0; i < 3; ++i) point[i] = enclose(c.point[i]), normal[i] = enclose(c.normal[i]);
        Tri t = Tri::unknown;
        {
          CGAL::Protect_FPU_rounding<true> upward;
          if (auto w = interval_wrenches(point, normal, *filter)) t = interval_passes_rule(*filter, *w, st.zone_tests);
        }
        if (t != Tri::unknown) return t == Tri::yes;
        ++st.zone_tests.exact_fallbacks;
        ++st.points_exact;
      }
    }
    return passes_rule(zones, contact, point_wrenches<T>(object, model, s), &st.zone_tests);
  };
  std::vector<int> region;
  if (!keep_start) {
    ++st.points_tested;
    if (has_zero_normal(object, start) || !passes(start)) return region;
  }
  std::vector<unsigned char> seen(n, 0);
  std::deque<int> open;
  seen[start] = 1;
  region.push_back(start);
  open.push_back(start);
  while (!open.empty()) {
    const int h = open.front();
    open.pop_front();
    for (const int s : object.neighbours(h)) {
      if (seen[s]) continue;
      seen[s] = 1;
      if (has_zero_normal(object, s)) {
        ++st.points_skipped;
        continue;
      }
      ++st.points_tested;
      if (passes(s)) {
        region.push_back(s);
        open.push_back(s);
      }
    }
  }
  return region;
}

template std::vector<Wrench<Exact>> point_wrenches<Exact>(const GraspObject&, const ContactModel&, int);
template std::vector<Wrench<Float>> point_wrenches<Float>(const GraspObject&, const ContactModel&, int);
template bool point_in_zone<Exact>(const GraspObject&, const ContactModel&, const SearchZones<Exact>&, int, int);
template bool point_in_zone<Float>(const GraspObject&, const ContactModel&, const SearchZones<Float>&, int, int);
template std::vector<int> grow_region<Exact>(const GraspObject&, const ContactModel&,
                                             const SearchZones<Exact>&, int, int, bool, GrowthStats*);
template std::vector<int> grow_region<Float>(const GraspObject&, const ContactModel&,
                                             const SearchZones<Float>&, int, int, bool, GrowthStats*);

}  // namespace certgrasp
