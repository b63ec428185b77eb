#pragma once
// The root-free comparison of the zone tests (docs/design.md P4.6).

#include "certgrasp/arithmetic.hpp"

namespace certgrasp::internal {

/// A > sqrt(X) + sqrt(Y) for rationals X, Y >= 0, decided without roots: A > 0, D = A^2 - X - Y > 0
/// and D^2 > 4 X Y (P4.6).
inline bool exceeds_sum_of_roots(const Exact& A, const Exact& X, const Exact& Y) {
  if (sgn(A) <= 0) return false;
  const Exact D = A * A - X - Y;
  if (sgn(D) <= 0) return false;
  return D * D > 4 * X * Y;
}

}  // namespace certgrasp::internal
