// Tests of src/hull/boundary_certificate.hpp, the completeness certificate both
// hull engines must pass (docs/design.md section 3, proof P3). A correct boundary is accepted and gives
// the facets of an independent construction; each broken proposal is rejected by the step of the
// proof it violates: a missing simplex (no cycle), a duplicated or tripled simplex (a cycle whose
// non-degenerate members do not all face outwards), a simplex off the boundary (no supporting
// hyperplane), and one simplex per facet of a few facets only (incomplete, and not a cycle).
// Step 1 in both forms (docs/design.md P5.9): the interval form proves simplicial facets with no
// integer hyperplane until one is asked for, and with affine groups knows which wrenches lie on a
// facet; the integer form leaves the rounding residues of wrenches on a facet to integers; a
// boundary proposed twice keeps its 64 distinct facets.

#include "hull/boundary_certificate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/hull_checks.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using internal::ProposedSimplex;
using test_support::cross_polytope;
using test_support::expect_same_facets;
using test_support::pick;
using test_support::random_odd_denominators;

/// Its boundary, written from the definition: for every sign pattern, the points s_i e_i.
std::vector<ProposedSimplex> cross_polytope_boundary() {
  std::vector<ProposedSimplex> out;
  for (int mask = 0; mask < 64; ++mask) {
    ProposedSimplex s;
    for (int i = 0; i < 6; ++i) s.vertices[i] = 2 * i + ((mask >> i) & 1);
    s.group = mask;
    out.push_back(s);
  }
  return out;
}

bool certify(const std::vector<Wrench<Exact>>& pts, const std::vector<ProposedSimplex>& s, bool filters,
             ConvexHull<Exact>* out = nullptr, std::string* why = nullptr) {
  ConvexHull<Exact> hull;
  std::string reason;
  FilterStats stats;
  const bool ok = internal::certify_boundary(pts, s, filters, hull, reason, stats);
  if (ok) EXPECT_TRUE(reason.empty());
  if (!ok) EXPECT_FALSE(reason.empty());
  if (out) *out = hull;
  if (why) *why = reason;
  return ok;
}

TEST(BoundaryCertificate, AcceptsTheCrossPolytopeWithItsSixtyFourFacets) {
  const auto pts = cross_polytope();
  for (bool filters : {false, true}) {
    ConvexHull<Exact> hull;
    ASSERT_TRUE(certify(pts, cross_polytope_boundary(), filters, &hull));
    ASSERT_EQ(hull.facets.size(), 64u);
    EXPECT_EQ(hull.affine_rank, 6);
    // Facet s.x = 1 for every sign vector s, with the six points s_i e_i on it.
    std::set<std::vector<int>> normals;
    for (const auto& f : hull.facets) {
      EXPECT_EQ(f.offset, 1);
      EXPECT_EQ(f.on_facet.size(), 6u);
      std::vector<int> n;
      for (const auto& x : f.normal) {
        EXPECT_TRUE(x == 1 || x == -1);
        n.push_back(static_cast<int>(x.get_num().get_si()));
      }
      normals.insert(n);
    }
    EXPECT_EQ(normals.size(), 64u);
  }
}

TEST(BoundaryCertificate, RejectsAMissingSimplex) {
  const auto pts = cross_polytope();
  for (int drop : {0, 17, 63}) {
    auto s = cross_polytope_boundary();
    s.erase(s.begin() + drop);
    for (bool filters : {false, true}) EXPECT_FALSE(certify(pts, s, filters)) << "dropped " << drop;
  }
}

TEST(BoundaryCertificate, RejectsDuplicatedAndTripledSimplices) {
  const auto pts = cross_polytope();
  // Pillows: one simplex per facet of seven facets, each twice. Every ridge is then shared by two
  // copies of one simplex, which only an inward copy could cancel: a cycle of degree zero.
  std::vector<ProposedSimplex> pillows;
  for (int k = 0; k < 7; ++k) {
    const ProposedSimplex s = cross_polytope_boundary()[9 * k];
    pillows.push_back(s);
    pillows.push_back(s);
  }
  std::string why;
  EXPECT_FALSE(certify(pts, pillows, true, nullptr, &why));
  // The whole boundary with one simplex tripled: ridges of four, which only cancel if one copy
  // faces inwards.
  auto tripled = cross_polytope_boundary();
  tripled.push_back(tripled[5]);
  tripled.push_back(tripled[5]);
  for (bool filters : {false, true}) EXPECT_FALSE(certify(pts, tripled, filters));
  // Doubled: ridges of three (odd), never a cycle.
  auto doubled = cross_polytope_boundary();
  doubled.push_back(doubled[5]);
  EXPECT_FALSE(certify(pts, doubled, true));
}

TEST(BoundaryCertificate, RejectsASimplexOffTheBoundary) {
  // Add the origin as a point and replace one boundary simplex by one through the origin: its
  // hyperplane has points on both sides.
  auto pts = cross_polytope();
  pts.push_back(Wrench<Exact>{0, 0, 0, 0, 0, 0});
  auto s = cross_polytope_boundary();
  s[3].vertices[0] = 12;
  for (bool filters : {false, true}) EXPECT_FALSE(certify(pts, s, filters));
  // A vertex index out of range or repeated is refused, not read.
  auto bad = cross_polytope_boundary();
  bad[0].vertices[1] = bad[0].vertices[0];
  EXPECT_FALSE(certify(cross_polytope(), bad, true));
  bad = cross_polytope_boundary();
  bad[0].vertices[1] = 99;
  EXPECT_FALSE(certify(cross_polytope(), bad, true));
  EXPECT_FALSE(certify(cross_polytope(), {}, true));
}

// A proposal that is a perfect outward cycle of its own vertices, but not of the whole set: the
// boundary of the cross-polytope while the points also hold the doubled cross-polytope. Every
// proposed hyperplane s.x = 1 has 2 s_i e_i above it, so only the supporting-hyperplane step can
// refuse it (flipping every facet keeps the cycle and the orientations consistent).
TEST(BoundaryCertificate, RejectsAnInnerCycleThatDoesNotSupportAllPoints) {
  auto pts = cross_polytope();
  for (const auto& w : cross_polytope()) {
    Wrench<Exact> d = w;
    for (auto& x : d) x *= 2;
    pts.push_back(d);
  }
  for (bool filters : {false, true}) {
    std::string why;
    EXPECT_FALSE(certify(pts, cross_polytope_boundary(), filters, nullptr, &why));
    EXPECT_NE(why.find("separates"), std::string::npos) << why;
  }
}

// Random simplicial polytopes: the boundary read off the exact engine's facets (each facet holds
// exactly six points in general position) is accepted and reproduces them; dropping any one
// simplex, or all but seven, is rejected.
TEST(BoundaryCertificate, RandomSimplicialPolytopes) {
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> c(-1000, 1000);
  int polytopes = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Wrench<Exact>> pts(10 + trial);
    for (auto& w : pts)
      for (auto& x : w) x = Exact(c(rng), 97);
    const ConvexHull<Exact> ref = convex_hull<Exact>(pts);
    std::vector<ProposedSimplex> s;
    bool simplicial = true;
    for (const auto& f : ref.facets) {
      if (f.on_facet.size() != 6) simplicial = false;
      ProposedSimplex p;
      std::copy_n(f.on_facet.begin(), 6, p.vertices.begin());
      s.push_back(p);
    }
    if (!simplicial) continue;
    ++polytopes;
    ConvexHull<Exact> got;
    ASSERT_TRUE(certify(pts, s, true, &got));
    ASSERT_EQ(got.facets.size(), ref.facets.size());
    for (std::size_t k = 0; k < ref.facets.size(); ++k) {
      EXPECT_EQ(got.facets[k].normal, ref.facets[k].normal);
      EXPECT_EQ(got.facets[k].offset, ref.facets[k].offset);
      EXPECT_EQ(got.facets[k].on_facet, ref.facets[k].on_facet);
    }
    auto missing = s;
    missing.erase(missing.begin() + static_cast<long>(trial % s.size()));
    EXPECT_FALSE(certify(pts, missing, trial % 2 == 0));
    std::vector<ProposedSimplex> few(s.begin(), s.begin() + 7);
    EXPECT_FALSE(certify(pts, few, true));
  }
  EXPECT_GE(polytopes, 8);
}

/// The boundary of a simplicial exact hull, one simplex per facet, all in group `group` or (group
/// < 0) each in its own group; false when some facet holds more than six points.
bool simplicial_boundary(const ConvexHull<Exact>& ref, long group, std::vector<ProposedSimplex>& out) {
  out.clear();
  for (const auto& f : ref.facets) {
    if (f.on_facet.size() != 6) return false;
    ProposedSimplex p;
    std::copy_n(f.on_facet.begin(), 6, p.vertices.begin());
    p.group = group < 0 ? static_cast<long>(out.size()) : group;
    out.push_back(p);
  }
  return true;
}

// Coordinates k/q with odd q are not doubles, so every double side value of a vertex is a rounding
// residue. In interval form no vertex is tested and no integer hyperplane is made until the hull
// is asked for; then exactly one per facet, and the facets equal the exact engine's.
TEST(BoundaryCertificate, IntervalFormMakesIntegerPlanesOnlyWhenAsked) {
  int polytopes = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937 g(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto pts = random_odd_denominators(g, pick(g, 8, 14));
    const ConvexHull<Exact> ref = convex_hull<Exact>(pts);
    std::vector<ProposedSimplex> s;
    if (!simplicial_boundary(ref, -1, s)) continue;
    ++polytopes;
    internal::CertifiedBoundary boundary;
    std::string reason;
    FilterStats stats;
    ASSERT_TRUE(internal::certify_boundary(pts, s, true, boundary, reason, stats)) << reason;
    EXPECT_EQ(stats.interval_facets, ref.facets.size());
    EXPECT_EQ(stats.exact_planes, 0u);
    EXPECT_EQ(stats.exact_fallbacks, 0u);
    for (std::size_t k = 0; k < boundary.size(); ++k) EXPECT_FALSE(boundary.has_plane(k));
    expect_same_facets(boundary.hull(stats), ref);
    EXPECT_EQ(stats.exact_planes, ref.facets.size());
  }
  EXPECT_GE(polytopes, 8);
}

// The centroid of each facet's vertices added as a point: every facet then holds a seventh point
// exactly, which no enclosure can place, so every hyperplane is made in integer form. The double
// side values of the vertices and centroids are rounding residues (about 1e-17, the coordinates
// k/q are not doubles) within the side filter's bound, so they are decided in integers (exactly
// 0); a filter that took a residue for a side would see both sides of every facet and reject
// the hull (a hull fallback).
TEST(BoundaryCertificate, IntegerFormLeavesResiduesOfPointsOnAFacetToIntegers) {
  int polytopes = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937 g(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto pts = random_odd_denominators(g, pick(g, 8, 12));
    const ConvexHull<Exact> base = convex_hull<Exact>(pts);
    std::vector<ProposedSimplex> s;
    if (!simplicial_boundary(base, -1, s)) continue;
    ++polytopes;
    for (const auto& f : base.facets) {
      Wrench<Exact> c{};
      for (int p : f.on_facet)
        for (int i = 0; i < 6; ++i) c[i] += pts[p][i] / 6;
      pts.push_back(c);
    }
    FilterStats stats;
    expect_same_facets(filtered_convex_hull(pts, &stats), convex_hull<Exact>(pts));
    EXPECT_EQ(stats.hull_fallbacks, 0u) << stats.hull_fallback_reason;
    EXPECT_GE(stats.exact_fallbacks, 7 * base.facets.size());
  }
  EXPECT_GE(polytopes, 8);
}

// The whole boundary proposed twice, each copy in its own group: every ridge lies in four
// simplices whose orientations cancel (a cycle of degree 2), so the certificate may accept it,
// but only with the 64 distinct facets: a facet is known by the exact set of wrenches on it.
TEST(BoundaryCertificate, ABoundaryProposedTwiceKeepsItsDistinctFacets) {
  const auto pts = cross_polytope();
  auto twice = cross_polytope_boundary();
  for (ProposedSimplex s : cross_polytope_boundary()) {
    s.group += 64;
    twice.push_back(s);
  }
  ConvexHull<Exact> hull;
  ASSERT_TRUE(certify(pts, twice, true, &hull));
  EXPECT_EQ(hull.facets.size(), 64u);
  // One copy of the boundary alone: all 64 facets in interval form.
  internal::CertifiedBoundary boundary;
  std::string reason;
  FilterStats stats;
  ASSERT_TRUE(internal::certify_boundary(pts, cross_polytope_boundary(), true, boundary, reason, stats));
  EXPECT_EQ(stats.interval_facets, 64u);
}

}  // namespace
}  // namespace certgrasp
