#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/icr/region_growing.hpp"

#include <array>
#include <cmath>
#include <deque>
#include <optional>

#include "certgrasp/errors.hpp"
#include "contact/generator.hpp"
#include "contact/interval_wrenches.hpp"
#include "numeric/scaled_double.hpp"
#include "run_stage.hpp"

namespace certgrasp {

namespace {

// ----------------------------------------------------------------------------------------------
// Interval filter of the exact zone tests (T = Exact, zones without position uncertainty).
//
// The exact path builds each point's certified primitives in rationals and tests them exactly.
// Here the same generator (contact/generator.hpp, IntervalRoots) runs in interval arithmetic
// (CGAL::Interval_nt, upward rounding) on enclosures of the exact inputs, so the intervals
// contain the exact primitive wrenches, and a zone test whose interval decides is the exact
// answer. The rule is evaluated in three-valued logic; a point the intervals cannot settle is
// decided by the exact path, so the region is the exact one.

using internal::Interval;

/// Enclosures of the per-region constants: the wrench generator and the facets.
struct IntervalZones {
  IntervalZones(const GraspObject& object, const ContactModel& model, const SearchZones<Exact>& zones, int contact)
      : generator(object, model), cz(zones.contacts[contact]), rule(zones.rule) {
    // The zones' filter data: the facet normal scaled by 2^-e (|a_i| <= 1;
    // numeric/scaled_double.hpp) and truncated, so the exact scaled value lies within one ulp and
    // [prev, next] encloses it; a flushed entry lies in [-kScaledFlush, kScaledFlush]; the
    // threshold scaled by 2^-2e likewise, or in [0, inf) when it is outside the scaled range.
    auto around = [](double d) { return Interval(std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL)); };
    const Interval flushed(-internal::kScaledFlush, internal::kScaledFlush);
    for (int k : cz.facets) {
      const ZoneFacet<Exact>& f = zones.facets[k];
      std::array<Interval, 6> a;
      for (int i = 0; i < 6; ++i)
        a[i] = f.filter_normal[i] == 0 && sgn(f.normal[i]) != 0 ? flushed : around(f.filter_normal[i]);
      normals.push_back(a);
      thresholds.push_back(f.filter_usable ? around(f.filter_threshold) : Interval(0, HUGE_VAL));
    }
  }
  internal::IntervalWrenches generator;
  const ContactZones& cz;
  InclusionRule rule;
  std::vector<std::array<Interval, 6>> normals;  ///< facets of F(i), scaled by 2^-bits
  std::vector<Interval> thresholds;             ///< Q_r^2 |a|^2 scaled by 2^-2 bits
};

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

/// passes_rule in three-valued logic on the enclosures (Kleene's AND / OR; lp as in P4.7). The caller holds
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
    Tri t = some_wrench(zone);
    if (z.rule == InclusionRule::lp && t != Tri::yes) {
      // lp: a zone one wrench does not serve is refused when one facet has every wrench
      // outside, else it needs the LP, on the exact path.
      t = Tri::unknown;
      for (const int lf : zone) {
        bool all_out = true;
        for (std::size_t j = 0; j < w.size() && all_out; ++j) all_out = test(j, static_cast<std::size_t>(lf)) == Tri::no;
        if (all_out) {
          t = Tri::no;
          break;
        }
      }
    }
    if (t == Tri::no) return Tri::no;
    if (t == Tri::unknown) r = Tri::unknown;
  }
  return r;
}

}  // namespace

/// A frictionless point under normal uncertainty: its lever (p - c)/rho and normal (P7.5).
template <class T>
bool passes_for_every_normal(const GraspObject& object, const SearchZones<T>& zones, int contact, int index) {
  const Contact<T> c = object.contact<T>(index);
  const TorqueFrame<T> frame = object.torque_frame<T>();
  const T inv_rho = T(1) / frame.rho;
  return passes_rule_for_every_normal(zones, contact, inv_rho * (c.point - frame.center), c.normal);
}

template <class T>
bool point_in_zone(const GraspObject& object, const ContactModel& model, const SearchZones<T>& zones,
                   int contact, int index) {
  if (!object.usable(index)) return false;
  if (zones.normal_cone) return passes_for_every_normal(object, zones, contact, index);
  return passes_rule(zones, contact, point_wrenches<T>(object, model, index));
}

template <class T>
std::vector<int> grow_region(const GraspObject& object, const ContactModel& model,
                             const SearchZones<T>& zones, int contact, int start, bool keep_start,
                             GrowthStats* stats, const RunControl& control) {
  CERTGRASP_ASSERT(contact >= 0 && contact < static_cast<int>(zones.contacts.size()), "contact index");
  const std::size_t n = object.num_points();
  if (start < 0 || static_cast<std::size_t>(start) >= n)
    throw InputError("contacts", std::to_string(start), "start point out of range");
  // Counted locally and stored at the end: the regions grow on several threads, and counters
  // in adjacent slots of the caller's array would share cache lines.
  GrowthStats st;
  auto store = [&] {
    if (stats) *stats = st;
  };
  // Exact mode without position uncertainty: the interval filter answers first.
  std::optional<IntervalZones> filter;
  std::vector<Wrench<Interval>> wrenches;  // the filter's enclosures of one point, reused
  if constexpr (is_exact_v<T>) {
    if (!zones.robust() && zones.use_filters && !zones.normal_cone && !zones.task) filter.emplace(object, model, zones, contact);
  }
  auto passes = [&](int s) {
    if (zones.normal_cone) {
      ++st.zone_tests.tests;
      return passes_for_every_normal(object, zones, contact, s);
    }
    if constexpr (is_exact_v<T>) {
      if (filter) {
        Tri t = Tri::unknown;
        {
          CGAL::Protect_FPU_rounding<true> upward;
          wrenches.clear();
          if (filter->generator.append(s, wrenches)) t = interval_passes_rule(*filter, wrenches, st.zone_tests);
        }
        if (t != Tri::unknown) return t == Tri::yes;
        ++st.zone_tests.exact_fallbacks;
        ++st.points_exact;
      }
    }
    return passes_rule(zones, contact, point_wrenches<T>(object, model, s), &st.zone_tests);
  };
  internal::RunStage stage(control, "region " + std::to_string(contact + 1), 0);
  std::vector<int> region;
  if (!keep_start) {
    ++st.points_tested;
    if (!object.usable(start) || !passes(start)) {
      store();
      return region;
    }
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
      if (!object.usable(s)) {
        ++st.points_skipped;
        continue;
      }
      ++st.points_tested;
      stage.step(st.points_tested);
      if (passes(s)) {
        region.push_back(s);
        open.push_back(s);
      }
    }
  }
  stage.finish(st.points_tested);
  store();
  return region;
}

template bool point_in_zone<Exact>(const GraspObject&, const ContactModel&, const SearchZones<Exact>&, int, int);
template bool point_in_zone<Float>(const GraspObject&, const ContactModel&, const SearchZones<Float>&, int, int);
template std::vector<int> grow_region<Exact>(const GraspObject&, const ContactModel&,
                                             const SearchZones<Exact>&, int, int, bool, GrowthStats*,
                                             const RunControl&);
template std::vector<int> grow_region<Float>(const GraspObject&, const ContactModel&,
                                             const SearchZones<Float>&, int, int, bool, GrowthStats*,
                                             const RunControl&);

}  // namespace certgrasp
