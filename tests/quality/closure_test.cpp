// Tests of include/certgrasp/quality/closure.hpp: force-closure status, Ferrari-Canny Q^2 in closed form
// and against the brute-force oracle (tests/oracle/brute_force_hull.hpp), and sqrt_nearest.

#include "certgrasp/quality/closure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "hull/boundary_certificate.hpp"
#include "oracle/brute_force_hull.hpp"
#include "support/hull_checks.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using namespace test_support;  // Points, rat, zero6, cross_polytope, as<T>, ... (wrench_fixtures.hpp)

Wrench<Exact> make(std::initializer_list<Exact> v) {
  Wrench<Exact> w = zero6();
  int i = 0;
  for (const auto& x : v) w[i++] = x;
  return w;
}

Points affine(Points pts, const Exact& scale, const Wrench<Exact>& shift) {
  for (auto& p : pts)
    for (int i = 0; i < 6; ++i) p[i] = scale * p[i] + shift[i];
  return pts;
}

template <class T>
ClosureResult<T> closure_of(const Points& pts) {
  return evaluate_closure(convex_hull<T>(as<T>(pts)));
}

/// Q^2 within a relative 1e-12 in float, exactly in exact mode.
template <class T>
void expect_quality_squared(const ClosureResult<T>& r, const Exact& want) {
  if constexpr (is_exact_v<T>) {
    EXPECT_EQ(r.quality_squared, want);
    EXPECT_EQ(r.quality, sqrt_nearest(want));
  } else {
    const double w = to_double(want);
    EXPECT_NEAR(r.quality_squared, w, 1e-12 * w);
    EXPECT_NEAR(r.quality, std::sqrt(w), 1e-12 * std::sqrt(w));
  }
}

/// The result is self-consistent with the hull it came from.
template <class T>
void expect_consistent(const ClosureResult<T>& r, const ConvexHull<T>& h) {
  EXPECT_EQ(r.rank, h.affine_rank);
  EXPECT_EQ(r.num_facets, h.facets.size());
  EXPECT_EQ(r.force_closure(), r.status == ClosureStatus::interior);
  if (r.status != ClosureStatus::interior) {
    EXPECT_EQ(r.quality_squared, T(0));
    EXPECT_EQ(r.quality, 0.0);
    EXPECT_EQ(r.closest_facet, -1);
    return;
  }
  ASSERT_GE(r.closest_facet, 0);
  ASSERT_LT(r.closest_facet, static_cast<int>(h.facets.size()));
  const auto& f = h.facets[r.closest_facet];
  T n2 = f.normal[0] * f.normal[0];
  for (int i = 1; i < 6; ++i) n2 += f.normal[i] * f.normal[i];
  const T q2 = f.offset * f.offset / n2;
  if constexpr (is_exact_v<T>) {
    EXPECT_EQ(q2, r.quality_squared);
  } else {
    EXPECT_NEAR(q2, r.quality_squared, 1e-15);
  }
  for (const auto& g : h.facets) {
    T m2 = g.normal[0] * g.normal[0];
    for (int i = 1; i < 6; ++i) m2 += g.normal[i] * g.normal[i];
    const T p2 = g.offset * g.offset / m2;
    if constexpr (is_exact_v<T>) {
      EXPECT_GE(p2, r.quality_squared);
    } else {
      EXPECT_GE(p2, r.quality_squared - 1e-15);
    }
  }
}

// ----------------------------------------------------------------------------------------------

template <class T>
class ClosureTest : public ::testing::Test {};

struct ModeName {
  template <class T>
  static std::string GetName(int) {
    return is_exact_v<T> ? "Exact" : "Float";
  }
};

using Modes = ::testing::Types<Exact, Float>;
TYPED_TEST_SUITE(ClosureTest, Modes, ModeName);

TYPED_TEST(ClosureTest, CrossPolytopeIsInteriorWithQSquaredOneSixth) {
  using T = TypeParam;
  const auto h = convex_hull<T>(as<T>(cross_polytope()));
  const auto r = evaluate_closure(h);
  EXPECT_EQ(r.status, ClosureStatus::interior);
  EXPECT_TRUE(r.force_closure());
  EXPECT_EQ(r.rank, 6);
  EXPECT_EQ(r.num_facets, 64u);
  expect_quality_squared(r, rat(1, 6));
  expect_consistent(r, h);
}

TYPED_TEST(ClosureTest, ScaledCrossPolytope) {
  using T = TypeParam;
  for (const Exact& s : {Exact(3), rat(1, 4), rat(5, 2)}) {
    SCOPED_TRACE("scale " + to_string(s));
    const auto r = closure_of<T>(affine(cross_polytope(), s, zero6()));
    EXPECT_EQ(r.status, ClosureStatus::interior);
    expect_quality_squared(r, Exact(s * s / 6));
  }
}

TYPED_TEST(ClosureTest, ShiftedCrossPolytope) {
  using T = TypeParam;
  // Facets s . x <= 1 + s . t: the nearest is at (1 - |t|_1) / sqrt(6).
  const Wrench<Exact> t = make({rat(1, 8), rat(-1, 16), 0, rat(1, 32), 0, 0});
  const auto h = convex_hull<T>(as<T>(affine(cross_polytope(), 1, t)));
  const auto r = evaluate_closure(h);
  EXPECT_EQ(r.status, ClosureStatus::interior);
  const Exact q = 1 - rat(1, 8) - rat(1, 16) - rat(1, 32);  // 25/32
  expect_quality_squared(r, Exact(q * q / 6));                   // 625/6144
  expect_consistent(r, h);
  // The nearest facets have s = -sign(t) where t != 0 (s free elsewhere: 8 of them).
  ASSERT_GE(r.closest_facet, 0);
  const auto& f = h.facets[r.closest_facet];
  EXPECT_LT(sign_of(f.normal[0]), 0);
  EXPECT_GT(sign_of(f.normal[1]), 0);
  EXPECT_LT(sign_of(f.normal[3]), 0);
}

TYPED_TEST(ClosureTest, HypercubeAndShiftedHalfCube) {
  using T = TypeParam;
  auto r = closure_of<T>(hypercube());
  EXPECT_EQ(r.status, ClosureStatus::interior);
  expect_quality_squared(r, Exact(1));
  // Half-size cube shifted by (1/4, 0, ..., -1/8): nearest face at 1/2 - 1/4 = 1/4.
  r = closure_of<T>(affine(hypercube(), rat(1, 2), make({rat(1, 4), 0, 0, 0, 0, rat(-1, 8)})));
  EXPECT_EQ(r.status, ClosureStatus::interior);
  expect_quality_squared(r, rat(1, 16));
}

TYPED_TEST(ClosureTest, SimplexQSquaredIsOneOver41) {
  using T = TypeParam;
  // Facets sum(x) <= 1 (Q^2 1/6) and sum(x) - 7 x_i <= 1 (normal with 5 ones and a -6: 1/41).
  const auto h = convex_hull<T>(as<T>(simplex()));
  const auto r = evaluate_closure(h);
  EXPECT_EQ(r.status, ClosureStatus::interior);
  expect_quality_squared(r, rat(1, 41));
  expect_consistent(r, h);
  EXPECT_EQ(oracle::oracle_quality_squared(simplex()), rat(1, 41));
}

TYPED_TEST(ClosureTest, OriginOnAFacetIsBoundary) {
  using T = TypeParam;
  // Shift -(1/4)(1,1,1,1,0,0) puts the origin on four facets (dyadic: exact in double too).
  const Wrench<Exact> t = make({rat(-1, 4), rat(-1, 4), rat(-1, 4), rat(-1, 4), 0, 0});
  const Points pts = affine(cross_polytope(), 1, t);
  const auto h = convex_hull<T>(as<T>(pts));
  const auto r = evaluate_closure(h);
  if constexpr (is_exact_v<T>) {
    EXPECT_EQ(r.status, ClosureStatus::boundary);
  } else {
    // qhull's offsets of those facets are rounded values of 0; the status then depends on their
    // signs. Only the cases a user could get are allowed: never a confident positive quality.
    EXPECT_NE(r.status, ClosureStatus::degenerate);
    EXPECT_LE(r.quality, 1e-12);
  }
  expect_consistent(r, h);
  EXPECT_EQ(oracle::oracle_status(pts), oracle::Status::boundary);
}

TYPED_TEST(ClosureTest, OriginOutside) {
  using T = TypeParam;
  const Points pts = affine(cross_polytope(), 1, make({2, 0, 0, 0, 0, 0}));
  const auto h = convex_hull<T>(as<T>(pts));
  const auto r = evaluate_closure(h);
  EXPECT_EQ(r.status, ClosureStatus::outside);
  EXPECT_FALSE(r.force_closure());
  EXPECT_EQ(r.rank, 6);
  expect_consistent(r, h);
  // Barely outside: shift by 1 + 1/64 along e_1.
  const auto r2 = closure_of<T>(affine(cross_polytope(), 1, make({rat(65, 64), 0, 0, 0, 0, 0})));
  EXPECT_EQ(r2.status, ClosureStatus::outside);
  // Barely inside: shift by 1 - 1/64: Q = (1/64)/sqrt(6).
  const auto r3 = closure_of<T>(affine(cross_polytope(), 1, make({rat(63, 64), 0, 0, 0, 0, 0})));
  EXPECT_EQ(r3.status, ClosureStatus::interior);
  expect_quality_squared(r3, rat(1, 64 * 64 * 6));
}

TYPED_TEST(ClosureTest, DegenerateReportsTheRank) {
  using T = TypeParam;
  // The cross-polytope without +-e_6 (rank 5), a 3D octahedron, one point, no points.
  Points five = cross_polytope();
  five.resize(10);
  Points three = cross_polytope();
  three.resize(6);
  const Points one = {make({1, 2, 3, 4, 5, 6})};
  struct Case {
    Points pts;
    int rank;
  };
  for (const auto& c : {Case{five, 5}, Case{three, 3}, Case{one, 0}, Case{Points{}, -1}}) {
    SCOPED_TRACE(std::to_string(c.pts.size()) + " points");
    const auto h = convex_hull<T>(as<T>(c.pts));
    const auto r = evaluate_closure(h);
    EXPECT_EQ(r.status, ClosureStatus::degenerate);
    EXPECT_FALSE(r.force_closure());
    EXPECT_EQ(r.rank, c.rank);
    EXPECT_EQ(r.num_facets, 0u);
    expect_consistent(r, h);
    if (!c.pts.empty()) {
      EXPECT_EQ(oracle::oracle_status(c.pts), oracle::Status::degenerate);
    }
  }
  // The rank-5 set contains the origin in its relative interior: still degenerate, not
  // boundary (docs/design.md section 3: rank < 6 comes first).
  EXPECT_EQ(closure_of<T>(five).status, ClosureStatus::degenerate);
}

// ----------------------------------------------------------------------------------------------
// Exact mode against the oracle on random sets.

/// Small integer points, recentred so that the origin is inside, on a facet or outside.
Points random_grasp(std::mt19937& g, int n, int where) {
  Points pts;
  for (int k = 0; k < n; ++k) {
    Wrench<Exact> w;
    for (auto& x : w) x = pick(g, -3, 3);
    pts.push_back(w);
  }
  Wrench<Exact> t = zero6();
  if (where == 1) {
    // Move the centroid of some facet's points to the origin: origin on that facet.
    const auto o = oracle::brute_force_hull(pts);
    if (!o.facets.empty()) {
      const auto& f = o.facets[pick(g, 0, static_cast<int>(o.facets.size()) - 1)];
      for (int p : f.on_facet)
        for (int i = 0; i < 6; ++i) t[i] -= pts[p][i] / static_cast<int>(f.on_facet.size());
    }
  } else if (where == 2) {
    t[pick(g, 0, 5)] = pick(g, 0, 1) ? 4 : -4;  // likely outside
  } else {
    for (auto& x : t) x = rat(pick(g, -1, 1), pick(g, 2, 5));  // small rational offset
  }
  for (auto& p : pts)
    for (int i = 0; i < 6; ++i) {
      p[i] += t[i];
      p[i].canonicalize();
    }
  return pts;
}

TEST(Closure, ExactMatchesOracleOnRandomSets) {
  int count[4] = {0, 0, 0, 0};
  for (std::uint32_t seed = 1; seed <= 24; ++seed) {
    std::mt19937 g(seed);
    const Points pts = random_grasp(g, pick(g, 9, 14), static_cast<int>(seed % 3));
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto o = oracle::brute_force_hull(pts);
    const auto h = convex_hull<Exact>(pts);
    const auto r = evaluate_closure(h);
    EXPECT_EQ(r.status, from_oracle(oracle::oracle_status(o)));
    EXPECT_EQ(r.rank, o.affine_rank);
    EXPECT_EQ(r.quality_squared, oracle::oracle_quality_squared(o));
    expect_consistent(r, h);
    ++count[static_cast<int>(r.status)];
  }
  // All three full-dimensional outcomes must be exercised.
  EXPECT_GE(count[static_cast<int>(ClosureStatus::interior)], 4);
  EXPECT_GE(count[static_cast<int>(ClosureStatus::boundary)], 4);
  EXPECT_GE(count[static_cast<int>(ClosureStatus::outside)], 4);
}

// ----------------------------------------------------------------------------------------------
// Filtered mode: the exact answer, bit for bit (status, rank, Q^2, Q, the facet reported).

void expect_filtered_equals_exact(const Points& pts, FilterStats& stats) {
  const auto exact = evaluate_closure(convex_hull<Exact>(pts));
  const auto filtered = evaluate_closure(filtered_convex_hull(pts, &stats), Arithmetic::filtered, &stats);
  EXPECT_EQ(filtered.status, exact.status);
  EXPECT_EQ(filtered.rank, exact.rank);
  EXPECT_EQ(filtered.quality_squared, exact.quality_squared);
  EXPECT_EQ(filtered.quality, exact.quality);
  EXPECT_EQ(filtered.closest_facet, exact.closest_facet);
  EXPECT_EQ(filtered.num_facets, exact.num_facets);
  // Without the hull (P5.9): the same answers and the same closest hyperplane, from both modes.
  for (Arithmetic mode : {Arithmetic::filtered, Arithmetic::exact}) {
    SCOPED_TRACE(to_string(mode));
    const auto c = certified_closure(pts, mode, &stats);
    EXPECT_EQ(c.status, exact.status);
    EXPECT_EQ(c.rank, exact.rank);
    EXPECT_EQ(c.quality_squared, exact.quality_squared);
    EXPECT_EQ(c.quality, exact.quality);
    EXPECT_EQ(c.num_facets, exact.num_facets);
    EXPECT_EQ(c.closest_facet, -1);
    EXPECT_EQ(c.closest_plane.normal, exact.closest_plane.normal);
    EXPECT_EQ(c.closest_plane.offset, exact.closest_plane.offset);
    EXPECT_EQ(c.closest_plane.on_facet, exact.closest_plane.on_facet);
    if (exact.force_closure()) {
      const ConvexHull<Exact> hull = convex_hull<Exact>(pts);
      const auto& want = hull.facets[exact.closest_facet];
      EXPECT_EQ(c.closest_plane.normal, want.normal);
      EXPECT_EQ(c.closest_plane.offset, want.offset);
    }
  }
}

/// With the contacts as affine groups (P5.9): certified_closure gives the exact answer, and the
/// certified boundary, made into a hull, has the exact facets with their exact incidences. So do
/// groups that are not contacts (labels by index parity): dimensions are computed, not assumed.
void expect_grouped_equals_exact(const WrenchSet<Exact>& w, FilterStats& stats) {
  const ConvexHull<Exact> hull = convex_hull<Exact>(w.wrenches);
  const auto exact = evaluate_closure(hull);
  const auto c = certified_closure(w, Arithmetic::filtered, &stats);
  EXPECT_EQ(c.status, exact.status);
  EXPECT_EQ(c.quality_squared, exact.quality_squared);
  EXPECT_EQ(c.num_facets, exact.num_facets);
  EXPECT_EQ(c.closest_plane.on_facet, exact.closest_plane.on_facet);
  std::vector<std::vector<int>> contacts(static_cast<std::size_t>(w.num_contacts)), parity(2);
  for (std::size_t p = 0; p < w.size(); ++p) {
    contacts[static_cast<std::size_t>(w.contact_of[p])].push_back(static_cast<int>(p));
    parity[p % 2].push_back(static_cast<int>(p));
  }
  for (const auto* groups : {&contacts, &parity}) {
    internal::CertifiedBoundary boundary;
    std::string reason;
    if (!internal::filtered_boundary(w.wrenches, boundary, reason, stats, {}, *groups)) continue;
    test_support::expect_same_facets(boundary.hull(stats), hull);
  }
}

TEST(Closure, FilteredEqualsExactOnRandomSets) {
  FilterStats stats;
  for (std::uint32_t seed = 1; seed <= 150; ++seed) {
    std::mt19937 g(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_filtered_equals_exact(random_grasp(g, pick(g, 7, 16), static_cast<int>(seed % 3)), stats);
  }
  EXPECT_EQ(stats.hulls, 300u);  // the hull, then certified_closure in filtered mode
  EXPECT_GT(stats.interval_facets, 0u);
  ::testing::Test::RecordProperty("hull_fallbacks", static_cast<int>(stats.hull_fallbacks));
}

// Grasps on meshes with every model and both linearisations: the cone edges of a contact are
// exactly coplanar, so many wrenches lie exactly on facets (the filter's hardest case).
TEST(Closure, FilteredEqualsExactOnMeshGrasps) {
  const std::string dir = std::string(CERTGRASP_SOURCE_DIR) + "/data/";
  const std::vector<ContactModel> models = {
      ContactModel::hard(rat(1, 2), 4), ContactModel::hard(rat(3, 10), 5, Linearisation::outer),
      ContactModel::sfl(rat(1, 2), rat(1, 5), 4), ContactModel::sfe(rat(1, 2), rat(1, 5), 3, 1),
      ContactModel::sfe(rat(2, 5), rat(1, 4), 3, 2, Linearisation::outer)};
  FilterStats stats;
  std::size_t grasps = 0, planes_plain = 0, planes_grouped = 0;
  for (const char* mesh : {"box.off", "cylinder.off", "ellipsoid.off"}) {
    const GraspObject object = GraspObject::from_mesh(read_mesh(dir + mesh));
    std::mt19937 g(7);
    for (const ContactModel& model : models) {
      for (int k = 0; k < 6; ++k) {
        std::vector<int> idx;
        const int n = k % 4 == 0 ? 2 : (k % 4 == 1 ? 3 : 4);
        for (int c = 0; c < n; ++c) idx.push_back(pick(g, 0, static_cast<int>(object.num_points()) - 1));
        SCOPED_TRACE(std::string(mesh) + " grasp " + std::to_string(k));
        const auto w = primitive_wrenches(object.contacts<Exact>(idx), model, object.torque_frame<Exact>());
        expect_filtered_equals_exact(w.wrenches, stats);
        expect_grouped_equals_exact(w, stats);
        FilterStats plain, grouped;
        certified_closure(w.wrenches, Arithmetic::filtered, &plain);
        certified_closure(w, Arithmetic::filtered, &grouped);
        EXPECT_LE(grouped.exact_planes, plain.exact_planes);
        planes_plain += plain.exact_planes;
        planes_grouped += grouped.exact_planes;
        ++grasps;
      }
    }
  }
  EXPECT_EQ(stats.hulls, 5 * grasps);
  EXPECT_LT(planes_grouped, planes_plain);  // the contacts' groups place wrenches on facets
  EXPECT_LT(stats.hull_fallbacks, grasps);  // most hulls are certified from double
  EXPECT_GT(stats.interval_facets, 0u);
  ::testing::Test::RecordProperty("hull_fallbacks", static_cast<int>(stats.hull_fallbacks));
}

// Soft-finger cones make qhull's triangulation put some ridges in four simplices (zero-volume
// ones among them); the certificate accepts such a ridge when its orientations cancel.
TEST(Closure, FilteredCertifiesSoftFingerHullsFromDouble) {
  const GraspObject object = GraspObject::from_mesh(read_mesh(std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off"));
  const auto w = primitive_wrenches(object.contacts<Exact>({2140, 2212, 2408, 2646}),
                                    ContactModel::sfe(rat(1, 2), rat(1, 5), 4, 2), object.torque_frame<Exact>());
  FilterStats stats;
  expect_filtered_equals_exact(w.wrenches, stats);
  EXPECT_EQ(stats.hull_fallbacks, 0u) << stats.hull_fallback_reason;
  // With the contacts as groups, the certificate finds the quadrilateral faces of each contact's
  // primitive polytope (the extra wrenches of a merged facet) and proves every facet in interval
  // form; without groups the merged facets need integer hyperplanes.
  FilterStats grouped, plain;
  const auto c = certified_closure(w, Arithmetic::filtered, &grouped);
  certified_closure(w.wrenches, Arithmetic::filtered, &plain);
  EXPECT_EQ(grouped.interval_facets, c.num_facets);
  EXPECT_LT(grouped.exact_planes, plain.exact_planes);
}

TEST(Closure, FloatAgreesWithExactOnClearCutSets) {
  int compared = 0, interior = 0;
  for (std::uint32_t seed = 50; seed < 66; ++seed) {
    std::mt19937 g(seed);
    const Points pts = random_grasp(g, pick(g, 9, 14), static_cast<int>(seed % 2) * 2);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto he = convex_hull<Exact>(pts);
    const auto re = evaluate_closure(he);
    if (re.status == ClosureStatus::degenerate) continue;
    // Clear-cut at double precision: the signed distance min_k b_k/|a_k| of the origin to the
    // facets is at least 1e-6 away from 0.
    double margin = std::numeric_limits<double>::infinity();
    for (const auto& f : he.facets) {
      Exact n2 = 0;
      for (const auto& a : f.normal) n2 += a * a;
      margin = std::min(margin, to_double(f.offset) / std::sqrt(to_double(n2)));
    }
    if (std::abs(margin) < 1e-6) continue;
    const auto rf = closure_of<Float>(pts);
    EXPECT_EQ(rf.status, re.status);
    EXPECT_EQ(rf.rank, re.rank);
    EXPECT_NEAR(rf.quality_squared, to_double(re.quality_squared),
                1e-9 * std::max(1.0, to_double(re.quality_squared)));
    ++compared;
    interior += re.status == ClosureStatus::interior;
  }
  EXPECT_GE(compared, 10);
  EXPECT_GE(interior, 4);
}

// Where float is wrong: an origin exactly on a facet whose points have non-dyadic coordinates.
// The six cyclic shifts of (v1, v2, v3, 0, 0, 0) with v1 + v2 + v3 = 0 lie on sum(x) = 0 and
// have the origin as centroid; with -e_1..-e_6 below, sum(x) <= 0 is a facet through the origin.
// Rounded to double they lie on sum(x) = S with S = fl(v1) + fl(v2) + fl(v3).
Points cyclic_facet_through_origin(const Exact& v1, const Exact& v2) {
  const Exact v[3] = {v1, v2, Exact(-v1 - v2)};
  Points pts;
  for (int s = 0; s < 6; ++s) {
    Wrench<Exact> w = zero6();
    for (int j = 0; j < 3; ++j) w[(s + j) % 6] = v[j];
    pts.push_back(w);
  }
  for (int i = 0; i < 6; ++i) {
    Wrench<Exact> w = zero6();
    w[i] = -1;
    pts.push_back(w);
  }
  return pts;
}

TEST(Closure, RoundingAFacetThroughTheOriginMakesItOutside) {
  // (1/10, 1/3, -13/30): S = -2^-55 < 0, so the rounded points are NOT force closure either way,
  // but the exact input is boundary and the rounded one outside.
  const Points pts = cyclic_facet_through_origin(rat(1, 10), rat(1, 3));
  const auto r = closure_of<Exact>(pts);
  EXPECT_EQ(r.status, ClosureStatus::boundary);
  EXPECT_EQ(oracle::oracle_status(pts), oracle::Status::boundary);

  const Points rp = rounded(pts);
  EXPECT_EQ(oracle::oracle_status(rp), oracle::Status::outside);
  const auto rr = closure_of<Exact>(rp);
  EXPECT_EQ(rr.status, ClosureStatus::outside);

  const auto rf = closure_of<Float>(pts);  // qhull on the same doubles: recorded, not asserted
  ::testing::Test::RecordProperty("float_status", to_string(rf.status));
}

TEST(Closure, RoundingErrorsThatCancelKeepTheOriginOnTheFacet) {
  // (1/3, 1/5, -8/15): the three rounding errors cancel exactly (S = 0), so the exact hull of
  // the doubles still has the origin on a facet. qhull computes that facet's offset with
  // roundoff; what it says is recorded, not asserted.
  // A seventh point on the facet, (1/7, 2/7, 0, -3/7, 0, 0), also rounds to sum 0. (With it,
  // qhull 2020.2 was seen to answer "interior" for these doubles, whose exact answer is
  // "boundary".)
  Points pts = cyclic_facet_through_origin(rat(1, 3), rat(1, 5));
  for (bool seventh : {false, true}) {
    SCOPED_TRACE(seventh ? "with a seventh point" : "six points");
    if (seventh) {
      Wrench<Exact> w = zero6();
      w[0] = rat(1, 7), w[1] = rat(2, 7), w[3] = rat(-3, 7);
      pts.insert(pts.begin() + 6, w);
    }
    EXPECT_EQ(closure_of<Exact>(pts).status, ClosureStatus::boundary);
    const Points rp = rounded(pts);
    EXPECT_EQ(oracle::oracle_status(rp), oracle::Status::boundary);
    EXPECT_EQ(closure_of<Exact>(rp).status, ClosureStatus::boundary);
    const auto rf = closure_of<Float>(pts);
    const std::string tag = seventh ? "_seven" : "_six";
    ::testing::Test::RecordProperty("float_status" + tag, to_string(rf.status));
    ::testing::Test::RecordProperty("float_quality" + tag, format_double(rf.quality));
  }
}

TEST(Closure, StatusNames) {
  EXPECT_EQ(to_string(ClosureStatus::interior), "interior");
  EXPECT_EQ(to_string(ClosureStatus::boundary), "boundary");
  EXPECT_EQ(to_string(ClosureStatus::outside), "outside");
  EXPECT_EQ(to_string(ClosureStatus::degenerate), "degenerate");
}

// ----------------------------------------------------------------------------------------------
// sqrt_nearest.

/// d is the double nearest to sqrt(q): q lies between the squares of the midpoints from d to
/// its neighbours (d > 0).
void expect_correctly_rounded(const Exact& q, double d) {
  ASSERT_GT(d, 0);
  const double up = std::nextafter(d, std::numeric_limits<double>::infinity());
  const double down = std::nextafter(d, 0.0);
  const Exact hi = (Exact(d) + Exact(up)) / 2, lo = (Exact(d) + Exact(down)) / 2;
  EXPECT_LE(lo * lo, q) << "sqrt_nearest(" << to_string(q) << ") = " << format_double(d) << " too big";
  EXPECT_GE(hi * hi, q) << "sqrt_nearest(" << to_string(q) << ") = " << format_double(d) << " too small";
}

TEST(SqrtNearest, PerfectSquaresAreExact) {
  EXPECT_EQ(sqrt_nearest(Exact(0)), 0.0);
  EXPECT_EQ(sqrt_nearest(Exact(1)), 1.0);
  EXPECT_EQ(sqrt_nearest(Exact(4)), 2.0);
  EXPECT_EQ(sqrt_nearest(rat(9, 4)), 1.5);
  EXPECT_EQ(sqrt_nearest(rat(1, 16)), 0.25);
  EXPECT_EQ(sqrt_nearest(rat(49, 64)), 0.875);
  mpz_class big;
  mpz_ui_pow_ui(big.get_mpz_t(), 10, 40);
  EXPECT_EQ(sqrt_nearest(Exact(big)), 1e20);  // 10^20 is a double
  // sqrt(10^-40) = 10^-20 exactly, not a double: the nearest double is the literal 1e-20.
  EXPECT_EQ(sqrt_nearest(1 / Exact(big)), 1e-20);
  expect_correctly_rounded(1 / Exact(big), sqrt_nearest(1 / Exact(big)));
}

TEST(SqrtNearest, TwoGivesTheDoubleNearestSqrt2) {
  // IEEE sqrt is correctly rounded, and 2 is a double.
  EXPECT_EQ(sqrt_nearest(Exact(2)), std::sqrt(2.0));
  EXPECT_EQ(sqrt_nearest(Exact(2)), 1.4142135623730951);
  expect_correctly_rounded(Exact(2), sqrt_nearest(Exact(2)));
}

TEST(SqrtNearest, AgreesWithStdSqrtOnDoubles) {
  std::mt19937_64 g(11);
  for (int k = 0; k < 2000; ++k) {
    // Random positive finite doubles: any mantissa, biased exponent 0 (subnormal) to 2046.
    const std::uint64_t exponent = g() % 2047;
    const std::uint64_t bits = (g() & 0x000FFFFFFFFFFFFFull) | (exponent << 52);
    if (bits == 0) continue;
    double x;
    std::memcpy(&x, &bits, sizeof x);
    ASSERT_TRUE(std::isfinite(x) && x > 0);
    EXPECT_EQ(sqrt_nearest(Exact(x)), std::sqrt(x)) << format_double(x);
  }
}

TEST(SqrtNearest, CorrectlyRoundedOnNonDoubleRationals) {
  std::mt19937 g(13);
  for (int k = 0; k < 500; ++k) {
    Exact q(mpz_class(static_cast<unsigned long>(g()) + 1), mpz_class(static_cast<unsigned long>(g() % 100000) + 1));
    q.canonicalize();
    expect_correctly_rounded(q, sqrt_nearest(q));
  }
  expect_correctly_rounded(rat(1, 3), sqrt_nearest(rat(1, 3)));
  expect_correctly_rounded(rat(1, 6), sqrt_nearest(rat(1, 6)));
  expect_correctly_rounded(rat(625, 6144), sqrt_nearest(rat(625, 6144)));
}

TEST(SqrtNearest, Monotone) {
  // Increasing rationals around 2 at a spacing finer than a double ulp, and a wide sweep.
  double prev = 0;
  const Exact base(2);
  mpz_class den;
  mpz_ui_pow_ui(den.get_mpz_t(), 2, 60);
  for (int k = -200; k <= 200; ++k) {
    const double d = sqrt_nearest(base + rat(k * 37, 1) / Exact(den));
    EXPECT_GE(d, prev);
    prev = d;
  }
  prev = 0;
  for (int k = 1; k <= 400; ++k) {
    const double d = sqrt_nearest(rat(k * k * 3 + 1, 7));
    EXPECT_GT(d, prev);
    prev = d;
  }
}

TEST(SqrtNearest, NegativeThrows) { EXPECT_THROW(sqrt_nearest(rat(-1, 3)), Error); }

}  // namespace
}  // namespace certgrasp
