// Tests of src/hull/boundary_certificate.hpp, the completeness certificate both
// hull engines must pass (docs/design.md section 3, proof P3). A correct boundary is accepted and gives
// the facets of an independent construction; each broken proposal is rejected by the step of the
// proof it violates: a missing simplex (no cycle), a duplicated or tripled simplex (a cycle whose
// non-degenerate members do not all face outwards), a simplex off the boundary (no supporting
// hyperplane), and one simplex per facet of a few facets only (incomplete, and not a cycle).

#include "hull/boundary_certificate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using internal::ProposedSimplex;
using test_support::cross_polytope;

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

}  // namespace
}  // namespace certgrasp
