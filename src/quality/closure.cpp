#include "certgrasp/quality/closure.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "certgrasp/errors.hpp"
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
  return r;
}

namespace {

/// b^2 / |a|^2 for integer a, b, in double, within 32 u relatively (a and b scaled by the bit
/// length of a, numeric/scaled_double.hpp: truncations, squares, a 6-term sum and one division;
/// normal entries flushed below 2^-400 change |a|^2 >= 1/4 by less than 2^-796 relatively), or
/// NaN when b is outside the scaled range (then it is decided exactly).
double approximate_quality_squared(const HullFacet<Exact>& f) {
  const internal::ScaledVector<6> a(f.normal);
  const std::optional<double> b = internal::scaled_double(internal::integer_of(f.offset), a.bits);
  if (!b) return std::nan("");
  double n2 = 0;
  for (double x : a.value) n2 += x * x;
  return *b * *b / n2;
}

}  // namespace

ClosureResult<Exact> evaluate_closure(const ConvexHull<Exact>& hull, Arithmetic mode, FilterStats* stats) {
  if (mode != Arithmetic::filtered) return evaluate_closure(hull);
  FilterStats local;
  FilterStats& st = stats ? *stats : local;
  ClosureResult<Exact> r = closure_status(hull);  // signs of integer offsets: nothing to filter
  if (!r.force_closure()) return r;
  // A facet whose double value exceeds the smallest reliable one by more than both error
  // bounds cannot be the minimum; every other facet (ties included) is compared exactly, in
  // index order, so the first facet reaching the minimum is the one the exact path reports.
  constexpr double kSlack = 1 + 0x1p-40;  // far above (1 + 32 u)^2
  std::vector<double> approx(hull.facets.size());
  double threshold = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < hull.facets.size(); ++k) {
    approx[k] = approximate_quality_squared(hull.facets[k]);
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
  return r;
}

template ClosureResult<Exact> evaluate_closure<Exact>(const ConvexHull<Exact>&);
template ClosureResult<Float> evaluate_closure<Float>(const ConvexHull<Float>&);

}  // namespace certgrasp
