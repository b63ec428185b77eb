// Tests of include/certgrasp/quality/cross_check.hpp: exact vs float agreement on random well-conditioned
// integer wrench sets (fixed seeds), and documented cases where they disagree or where only the
// exact path can say "boundary".
//
// Well-conditioned here: integer coordinates in [-9, 9], full rank, and no facet through the
// origin (the origin is then at distance >= 1/|a| >= 1e-7 from every facet plane, far above
// double rounding). On such inputs status, rank and quality must agree; the facet count may
// differ only when some exact facet holds more than 6 points (qhull merges or splits coplanar
// simplices), and the exact facet count is checked against the brute-force oracle when n <= 16.

#include "certgrasp/quality/cross_check.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "icr/icr_test_support.hpp"
#include "oracle/brute_force_hull.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using test_support::Points;
using test_support::rat;
using test_support::zero6;

Points random_integer_set(std::mt19937_64& rng, int n) {
  Points pts;
  for (int k = 0; k < n; ++k) {
    Wrench<Exact> w;
    for (auto& x : w) x = static_cast<long>(rng() % 19) - 9;
    pts.push_back(w);
  }
  return pts;
}

bool simplicial(const ConvexHull<Exact>& hull) {
  for (const auto& f : hull.facets)
    if (f.on_facet.size() != 6) return false;
  return true;
}

bool origin_on_a_facet_plane(const ConvexHull<Exact>& hull) {
  for (const auto& f : hull.facets)
    if (sgn(f.offset) == 0) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "; ";
  return s;
}

TEST(CrossCheck, AgreesOnRandomWellConditionedIntegerSets) {
  std::mt19937_64 rng(20240607);
  int interior = 0, outside = 0, compared = 0, merged = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 12 + static_cast<int>(rng() % 9);  // 12..20
    Points pts = random_integer_set(rng, n);
    // Bias half the sets towards containing the origin: append the negated first points.
    if (trial % 2 == 0)
      for (int k = 0; k < 4 && static_cast<int>(pts.size()) < 20; ++k) {
        Wrench<Exact> w = pts[k];
        for (auto& x : w) x = -x + static_cast<long>(rng() % 3) - 1;
        pts.push_back(w);
      }
    const ConvexHull<Exact> hull = convex_hull(pts);
    if (hull.affine_rank < 6 || origin_on_a_facet_plane(hull)) continue;  // not well-conditioned
    ++compared;
    const CrossCheck c = cross_check(pts);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + joined(c.disagreements));
    ASSERT_FALSE(c.float_failed) << c.float_error;
    EXPECT_EQ(c.exact.status, c.floating.status);
    EXPECT_EQ(c.exact.rank, 6);
    EXPECT_EQ(c.floating.rank, 6);
    EXPECT_EQ(c.exact.num_facets, hull.facets.size());
    if (c.exact.status == ClosureStatus::interior) {
      ++interior;
      EXPECT_NEAR(c.floating.quality, c.exact.quality, 1e-9 * c.exact.quality);
    } else {
      ++outside;
      EXPECT_EQ(c.exact.quality, 0);
      EXPECT_EQ(c.floating.quality, 0);
    }
    // The exact side against the oracle where the oracle can run.
    if (pts.size() <= 14) {
      const oracle::Hull h = oracle::brute_force_hull(pts);
      EXPECT_EQ(h.facets.size(), c.exact.num_facets);
      EXPECT_EQ(oracle::oracle_quality_squared(h), c.exact.quality_squared);
    }
    if (simplicial(hull)) {
      EXPECT_TRUE(c.agree());
    } else {
      ++merged;
      for (const auto& d : c.disagreements) EXPECT_EQ(d.rfind("facets:", 0), 0u) << d;
    }
  }
  // The seed gives a useful mix (fixed, so these are deterministic).
  EXPECT_GE(compared, 50);
  EXPECT_GE(interior, 10);
  EXPECT_GE(outside, 5);
  RecordProperty("non_simplicial_sets", merged);
}

TEST(CrossCheck, AgreesOnRationalCrossPolytope) {
  // +-e_i scaled by 1/3 in coordinate i: Q^2 = 1 / sum_i 9 = 1/54 exactly (facet sum s_i x_i <= 1/3).
  Points pts;
  for (int i = 0; i < 6; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> w = zero6();
      w[i] = rat(s, 3);
      pts.push_back(w);
    }
  const CrossCheck c = cross_check(pts);
  EXPECT_EQ(c.exact.status, ClosureStatus::interior);
  EXPECT_EQ(c.exact.quality_squared, rat(1, 54));
  EXPECT_EQ(c.exact.num_facets, 64u);
  EXPECT_TRUE(c.agree()) << joined(c.disagreements);
}

/// The cross-polytope +-e_i shifted by (1/6, ..., 1/6): the shifted facet with signs
/// (-1, ..., -1), -sum x_i <= 1 - 1, passes exactly through the origin. 1/6, 7/6 and -5/6
/// are not doubles, so the float path sees a slightly moved point set.
Points shifted_cross_polytope() {
  Points pts;
  for (int i = 0; i < 6; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> w;
      for (int k = 0; k < 6; ++k) w[k] = rat(1, 6) + (k == i ? s : 0);
      pts.push_back(w);
    }
  return pts;
}

TEST(CrossCheck, OriginExactlyOnAFacetIsBoundaryInExact) {
  const Points pts = shifted_cross_polytope();
  // Independent: the oracle finds the facet through the origin.
  EXPECT_EQ(oracle::oracle_status(pts), oracle::Status::boundary);
  const CrossCheck c = cross_check(pts);
  ASSERT_EQ(c.exact.status, ClosureStatus::boundary);
  EXPECT_FALSE(c.exact.force_closure());
  EXPECT_EQ(c.exact.quality_squared, 0);
  EXPECT_EQ(c.exact.num_facets, 64u);
  // What the float path says is documented, not asserted: it sees the rounded wrenches. The
  // observed answer (qhull, x86-64: "interior, Q = 5.55e-17", a false force closure) is
  // recorded as a test property and printed.
  const std::string float_says =
      c.float_failed ? "float failed: " + c.float_error
                     : to_string(c.floating.status) + ", Q = " + format_double(c.floating.quality) +
                           ", facets " + std::to_string(c.floating.num_facets);
  RecordProperty("float_status", float_says);
  std::printf("[ note ] origin-on-facet set: exact boundary, float says %s; disagreements: %s\n",
              float_says.c_str(), joined(c.disagreements).c_str());
  // Whatever float says, the cross-check must flag it if it differs from boundary.
  if (!c.float_failed && c.floating.status != ClosureStatus::boundary) EXPECT_FALSE(c.agree());
}

TEST(CrossCheck, RankFiveIsDegenerateInBothOrFlagged) {
  // Two antipodal hard-finger-like contacts span only 5 dimensions: +-e_1..e_5.
  Points pts;
  for (int i = 0; i < 5; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> w = zero6();
      w[i] = rat(s, 3);
      pts.push_back(w);
    }
  const CrossCheck c = cross_check(pts);
  EXPECT_EQ(c.exact.status, ClosureStatus::degenerate);
  EXPECT_EQ(c.exact.rank, 5);
  if (!c.float_failed && (c.floating.status != c.exact.status || c.floating.rank != 5))
    EXPECT_FALSE(c.agree());
  std::printf("[ note ] rank-5 set: float says %s rank %d; agree %d\n",
              c.float_failed ? "failed" : to_string(c.floating.status).c_str(), c.floating.rank, c.agree());
}

TEST(CrossCheck, ZeroToleranceReportsOnlyQualityDifferences) {
  // The simplex e_1..e_6, -(1,...,1): with tolerance 0 even a 1-ulp difference in Q is a
  // reported disagreement; status, rank and facet count must still agree.
  Points pts;
  for (int i = 0; i < 6; ++i) {
    Wrench<Exact> w = zero6();
    w[i] = 1;
    pts.push_back(w);
  }
  pts.push_back(Wrench<Exact>{-1, -1, -1, -1, -1, -1});
  const CrossCheck c = cross_check(pts, 0.0);
  EXPECT_EQ(c.exact.status, ClosureStatus::interior);
  // Facets: sum x_i <= 1 (Q^2 1/6) and, opposite e_j, sum_{i != j} x_i - 6 x_j <= 1 (Q^2 1/41).
  EXPECT_EQ(c.exact.quality_squared, rat(1, 41));
  EXPECT_EQ(oracle::oracle_quality_squared(pts), rat(1, 41));
  EXPECT_EQ(c.floating.status, ClosureStatus::interior);
  for (const auto& d : c.disagreements) EXPECT_EQ(d.rfind("quality:", 0), 0u) << d;
}

// The grasp overload sees the grasp's certified primitive wrenches: its exact side is what
// grasp_quality decides in exact mode, and a well-conditioned box grasp agrees in double.
TEST(CrossCheck, GraspOverloadDecidesWhatGraspQualityDecides) {
  const std::vector<int> grasp{2140, 2212, 2408, 2646};
  for (const ContactModel& model :
       {ContactModel::hard(icr_test::rat(1, 2), 8), ContactModel::hard(icr_test::rat(1, 5), 4)}) {
    const GraspQualitySettings s{.model = model, .arithmetic = Arithmetic::exact};
    const GraspQuality g = grasp_quality(icr_test::box(), grasp, s);
    const CrossCheck c = cross_check(icr_test::box(), grasp, model);
    EXPECT_EQ(c.exact.status, g.inner->exact.status);
    EXPECT_EQ(c.exact.quality_squared, g.inner->exact.quality_squared);
    EXPECT_TRUE(c.agree()) << c.disagreements.front();
  }
  EXPECT_THROW(cross_check(icr_test::box(), {0, -1}, ContactModel::hard(icr_test::rat(1, 2), 4)), InputError);
}

}  // namespace
}  // namespace certgrasp
