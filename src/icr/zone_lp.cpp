#include "icr/zone_lp.hpp"

#include <CGAL/Gmpz.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include "certgrasp/errors.hpp"
#include "numeric/mpfr.hpp"

namespace certgrasp::internal {

Exact sqrt_upper_bound(const Exact& x) {
  CERTGRASP_ASSERT(sgn(x) >= 0, "square root of a negative number");
  if (sgn(x) == 0) return Exact(0);
  MpfrNumber a(128), r(64);
  mpfr_set_q(a.get(), x.get_mpq_t(), MPFR_RNDU);
  mpfr_sqrt(r.get(), a.get(), MPFR_RNDU);
  const Exact t = r.exact();
  CERTGRASP_ASSERT(sgn(t) >= 0 && t * t >= x, "the upward square root is not an upper bound");
  return t;
}

namespace {

// Variables 0..m-1 are lambda (>= 0 by default), m is s (free); constraint k < K is row k
// (>= rhs), constraint K is sum lambda = 1. CGAL minimises, so the objective is -s.
template <class NT>
CGAL::Quadratic_program<NT> zone_program(std::size_t m) {
  CGAL::Quadratic_program<NT> lp(CGAL::LARGER, true, NT(0), false, NT(0));
  lp.set_l(static_cast<int>(m), false);
  lp.set_c(static_cast<int>(m), NT(-1));
  return lp;
}

}  // namespace

Exact zone_lp_optimum(const std::vector<std::vector<Exact>>& rows, const std::vector<Exact>& rhs) {
  CERTGRASP_ASSERT(!rows.empty() && rows.size() == rhs.size() && !rows.front().empty(), "zone LP shape");
  const std::size_t m = rows.front().size();
  const int K = static_cast<int>(rows.size());
  using NT = CGAL::Gmpz;
  CGAL::Quadratic_program<NT> lp = zone_program<NT>(m);
  for (int k = 0; k < K; ++k) {
    // Row k times the lcm L of its denominators: the same constraint, in integers; the
    // coefficient of s becomes -L, so s keeps its meaning and the optimum is unchanged.
    mpz_class L = rhs[k].get_den();
    for (const Exact& v : rows[k]) mpz_lcm(L.get_mpz_t(), L.get_mpz_t(), v.get_den_mpz_t());
    for (std::size_t w = 0; w < m; ++w) {
      const mpz_class e = rows[k][w].get_num() * (L / rows[k][w].get_den());
      if (sgn(e) != 0) lp.set_a(static_cast<int>(w), k, NT(e.get_mpz_t()));
    }
    lp.set_a(static_cast<int>(m), k, NT(mpz_class(-L).get_mpz_t()));
    lp.set_b(k, NT(mpz_class(rhs[k].get_num() * (L / rhs[k].get_den())).get_mpz_t()));
  }
  for (std::size_t w = 0; w < m; ++w) lp.set_a(static_cast<int>(w), K, NT(1));
  lp.set_r(K, CGAL::EQUAL);
  lp.set_b(K, NT(1));
  const CGAL::Quadratic_program_solution<NT> sol = CGAL::solve_linear_program(lp, NT());
  // Feasible (s very negative) and bounded (s <= max over the simplex of row 0 minus rhs 0).
  CERTGRASP_ASSERT(sol.is_optimal(), "the zone LP is feasible and bounded");
  const CGAL::Quotient<NT> obj = sol.objective_value();
  Exact s(mpz_class(obj.numerator().mpz()), mpz_class(obj.denominator().mpz()));
  s.canonicalize();
  return -s;
}

double zone_lp_optimum(const std::vector<std::vector<double>>& rows, const std::vector<double>& rhs) {
  CERTGRASP_ASSERT(!rows.empty() && rows.size() == rhs.size() && !rows.front().empty(), "zone LP shape");
  const std::size_t m = rows.front().size();
  const int K = static_cast<int>(rows.size());
  CGAL::Quadratic_program<double> lp = zone_program<double>(m);
  for (int k = 0; k < K; ++k) {
    for (std::size_t w = 0; w < m; ++w)
      if (rows[k][w] != 0) lp.set_a(static_cast<int>(w), k, rows[k][w]);
    lp.set_a(static_cast<int>(m), k, -1.0);
    lp.set_b(k, rhs[k]);
  }
  for (std::size_t w = 0; w < m; ++w) lp.set_a(static_cast<int>(w), K, 1.0);
  lp.set_r(K, CGAL::EQUAL);
  lp.set_b(K, 1.0);
  const CGAL::Quadratic_program_solution<CGAL::Gmpzf> sol = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  CERTGRASP_ASSERT(sol.is_optimal(), "the zone LP is feasible and bounded");
  return -CGAL::to_double(sol.objective_value());
}

}  // namespace certgrasp::internal
