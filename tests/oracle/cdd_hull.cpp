#include "oracle/cdd_hull.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#ifndef GMPRATIONAL
#error "cdd_hull.cpp needs GMPRATIONAL: it uses cddlib's GMP rational variant (libcddgmp)"
#endif
#include <cddlib/setoper.h>
#include <cddlib/cdd.h>

namespace certgrasp::oracle {

namespace {

static_assert(std::is_same_v<mytype, mpq_t>, "cddlib must be the GMP rational variant");

using Row = std::vector<Exact>;

/// Affine rank by rational Gaussian elimination of the differences p_i - p_0; -1 for no points.
int rank_of(const std::vector<Wrench<Exact>>& points) {
  if (points.empty()) return -1;
  std::vector<Row> m;
  for (std::size_t p = 1; p < points.size(); ++p) {
    Row r(6);
    for (int i = 0; i < 6; ++i) r[i] = points[p][i] - points[0][i];
    m.push_back(std::move(r));
  }
  int rank = 0;
  for (int c = 0; c < 6 && rank < static_cast<int>(m.size()); ++c) {
    std::size_t p = static_cast<std::size_t>(rank);
    while (p < m.size() && sgn(m[p][c]) == 0) ++p;
    if (p == m.size()) continue;
    std::swap(m[static_cast<std::size_t>(rank)], m[p]);
    const Row& pivot = m[static_cast<std::size_t>(rank)];
    for (std::size_t i = static_cast<std::size_t>(rank) + 1; i < m.size(); ++i) {
      if (sgn(m[i][c]) == 0) continue;
      const Exact f = m[i][c] / pivot[c];
      for (int j = c; j < 6; ++j) m[i][j] -= f * pivot[j];
    }
    ++rank;
  }
  return rank;
}

/// Scales (normal, offset) by a positive rational to coprime integers.
void to_coprime_integers(Wrench<Exact>& normal, Exact& offset) {
  mpz_class den = 1, g = 0;
  for (auto& a : normal) {
    a.canonicalize();
    mpz_lcm(den.get_mpz_t(), den.get_mpz_t(), a.get_den_mpz_t());
  }
  offset.canonicalize();
  mpz_lcm(den.get_mpz_t(), den.get_mpz_t(), offset.get_den_mpz_t());
  for (auto& a : normal) {
    a *= den;
    mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), a.get_num_mpz_t());
  }
  offset *= den;
  mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), offset.get_num_mpz_t());
  if (g == 0) throw std::runtime_error("cdd_convex_hull: cddlib returned the zero row");
  for (auto& a : normal) a /= g;
  offset /= g;
}

Exact dot(const Wrench<Exact>& a, const Wrench<Exact>& x) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * x[i];
  return s;
}

bool facet_less(const CddFacet& a, const CddFacet& b) {
  for (int i = 0; i < 6; ++i)
    if (a.normal[i] != b.normal[i]) return a.normal[i] < b.normal[i];
  return a.offset < b.offset;
}

bool facet_equal(const CddFacet& a, const CddFacet& b) { return a.normal == b.normal && a.offset == b.offset; }

std::mutex& cdd_mutex() {
  static std::mutex m;
  return m;
}

void initialise_cdd() {
  static std::once_flag once;
  std::call_once(once, [] { dd_set_global_constants(); });
}

struct MatrixDeleter {
  void operator()(dd_MatrixPtr m) const { dd_FreeMatrix(m); }
};
struct PolyhedraDeleter {
  void operator()(dd_PolyhedraPtr p) const { dd_FreePolyhedra(p); }
};
using MatrixHandle = std::unique_ptr<std::remove_pointer_t<dd_MatrixPtr>, MatrixDeleter>;
using PolyhedraHandle = std::unique_ptr<std::remove_pointer_t<dd_PolyhedraPtr>, PolyhedraDeleter>;

void check(dd_ErrorType err, const char* what) {
  if (err != dd_NoError)
    throw std::runtime_error(std::string("cdd_convex_hull: ") + what + " failed (dd_ErrorType " +
                             std::to_string(static_cast<int>(err)) + ")");
}

/// One row b + c . x >= 0 of cddlib's H-representation.
struct HRow {
  Exact b;
  Wrench<Exact> c;
};

/// cddlib's H-representation of the points' hull (double description, V -> H): the inequality
/// rows and the number of equation (linearity) rows.
std::pair<std::vector<HRow>, long> cdd_inequalities(const std::vector<Wrench<Exact>>& points) {
  initialise_cdd();
  const std::lock_guard<std::mutex> lock(cdd_mutex());

  const MatrixHandle input(dd_CreateMatrix(static_cast<dd_rowrange>(points.size()), 7));
  if (!input) throw std::runtime_error("cdd_convex_hull: dd_CreateMatrix failed");
  input->representation = dd_Generator;
  input->numbtype = dd_Rational;
  // Row p is (1, p) scaled by a positive rational to coprime integers: the same generator of the
  // homogenised cone (so the same H-representation), and cheaper rational arithmetic in cddlib.
  for (std::size_t p = 0; p < points.size(); ++p) {
    Wrench<Exact> x = points[p];
    Exact one = 1;
    to_coprime_integers(x, one);
    dd_set(input->matrix[p][0], one.get_mpq_t());
    for (int i = 0; i < 6; ++i) dd_set(input->matrix[p][i + 1], x[i].get_mpq_t());
  }

  dd_ErrorType err = dd_NoError;
  const PolyhedraHandle poly(dd_DDMatrix2Poly(input.get(), &err));
  check(err, "dd_DDMatrix2Poly");
  if (!poly) throw std::runtime_error("cdd_convex_hull: dd_DDMatrix2Poly returned nothing");
  const MatrixHandle h(dd_CopyInequalities(poly.get()));
  if (!h) throw std::runtime_error("cdd_convex_hull: dd_CopyInequalities returned nothing");
  if (h->colsize != 7) throw std::runtime_error("cdd_convex_hull: cddlib changed the column count");

  std::vector<HRow> rows;
  const long equations = set_card(h->linset);
  for (dd_rowrange r = 0; r < h->rowsize; ++r) {
    if (set_member(r + 1, h->linset)) continue;
    HRow row;
    row.b = Exact(h->matrix[r][0]);
    for (int i = 0; i < 6; ++i) row.c[i] = Exact(h->matrix[r][i + 1]);
    rows.push_back(std::move(row));
  }
  return {std::move(rows), equations};
}

}  // namespace

CddHull cdd_convex_hull(const std::vector<Wrench<Exact>>& points) {
  CddHull hull;
  hull.affine_rank = rank_of(points);
  if (points.empty()) return hull;

  auto [rows, equations] = cdd_inequalities(points);
  if (equations != 6 - hull.affine_rank)
    throw std::runtime_error("cdd_convex_hull: cddlib found " + std::to_string(equations) +
                             " equations for affine rank " + std::to_string(hull.affine_rank));
  if (hull.affine_rank < 6) return hull;

  // Redundancy, decided exactly here (cddlib's LP-based dd_MatrixCanonicalize is far too slow on
  // these degenerate inputs): a valid row is a facet iff the points on it span a 5-flat; other
  // valid rows (lower faces, the constant row 1 >= 0) are implied by the facets and dropped, and
  // a row some point violates means cddlib was misused.
  for (auto& row : rows) {
    // b + c . x >= 0  <=>  (-c) . x <= b.
    CddFacet f;
    for (int i = 0; i < 6; ++i) f.normal[i] = -row.c[i];
    f.offset = std::move(row.b);
    const bool constant =
        std::all_of(f.normal.begin(), f.normal.end(), [](const Exact& a) { return sgn(a) == 0; });
    if (constant) {
      if (sgn(f.offset) < 0) throw std::runtime_error("cdd_convex_hull: cddlib returned an infeasible row");
      continue;
    }
    to_coprime_integers(f.normal, f.offset);
    std::vector<Wrench<Exact>> on;
    for (const auto& p : points) {
      const int s = cmp(dot(f.normal, p), f.offset);
      if (s > 0) throw std::runtime_error("cdd_convex_hull: a point violates a cddlib inequality");
      if (s == 0) on.push_back(p);
    }
    if (rank_of(on) == 5) hull.facets.push_back(std::move(f));
  }
  std::sort(hull.facets.begin(), hull.facets.end(), facet_less);
  hull.facets.erase(std::unique(hull.facets.begin(), hull.facets.end(), facet_equal), hull.facets.end());
  return hull;
}

ClosureStatus cdd_status(const CddHull& hull) {
  if (hull.affine_rank < 6) return ClosureStatus::degenerate;
  bool on = false;
  for (const auto& f : hull.facets) {
    if (sgn(f.offset) < 0) return ClosureStatus::outside;
    if (sgn(f.offset) == 0) on = true;
  }
  return on ? ClosureStatus::boundary : ClosureStatus::interior;
}

Exact cdd_quality_squared(const CddHull& hull) {
  if (cdd_status(hull) != ClosureStatus::interior) return 0;
  bool first = true;
  Exact best = 0;
  for (const auto& f : hull.facets) {
    const Exact q = f.offset * f.offset / dot(f.normal, f.normal);
    if (first || q < best) best = q;
    first = false;
  }
  return best;
}

Exact cdd_zone_lp_maximum(const std::vector<std::vector<Exact>>& rows, const std::vector<Exact>& rhs) {
  if (rows.empty() || rows.size() != rhs.size() || rows.front().empty())
    throw std::invalid_argument("cdd_zone_lp_maximum: at least one row and one column");
  const std::size_t m = rows.front().size(), K = rows.size();
  initialise_cdd();
  const std::lock_guard<std::mutex> lock(cdd_mutex());
  // Variables x = (lambda_0 .. lambda_{m-1}, s); each row of M is b + A x >= 0 (column 0 is b).
  const auto n_rows = static_cast<dd_rowrange>(K + m + 1);
  const MatrixHandle M(dd_CreateMatrix(n_rows, static_cast<dd_colrange>(m + 2)));
  if (!M) throw std::runtime_error("cdd_zone_lp_maximum: dd_CreateMatrix failed");
  M->representation = dd_Inequality;
  M->numbtype = dd_Rational;
  auto put = [&](std::size_t r, std::size_t c, const Exact& v) { dd_set(M->matrix[r][c], v.get_mpq_t()); };
  for (std::size_t k = 0; k < K; ++k) {
    if (rows[k].size() != m) throw std::invalid_argument("cdd_zone_lp_maximum: ragged rows");
    // -rhs_k + sum_w rows[k][w] lambda_w - s >= 0, times the lcm L of the row's denominators
    // (integers keep cddlib's tableau short; the coefficient of s becomes -L).
    mpz_class L = rhs[k].get_den();
    for (const Exact& v : rows[k]) mpz_lcm(L.get_mpz_t(), L.get_mpz_t(), v.get_den_mpz_t());
    const Exact scale(L);
    put(k, 0, -rhs[k] * scale);
    for (std::size_t w = 0; w < m; ++w) put(k, w + 1, rows[k][w] * scale);
    put(k, m + 1, -scale);
  }
  for (std::size_t w = 0; w < m; ++w) put(K + w, w + 1, Exact(1));  // lambda_w >= 0
  put(K + m, 0, Exact(-1));  // sum lambda - 1 = 0, an equation
  for (std::size_t w = 0; w < m; ++w) put(K + m, w + 1, Exact(1));
  set_addelem(M->linset, static_cast<long>(K + m + 1));
  M->objective = dd_LPmax;
  dd_set(M->rowvec[m + 1], Exact(1).get_mpq_t());
  dd_ErrorType err = dd_NoError;
  const std::unique_ptr<std::remove_pointer_t<dd_LPPtr>, void (*)(dd_LPPtr)> lp(dd_Matrix2LP(M.get(), &err),
                                                                                 dd_FreeLPData);
  check(err, "dd_Matrix2LP");
  if (!lp) throw std::runtime_error("cdd_zone_lp_maximum: dd_Matrix2LP returned nothing");
  dd_LPSolve(lp.get(), dd_DualSimplex, &err);
  check(err, "dd_LPSolve");
  if (lp->LPS != dd_Optimal) throw std::runtime_error("cdd_zone_lp_maximum: the LP is not solved to optimality");
  Exact v;
  mpq_set(v.get_mpq_t(), lp->optvalue);
  return v;
}

}  // namespace certgrasp::oracle
