#include "certgrasp/internal/integer_hyperplane.hpp"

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

IntegerHyperplane hyperplane_through(const IntegerPoints& pts, const std::array<int, 6>& idx) {
  // Null vector x of the 6x7 rows (W_i, -d_i): x_k = (-1)^k det(rows without column k).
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
  mpz_class g = 0;
  for (const auto& v : x) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), v.get_mpz_t());
  if (g == 0) throw InternalError("hyperplane_through: the six points are affinely dependent");
  IntegerHyperplane h;
  for (int i = 0; i < 6; ++i) mpz_divexact(h.normal[i].get_mpz_t(), x[i].get_mpz_t(), g.get_mpz_t());
  // x = (a, b) with a.W - b d = 0, since the last column holds -d.
  mpz_divexact(h.offset.get_mpz_t(), x[6].get_mpz_t(), g.get_mpz_t());
  return h;
}

int side(const IntegerPoints& pts, std::size_t p, const IntegerHyperplane& h) {
  mpz_class s = -h.offset * pts.denominators[p];
  for (int i = 0; i < 6; ++i) s += h.normal[i] * pts.coords[p][i];
  return sgn(s);
}

int exact_affine_rank(const std::vector<Wrench<Exact>>& points) {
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
      if (rows[r][col] == 0) continue;
      Exact f = rows[r][col] / rows[rank][col];
      for (int j = col; j < 6; ++j) rows[r][j] -= f * rows[rank][j];
    }
    ++rank;
  }
  return rank;
}

}  // namespace certgrasp::internal
