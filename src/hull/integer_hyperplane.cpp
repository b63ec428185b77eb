#include "hull/integer_hyperplane.hpp"

#include "certgrasp/errors.hpp"

namespace certgrasp::internal {

IntegerPoints::IntegerPoints(const std::vector<Wrench<Exact>>& points) {
  coords.resize(points.size());
  denominators.resize(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    mpz_class d = 1;
    for (int i = 0; i < 6; ++i) mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), points[p][i].get_den_mpz_t());
    for (int i = 0; i < 6; ++i) coords[p][i] = points[p][i].get_num() * (d / points[p][i].get_den());
    denominators[p] = d;
  }
}

void IntegerHyperplane::negate() {
  for (auto& a : normal) a = -a;
  offset = -offset;
}

namespace {

// Determinant of a 6x6 integer matrix by Bareiss' fraction-free elimination (destroys m).
mpz_class bareiss_det6(std::array<std::array<mpz_class, 6>, 6>& m) {
  mpz_class prev = 1;
  int sign = 1;
  for (int k = 0; k < 6; ++k) {
    if (m[k][k] == 0) {
      int r = k + 1;
      while (r < 6 && m[r][k] == 0) ++r;
      if (r == 6) return 0;
      std::swap(m[k], m[r]);
      sign = -sign;
    }
    for (int i = k + 1; i < 6; ++i) {
      for (int j = k + 1; j < 6; ++j) {
        m[i][j] = m[i][j] * m[k][k] - m[i][k] * m[k][j];
        mpz_divexact(m[i][j].get_mpz_t(), m[i][j].get_mpz_t(), prev.get_mpz_t());
      }
    }
    prev = m[k][k];
  }
  return sign > 0 ? m[5][5] : mpz_class(-m[5][5]);
}

}  // namespace

int determinant_sign(std::array<std::array<mpz_class, 6>, 6>& m) { return sgn(bareiss_det6(m)); }

namespace {

/// The null vector of the 6x7 rows (W_i, -d_i) by cofactors: x_k = (-1)^k det(rows without
/// column k). Seven 6x6 determinants; used when the first six columns are singular.
std::array<mpz_class, 7> null_vector_by_cofactors(const IntegerPoints& pts, const std::array<int, 6>& idx) {
  std::array<mpz_class, 7> x;
  for (int k = 0; k < 7; ++k) {
    std::array<std::array<mpz_class, 6>, 6> m;
    for (int r = 0; r < 6; ++r) {
      int c = 0;
      for (int col = 0; col < 7; ++col) {
        if (col == k) continue;
        m[r][c++] = col < 6 ? pts.coords[idx[r]][col] : mpz_class(-pts.denominators[idx[r]]);
      }
    }
    x[k] = bareiss_det6(m);
    if (k % 2) x[k] = -x[k];
  }
  return x;
}

/// The same null vector by one fraction-free elimination of the 6x7 rows and back substitution:
/// x_6 = det of the first six columns D, and by Cramer's rule every x_j is an integer, so each
/// division below is exact. Returns false when D = 0 (the caller then uses cofactors).
bool null_vector_by_elimination(const IntegerPoints& pts, const std::array<int, 6>& idx, std::array<mpz_class, 7>& x) {
  std::array<std::array<mpz_class, 7>, 6> m;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) m[r][c] = pts.coords[idx[r]][c];
    m[r][6] = -pts.denominators[idx[r]];
  }
  mpz_class prev = 1;
  int sign = 1;
  for (int k = 0; k < 6; ++k) {
    if (m[k][k] == 0) {
      int r = k + 1;
      while (r < 6 && m[r][k] == 0) ++r;
      if (r == 6) return false;
      std::swap(m[k], m[r]);
      sign = -sign;
    }
    for (int i = k + 1; i < 6; ++i) {
      for (int j = k + 1; j < 7; ++j) {
        m[i][j] = m[i][j] * m[k][k] - m[i][k] * m[k][j];
        mpz_divexact(m[i][j].get_mpz_t(), m[i][j].get_mpz_t(), prev.get_mpz_t());
      }
    }
    prev = m[k][k];
  }
  x[6] = sign > 0 ? m[5][5] : mpz_class(-m[5][5]);  // D, the determinant of columns 0..5
  // Rows of m are combinations of the original rows (upper triangle only is meaningful).
  for (int j = 5; j >= 0; --j) {
    mpz_class rhs = -x[6] * m[j][6];
    for (int l = j + 1; l < 6; ++l) rhs -= m[j][l] * x[l];
    mpz_divexact(x[j].get_mpz_t(), rhs.get_mpz_t(), m[j][j].get_mpz_t());
  }
  return true;
}

}  // namespace

bool hyperplane_if_independent(const IntegerPoints& pts, const std::array<int, 6>& idx, IntegerHyperplane& h) {
  // Null vector x of the 6x7 rows (W_i, -d_i), in the cofactor orientation.
  std::array<mpz_class, 7> x;
  if (!null_vector_by_elimination(pts, idx, x)) x = null_vector_by_cofactors(pts, idx);
  mpz_class g = 0;
  for (const auto& v : x) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), v.get_mpz_t());
  if (g == 0) return false;
  for (int i = 0; i < 6; ++i) mpz_divexact(h.normal[i].get_mpz_t(), x[i].get_mpz_t(), g.get_mpz_t());
  // x = (a, b) with a.W - b d = 0, since the last column holds -d.
  mpz_divexact(h.offset.get_mpz_t(), x[6].get_mpz_t(), g.get_mpz_t());
  return true;
}

IntegerHyperplane hyperplane_through(const IntegerPoints& pts, const std::array<int, 6>& idx) {
  IntegerHyperplane h;
  if (!hyperplane_if_independent(pts, idx, h))
    throw InternalError("hyperplane_through: the six points are affinely dependent");
  return h;
}

int side(const IntegerPoints& pts, std::size_t p, const IntegerHyperplane& h) {
  mpz_class s = -h.offset * pts.denominators[p];
  for (int i = 0; i < 6; ++i) s += h.normal[i] * pts.coords[p][i];
  return sgn(s);
}

int exact_affine_rank(const std::vector<Wrench<Exact>>& points, const RunControl& control) {
  if (points.empty()) return -1;
  std::vector<std::array<Exact, 6>> rows;
  rows.reserve(points.size() - 1);
  for (std::size_t p = 1; p < points.size(); ++p) {
    std::array<Exact, 6> r;
    for (int i = 0; i < 6; ++i) r[i] = points[p][i] - points[0][i];
    rows.push_back(r);
  }
  int rank = 0;
  for (int col = 0; col < 6 && rank < static_cast<int>(rows.size()); ++col) {
    std::size_t piv = rank;
    while (piv < rows.size() && rows[piv][col] == 0) ++piv;
    if (piv == rows.size()) continue;
    std::swap(rows[rank], rows[piv]);
    for (std::size_t r = rank + 1; r < rows.size(); ++r) {
      control.check();
      if (rows[r][col] == 0) continue;
      Exact f = rows[r][col] / rows[rank][col];
      for (int j = col; j < 6; ++j) rows[r][j] -= f * rows[rank][j];
    }
    ++rank;
  }
  return rank;
}

}  // namespace certgrasp::internal
