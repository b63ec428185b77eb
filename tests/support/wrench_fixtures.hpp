#pragma once
// Wrench sets with known hulls shared by the hull, closure and cross-check tests: all built
// exactly and converted to T where a test runs in float.

#include <cstdint>
#include <random>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp::test_support {

using Points = std::vector<Wrench<Exact>>;

/// p/q in canonical form (mpq_class(p, q) alone does not reduce).
Exact rat(long p, long q = 1);

Wrench<Exact> zero6();

/// The cross-polytope {+e_i, -e_i}: index 2i is +e_i, 2i+1 is -e_i. 64 facets, Q^2 = 1/6.
Points cross_polytope();
/// The hypercube {-1, 1}^6: bit i of the index m set <=> coordinate i is +1.
Points hypercube();
/// The simplex e_1..e_6 and -(1,...,1).
Points simplex();

/// The exact values of the points rounded to double (what a double engine actually sees).
Points rounded(const Points& pts);

/// A small portable integer in [lo, hi] (no std distributions: their output is unspecified).
inline int pick(std::mt19937& g, int lo, int hi) {
  return lo + static_cast<int>(g() % static_cast<std::uint32_t>(hi - lo + 1));
}

/// n points with coordinates k/q for random odd q up to 15: general position, and (unlike dyadic
/// points) not representable in double, so the double side value of a point on a plane is a
/// rounding residue, not 0.
Points random_odd_denominators(std::mt19937& g, int n);

/// The points in scalar type T.
template <class T>
std::vector<Wrench<T>> as(const Points& pts) {
  std::vector<Wrench<T>> out;
  for (const auto& p : pts) {
    Wrench<T> w;
    for (int i = 0; i < 6; ++i) w[i] = from_exact<T>(p[i]);
    out.push_back(w);
  }
  return out;
}

}  // namespace certgrasp::test_support
