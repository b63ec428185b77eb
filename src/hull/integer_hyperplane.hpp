#pragma once
// Fraction-free exact hyperplanes in 6D: each rational point w is held as an integer vector W
// and a positive integer d with w = W / d, so that a.w = b  <=>  a.W - b d = 0 in integers.

#include <array>
#include <vector>

#include "certgrasp/run_control.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp::internal {

struct IntegerPoints {
  IntegerPoints() = default;
  explicit IntegerPoints(const std::vector<Wrench<Exact>>& points);
  std::vector<std::array<mpz_class, 6>> coords;  ///< W (integer numerators)
  std::vector<mpz_class> denominators;          ///< d > 0
  std::size_t size() const { return coords.size(); }
};

/// a.x = b with coprime integer entries.
struct IntegerHyperplane {
  std::array<mpz_class, 6> normal;
  mpz_class offset;
  void negate();
};

/// The hyperplane through six affinely independent points (indices into pts), in lowest terms.
/// Orientation is arbitrary. Throws InternalError if the points are affinely dependent.
IntegerHyperplane hyperplane_through(const IntegerPoints& pts, const std::array<int, 6>& idx);

/// As hyperplane_through, but returns false (h untouched) for affinely dependent points. The
/// orientation is the cofactor one: a.x - b = -c det[(w_idx[0], 1); ...; (w_idx[5], 1); (x, 1)]
/// with c > 0, so the orientation depends only on the order of idx.
bool hyperplane_if_independent(const IntegerPoints& pts, const std::array<int, 6>& idx, IntegerHyperplane& h);

/// Sign of the determinant of a 6x6 integer matrix (fraction-free elimination; destroys m).
int determinant_sign(std::array<std::array<mpz_class, 6>, 6>& m);

/// Sign of a.x - b for point p: +1 above, 0 on, -1 below.
int side(const IntegerPoints& pts, std::size_t p, const IntegerHyperplane& h);

/// Dimension of the affine hull of the points (0..6), -1 if empty. Exact rational elimination,
/// polling `control` per eliminated row (throws Cancelled).
int exact_affine_rank(const std::vector<Wrench<Exact>>& points, const RunControl& control = {});

}  // namespace certgrasp::internal
