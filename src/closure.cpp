#include "certgrasp/closure.hpp"

#include <cmath>
#include <limits>

#include "certgrasp/errors.hpp"

namespace certgrasp {

std::string to_string(ClosureStatus s) {
  switch (s) {
    case ClosureStatus::interior: return "interior";
    case ClosureStatus::boundary: return "boundary";
    case ClosureStatus::outside: return "outside";
    case ClosureStatus::degenerate: return "degenerate";
  }
  return "?";
}

double sqrt_nearest(const Exact& q) {
  if (sgn(q) < 0) throw InputError("sqrt", to_string(q), "negative argument");
  if (sgn(q) == 0) return 0.0;
  double d = std::sqrt(to_double(q));
  const double inf = std::numeric_limits<double>::infinity();
  // Move d until q lies between the squares of the midpoints to its neighbours.
  for (;;) {
    double up = std::nextafter(d, inf);
    Exact mid_up = (Exact(d) + Exact(up)) / 2;
    if (mid_up * mid_up < q) { d = up; continue; }
    double down = std::nextafter(d, 0.0);
    Exact mid_down = (Exact(d) + Exact(down)) / 2;
    if (mid_down * mid_down > q) { d = down; continue; }
    return d;
  }
}

template <class T>
ClosureResult<T> evaluate_closure(const ConvexHull<T>& hull) {
  ClosureResult<T> r;
  r.rank = hull.affine_rank;
  r.num_facets = hull.facets.size();
  if (hull.affine_rank < 6) {
    r.status = ClosureStatus::degenerate;
    return r;
  }
  bool on_boundary = false;
  for (const auto& f : hull.facets) {
    int s = sign_of(f.offset);
    if (s < 0) {
      r.status = ClosureStatus::outside;
      return r;
    }
    if (s == 0) on_boundary = true;
  }
  if (on_boundary) {
    r.status = ClosureStatus::boundary;
    return r;
  }
  r.status = ClosureStatus::interior;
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

template ClosureResult<Exact> evaluate_closure<Exact>(const ConvexHull<Exact>&);
template ClosureResult<Float> evaluate_closure<Float>(const ConvexHull<Float>&);

}  // namespace certgrasp
