// Tests of src/icr/zone_lp.hpp: the rational upper bound of a square root (t >= 0, t^2 >= x
// exactly, and tight), and the zone LP max s s.t. sum_w lambda_w A_kw - s >= t_k, lambda in the
// simplex, against closed forms and against cddlib's exact dual simplex (tests/oracle), an
// independent LP solver; the float LP against the exact optimum of the same data.

#include "icr/zone_lp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "icr/icr_test_support.hpp"
#include "oracle/cdd_hull.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using icr_test::rat;
using icr_test::sqrt_lower;
using test_support::pick;

TEST(ZoneLp, SqrtUpperBoundIsAnUpperBoundAndTight) {
  std::mt19937 g(20261223);
  int checked = 0;
  for (int e : {-700, -300, -60, -1, 0, 1, 40, 300, 900}) {
    for (int trial = 0; trial < 40; ++trial) {
      Exact x(mpz_class(pick(g, 1, 1000000)), mpz_class(pick(g, 1, 999983)));
      x.canonicalize();
      if (e >= 0) x *= Exact(mpz_class(1) << e);
      else x /= Exact(mpz_class(1) << -e);
      const Exact t = internal::sqrt_upper_bound(x);
      ASSERT_GE(sgn(t), 0);
      ASSERT_GE(t * t, x) << "t^2 < x for x = " << to_string(x);
      // Tight: t <= sqrt(x) (1 + 2^-60), i.e. t^2 <= x (1 + 2^-60)^2.
      const Exact slack = 1 + Exact(1, mpz_class(1) << 60);
      ASSERT_LE(t * t, x * slack * slack) << "bound too loose for x = " << to_string(x);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 360);
  // Perfect squares are hit exactly; 0 gives 0.
  EXPECT_EQ(internal::sqrt_upper_bound(rat(9, 4)), rat(3, 2));
  EXPECT_EQ(internal::sqrt_upper_bound(Exact(0)), Exact(0));
}

TEST(ZoneLp, ClosedFormTwoFacetsTwoWrenches) {
  // rows A = [[2r, 0], [0, 2r]], rhs (t, t): min(2r l, 2r (1 - l)) - t is largest at l = 1/2
  // for either sign of r (r > 0: the smaller coordinate is largest there; r < 0: the larger
  // |coordinate| is smallest there), so s* = r - t.
  for (const Exact& r : {rat(1), rat(7, 5), rat(-3, 2)})
    for (const Exact& t : {rat(0), rat(1, 3), rat(5)}) {
      const std::vector<std::vector<Exact>> rows{{2 * r, Exact(0)}, {Exact(0), 2 * r}};
      const Exact s = internal::zone_lp_optimum(rows, {t, t});
      EXPECT_EQ(s, r - t) << "r = " << to_string(r) << ", t = " << to_string(t);
    }
  // One row: the best single column.
  EXPECT_EQ(internal::zone_lp_optimum({{rat(1, 2), rat(3), rat(-4)}}, {rat(1)}), rat(2));
  // One column: the smallest margin over the rows.
  EXPECT_EQ(internal::zone_lp_optimum({{rat(5)}, {rat(2)}, {rat(9)}}, {rat(1), rat(1, 2), rat(3)}), rat(3, 2));
}

TEST(ZoneLp, ExactOptimumEqualsCddlib) {
  std::mt19937 g(424242);
  int positive = 0, negative = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = pick(g, 1, 7), K = pick(g, 1, 9);
    std::vector<std::vector<Exact>> rows(K, std::vector<Exact>(m));
    std::vector<Exact> rhs(K);
    for (int k = 0; k < K; ++k) {
      for (int w = 0; w < m; ++w) rows[k][w] = rat(pick(g, -40, 60), pick(g, 1, 13));
      rhs[k] = rat(pick(g, 0, 40), pick(g, 1, 11));
    }
    const Exact lib = internal::zone_lp_optimum(rows, rhs);
    const Exact ref = oracle::cdd_zone_lp_maximum(rows, rhs);
    ASSERT_EQ(lib, ref) << "trial " << trial;
    positive += sgn(lib) > 0;
    negative += sgn(lib) < 0;
    // The float LP on the same (here exactly representable after rounding) data.
    std::vector<std::vector<double>> rd(K, std::vector<double>(m));
    std::vector<double> td(K);
    for (int k = 0; k < K; ++k) {
      for (int w = 0; w < m; ++w) rd[k][w] = to_double(rows[k][w]);
      td[k] = to_double(rhs[k]);
    }
    EXPECT_NEAR(internal::zone_lp_optimum(rd, td), to_double(ref), 1e-9 * (1 + std::fabs(to_double(ref))));
  }
  EXPECT_GT(positive, 20) << "both signs must occur";
  EXPECT_GT(negative, 20);
}

TEST(ZoneLp, HugeAndTinyEntries) {
  // Entries of very different bit lengths (facet normals are long integers, wrenches long
  // rationals): still the exact optimum.
  std::mt19937 g(99);
  for (int trial = 0; trial < 30; ++trial) {
    const int m = pick(g, 2, 5), K = pick(g, 2, 6);
    std::vector<std::vector<Exact>> rows(K, std::vector<Exact>(m));
    std::vector<Exact> rhs(K);
    for (int k = 0; k < K; ++k) {
      const Exact scale = Exact(mpz_class(1) << pick(g, 0, 300)) / Exact(mpz_class(3) << pick(g, 0, 200));
      for (int w = 0; w < m; ++w) rows[k][w] = scale * rat(pick(g, -50, 80), pick(g, 1, 17));
      rhs[k] = scale * sqrt_lower(rat(pick(g, 1, 30), 7), 100);
    }
    ASSERT_EQ(internal::zone_lp_optimum(rows, rhs), oracle::cdd_zone_lp_maximum(rows, rhs)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace certgrasp
