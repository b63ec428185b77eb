#include "certgrasp/quality/closure.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "certgrasp/errors.hpp"
#include "hull/boundary_certificate.hpp"
#include "numeric/scaled_double.hpp"

namespace certgrasp {

// Stays hand-written, not MPFR: a rational enters MPFR only through a rounded mpfr_set_q, and a
// rounded argument followed by a correctly rounded root is a double rounding, which can miss
// the correctly rounded sqrt(q) when the root lies near the midpoint of two doubles. The printed
// Q must be the correctly rounded root of the exact Q^2 (docs/design.md section 8), so the midpoints
// are compared with q in rationals here.
double sqrt_nearest(const Exact& q) {
  if (sgn(q) < 0) throw InputError("sqrt", to_string(q), "negative argument");
  if (sgn(q) == 0) return 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  // q = p 4^k with p in [1, 4): sqrt(q) = sqrt(p) 2^k, sqrt(p) in [1, 2). Everything exact.
  long k = (static_cast<long>(mpz_sizeinbase(q.get_num_mpz_t(), 2)) -
            static_cast<long>(mpz_sizeinbase(q.get_den_mpz_t(), 2))) / 2;
  Exact p = q;
  if (k > 0) mpq_div_2exp(p.get_mpq_t(), p.get_mpq_t(), static_cast<unsigned long>(2 * k));
  if (k < 0) mpq_mul_2exp(p.get_mpq_t(), p.get_mpq_t(), static_cast<unsigned long>(-2 * k));
  while (p < 1) { p *= 4; --k; }
  while (p >= 4) { p /= 4; ++k; }
  if (k > 1023) return inf;  // sqrt(q) >= 2^1024
  if (k < -1022) {
    // Subnormal (or zero) result: the nearest multiple n 2^-1074 of the smallest subnormal,
    // n = round(sqrt(Q)) with Q = q 4^1074, ties to even.
    Exact Q = q;
    mpq_mul_2exp(Q.get_mpq_t(), Q.get_mpq_t(), 2 * 1074);
    mpz_class fl = Q.get_num() / Q.get_den(), n;
    mpz_sqrt(n.get_mpz_t(), fl.get_mpz_t());  // floor(sqrt(Q)) = floor(sqrt(floor(Q)))
    const mpz_class mid = 2 * n + 1;          // (n + 1/2)^2 against Q, times 4
    const int c = cmp(Exact(mid * mid), 4 * Q);
    if (c < 0 || (c == 0 && mpz_odd_p(n.get_mpz_t()))) ++n;
    return std::ldexp(n.get_d(), -1074);  // n <= 2^52: exact
  }
  // Correctly rounded sqrt(p) in [1, 2]: move d until p lies between the squares of the
  // midpoints to its neighbours (one or two steps from the double estimate), ties to even.
  double d = std::sqrt(to_double(p));
  for (;;) {
    const double up = std::nextafter(d, inf), down = std::nextafter(d, 0.0);
    const Exact mid_up = (Exact(d) + Exact(up)) / 2, mid_down = (Exact(d) + Exact(down)) / 2;
    const int cu = cmp(mid_up * mid_up, p), cd = cmp(mid_down * mid_down, p);
    if (cu < 0) { d = up; continue; }
    if (cd > 0) { d = down; continue; }
    int e = 0;
    const bool odd = (static_cast<unsigned long long>(std::ldexp(std::frexp(d, &e), 53)) & 1ULL) != 0;
    if (cu == 0 && odd) d = up;
    else if (cd == 0 && odd) d = down;
    break;
  }
  if (k == 1023 && d == 2.0) return inf;  // rounds to 2^1024: beyond DBL_MAX
  return std::ldexp(d, static_cast<int>(k));  // exact: the result is a normal double
}

namespace {

/// Rank, facet count and status of the origin (the signs of the offsets); Q is left to the caller.
template <class T>
ClosureResult<T> closure_status(const ConvexHull<T>& hull) {
  ClosureResult<T> r;
  r.rank = hull.affine_rank;
  r.num_facets = hull.facets.size();
  if (hull.affine_rank < 6) {
    r.status = ClosureStatus::degenerate;
    return r;
  }
  bool on_boundary = false;
  for (const auto& f : hull.facets) {
    const int s = sign_of(f.offset);
    if (s < 0) {
      r.status = ClosureStatus::outside;
      return r;
    }
    on_boundary |= s == 0;
  }
  r.status = on_boundary ? ClosureStatus::boundary : ClosureStatus::interior;
  return r;
}

}  // namespace

template <class T>
ClosureResult<T> evaluate_closure(const ConvexHull<T>& hull) {
  ClosureResult<T> r = closure_status(hull);
  if (!r.force_closure()) return r;
  for (std::size_t k = 0; k < hull.facets.size(); ++k) {
    const auto& f = hull.facets[k];
    T q2 = f.offset * f.offset / dot6(f.normal, f.normal);
    if (r.closest_facet < 0 || q2 < r.quality_squared) {
      r.quality_squared = q2;
      r.closest_facet = static_cast<int>(k);
    }
  }
  if constexpr (is_exact_v<T>) {
    r.quality = sqrt_nearest(r.quality_squared);
  } else {
    r.quality = std::sqrt(r.quality_squared);
  }
  r.closest_plane = hull.facets[r.closest_facet];
  return r;
}

ClosureResult<Exact> evaluate_closure(const ConvexHull<Exact>& hull, Arithmetic mode, FilterStats* stats) {
  if (mode != Arithmetic::filtered) return evaluate_closure(hull);
  FilterStats local;
  FilterStats& st = stats ? *stats : local;
  ClosureResult<Exact> r = closure_status(hull);  // signs of integer offsets: nothing to filter
  if (!r.force_closure()) return r;
  // A facet whose double value exceeds the smallest reliable one by more than both error
  // bounds cannot be the minimum; every other facet (ties included) is compared exactly, in
  // index order, so the first facet reaching the minimum is the one the exact path reports.
  constexpr double kSlack = internal::kQualitySquaredSlack;
  std::vector<double> approx(hull.facets.size());
  double threshold = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < hull.facets.size(); ++k) {
    approx[k] = internal::approximate_quality_squared(hull.facets[k].normal, hull.facets[k].offset);
    if (std::isnormal(approx[k])) threshold = std::min(threshold, approx[k] * kSlack);
  }
  for (std::size_t k = 0; k < hull.facets.size(); ++k) {
    if (std::isnormal(approx[k]) && approx[k] > threshold) {
      ++st.filtered;
      continue;
    }
    ++st.exact_fallbacks;
    const auto& f = hull.facets[k];
    const Exact q2 = f.offset * f.offset / dot6(f.normal, f.normal);
    if (r.closest_facet < 0 || q2 < r.quality_squared) {
      r.quality_squared = q2;
      r.closest_facet = static_cast<int>(k);
    }
  }
  r.quality = sqrt_nearest(r.quality_squared);
  r.closest_plane = hull.facets[r.closest_facet];
  return r;
}

namespace {

/// a before b in the canonical facet order (sort_facets: by normal, then offset).
bool canonically_before(const internal::IntegerHyperplane& a, const internal::IntegerHyperplane& b) {
  for (int i = 0; i < 6; ++i)
    if (a.normal[i] != b.normal[i]) return a.normal[i] < b.normal[i];
  return a.offset < b.offset;
}

/// Status and quality from a certified boundary. Offsets' signs and the enclosures of b^2/|a|^2
/// come from the enclosures where they are proven; integer hyperplanes are made only for a sign
/// the enclosure leaves open and for the facets whose enclosure reaches the smallest upper bound
/// (the only ones that can attain the minimum). Ties are broken by the canonical order.
ClosureResult<Exact> boundary_closure(internal::CertifiedBoundary& b, FilterStats& st) {
  ClosureResult<Exact> r;
  r.rank = 6;
  r.num_facets = b.size();
  bool on_boundary = false;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const int s = b.offset_sign(k, st);
    if (s < 0) {
      r.status = ClosureStatus::outside;
      return r;
    }
    on_boundary |= s == 0;
  }
  if (on_boundary) {
    r.status = ClosureStatus::boundary;
    return r;
  }
  r.status = ClosureStatus::interior;
  std::vector<std::pair<double, double>> enclosure(b.size());
  double threshold = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < b.size(); ++k) {
    enclosure[k] = b.quality_squared_enclosure(k);
    threshold = std::min(threshold, enclosure[k].second);
  }
  std::size_t best = b.size();
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (enclosure[k].first > threshold) {
      ++st.filtered;
      continue;
    }
    ++st.exact_fallbacks;
    const internal::IntegerHyperplane& h = b.plane(k, st);
    mpz_class n2 = 0;
    for (const auto& a : h.normal) n2 += a * a;
    Exact q2(mpz_class(h.offset * h.offset), n2);
    q2.canonicalize();
    const int c = best == b.size() ? -1 : cmp(q2, r.quality_squared);
    if (c < 0 || (c == 0 && canonically_before(h, b.plane(best, st)))) {
      r.quality_squared = q2;
      best = k;
    }
  }
  CERTGRASP_ASSERT(best < b.size(), "an interior hull has a closest facet");
  r.quality = sqrt_nearest(r.quality_squared);
  const internal::IntegerHyperplane& h = b.plane(best, st);
  for (int i = 0; i < 6; ++i) r.closest_plane.normal[i] = Exact(h.normal[i]);
  r.closest_plane.offset = Exact(h.offset);
  r.closest_plane.on_facet = b.on_facet(best);
  return r;
}

ClosureResult<Exact> closure_with_groups(const std::vector<Wrench<Exact>>& points,
                                         const std::vector<std::vector<int>>& groups, Arithmetic mode,
                                         FilterStats* stats, const RunControl& control) {
  FilterStats local;
  FilterStats& st = stats ? *stats : local;
  ClosureResult<Exact> r;
  if (mode == Arithmetic::filtered) {
    std::string reason;
    internal::CertifiedBoundary boundary;
    if (internal::filtered_boundary(points, boundary, reason, st, control, groups))
      return boundary_closure(boundary, st);
    ++st.hull_fallbacks;
    st.hull_fallback_reason = reason;
    r = evaluate_closure(convex_hull<Exact>(points, control));
  } else {
    r = evaluate_closure(certified_convex_hull(points, mode, &st, control));
  }
  r.closest_facet = -1;
  return r;
}

}  // namespace

ClosureResult<Exact> certified_closure(const std::vector<Wrench<Exact>>& points, Arithmetic mode, FilterStats* stats,
                                       const RunControl& control) {
  return closure_with_groups(points, {}, mode, stats, control);
}

ClosureResult<Exact> certified_closure(const WrenchSet<Exact>& wrenches, Arithmetic mode, FilterStats* stats,
                                       const RunControl& control, const std::vector<std::vector<int>>& extra) {
  std::vector<std::vector<int>> groups = extra;
  std::map<int, std::vector<int>> contacts;
  for (std::size_t p = 0; p < wrenches.contact_of.size(); ++p)
    contacts[wrenches.contact_of[p]].push_back(static_cast<int>(p));
  for (auto& [c, members] : contacts) groups.push_back(std::move(members));
  return closure_with_groups(wrenches.wrenches, groups, mode, stats, control);
}

template ClosureResult<Exact> evaluate_closure<Exact>(const ConvexHull<Exact>&);
template ClosureResult<Float> evaluate_closure<Float>(const ConvexHull<Float>&);

}  // namespace certgrasp
