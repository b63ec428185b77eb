// Consumer of the installed certgrasp package: the exact Ferrari-Canny quality of the 6D
// cross-polytope {+-e_i} is Q^2 = 1/6 (every facet sum_i s_i x_i = 1 is at distance 1/sqrt(6)).
// Exits 0 when the exact path gives exactly 1/6 and the float path (qhull) agrees, 1 otherwise.
#include <certgrasp/arithmetic.hpp>
#include <certgrasp/quality/closure.hpp>
#include <certgrasp/hull/convex_hull.hpp>
#include <certgrasp/wrench.hpp>

#include <cmath>
#include <iostream>

int main() {
  using namespace certgrasp;
  WrenchSet<Exact> w;
  for (int i = 0; i < 6; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> x;
      x.fill(Exact(0));
      x[i] = s;
      w.add(x, 0);
    }
  const ClosureResult<Exact> exact = evaluate_closure(convex_hull(w.wrenches));
  const ClosureResult<Float> floating = evaluate_closure(convex_hull(convert_wrenches<Float>(w).wrenches));
  std::cout << "exact: " << to_string(exact.status) << ", Q^2 = " << to_string(exact.quality_squared)
            << ", facets " << exact.num_facets << "; float: " << to_string(floating.status) << ", Q = "
            << format_double(floating.quality) << "\n";
  const bool ok = exact.force_closure() && exact.quality_squared == parse_rational("1/6") &&
                  exact.num_facets == 64 && floating.force_closure() &&
                  std::abs(floating.quality - 1 / std::sqrt(6.0)) < 1e-12;
  if (!ok) std::cerr << "certgrasp_consumer: unexpected result\n";
  return ok ? 0 : 1;
}
