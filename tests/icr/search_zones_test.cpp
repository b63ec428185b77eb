// Tests of include/certgrasp/icr/search_zones.hpp: F(i) is exactly the set of hull facets having a
// primitive wrench of contact i (checked against an incidence computed here from the hull's
// hyperplanes), the primitive zones are the facets through each boundary primitive, and the zone
// half-space tests agree with independent decisions: an exact squared comparison written here,
// a robust test by a different squaring route (A - sqrt(Y) > sqrt(X)), and a 1024-bit
// floating evaluation of a.x - Q_r |a| (resp. a.x - c|f||a_tau| - Q_r|a|) where its margin is
// large. The half-spaces are open: a.x == Q_r |a| exactly is outside. The filters of the filtered
// mode (the double zone filter, the interval primitives of region growing) give the exact
// decisions on real grasps, at exact boundaries too.

#include "certgrasp/icr/search_zones.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/icr/region_growing.hpp"
#include "icr/icr_test_support.hpp"
#include "oracle/cdd_hull.hpp"

namespace certgrasp {
namespace {

using namespace icr_test;

const std::vector<int> kBoxStart{2140, 2212, 2408, 2646};

struct StartHull {
  WrenchSet<Exact> w;
  ConvexHull<Exact> hull;
  ClosureResult<Exact> closure;
};

StartHull start_hull(const GraspObject& object, const ContactModel& model, const std::vector<int>& start) {
  StartHull s;
  s.w = primitive_wrenches(object.contacts<Exact>(start), model, object.torque_frame<Exact>());
  s.hull = convex_hull(s.w.wrenches);
  s.closure = evaluate_closure(s.hull);
  return s;
}

const StartHull& box_hard() {
  static const StartHull s = start_hull(box(), ContactModel::hard(rat(1, 2), 4), kBoxStart);
  return s;
}
const StartHull& box_sfl() {
  static const StartHull s = start_hull(box(), ContactModel::sfl(rat(1, 2), rat(1, 5), 4), kBoxStart);
  return s;
}
const std::vector<int>& fandisk_start() {
  static const std::vector<int> g = find_start_grasp(fandisk(), ContactModel::hard(rat(1, 2), 4));
  return g;
}
const StartHull& fandisk_hard() {
  static const StartHull s = start_hull(fandisk(), ContactModel::hard(rat(1, 2), 4), fandisk_start());
  return s;
}

// ---- 1024-bit floating evaluation (gmp mpf), an independent third opinion ---------------------

mpf_class to_mpf(const Exact& q) {
  mpf_class r(0, 1024);
  r = q;
  return r;
}
mpf_class mpf_sqrt_q(const Exact& q) {
  mpf_class r(0, 1024);
  mpf_sqrt(r.get_mpf_t(), to_mpf(q).get_mpf_t());
  return r;
}
/// Sign of a.x - c |f| |a_tau| - sqrt(qr2) |a| when it is clearly away from 0 (|margin| > 1e-200
/// times the scale), 0 when too close to call.
int mpf_margin_sign(const Wrench<Exact>& a, const Exact& qr2, const Exact& c, const Wrench<Exact>& x) {
  const Exact A = dot_exact(a, x);
  const Exact f2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  const Exact t2 = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
  mpf_class m(0, 1024), scale(0, 1024), tol(0, 1024);
  m = to_mpf(A) - to_mpf(c) * mpf_sqrt_q(f2 * t2) - mpf_sqrt_q(qr2 * dot_exact(a, a));
  scale = abs(to_mpf(A)) + mpf_sqrt_q(dot_exact(a, a) * dot_exact(x, x));
  tol = scale * mpf_class("1e-200", 1024);
  if (m > tol) return 1;
  if (m < -tol) return -1;
  return 0;
}

// ---- F(i) and the primitive zones against the hull incidence ---------------------------------

void check_zones_against_incidence(const StartHull& s, const Exact& qr2, InclusionRule rule,
                                   const Exact& dp_over_rho) {
  ASSERT_TRUE(s.closure.force_closure());
  const SearchZones<Exact> z = search_zones(s.hull, s.w, qr2, rule, dp_over_rho);
  EXPECT_EQ(z.qr_squared, qr2);
  EXPECT_EQ(z.rule, rule);
  EXPECT_EQ(z.position_term, dp_over_rho * dp_over_rho);
  EXPECT_EQ(z.robust(), sgn(dp_over_rho) != 0);
  // The hull's own incidence must be the exact one (independently recomputed here), and valid.
  const auto on = incidence(s.hull, s.w);
  ASSERT_EQ(z.facets.size(), s.hull.facets.size());
  for (std::size_t k = 0; k < s.hull.facets.size(); ++k) {
    const auto& f = s.hull.facets[k];
    std::vector<int> lib = f.on_facet;
    std::sort(lib.begin(), lib.end());
    EXPECT_EQ(lib, on[k]) << "facet " << k;
    EXPECT_GE(on[k].size(), 6u) << "a facet of a 6D hull holds at least 6 inputs";
    for (const auto& x : s.w.wrenches) ASSERT_LE(dot_exact(f.normal, x), f.offset) << "facet " << k << " is not a supporting hyperplane";
    EXPECT_GT(sgn(f.offset), 0) << "origin strictly inside";
    // The zone facet data.
    const ZoneFacet<Exact>& zf = z.facets[k];
    EXPECT_EQ(zf.normal, f.normal);
    EXPECT_EQ(zf.offset, f.offset);
    EXPECT_EQ(zf.threshold, qr2 * dot_exact(f.normal, f.normal));
    EXPECT_EQ(zf.torque_norm_sq, f.normal[3] * f.normal[3] + f.normal[4] * f.normal[4] + f.normal[5] * f.normal[5]);
  }
  ASSERT_EQ(z.contacts.size(), static_cast<std::size_t>(s.w.num_contacts));
  for (int c = 0; c < s.w.num_contacts; ++c) {
    SCOPED_TRACE("contact " + std::to_string(c));
    const ContactZones& cz = z.contacts[c];
    const ZoneData mine = independent_zones(s.hull, s.w, c);
    // F(c): same set, no duplicates.
    std::vector<int> lib = cz.facets;
    std::sort(lib.begin(), lib.end());
    EXPECT_TRUE(std::adjacent_find(lib.begin(), lib.end()) == lib.end()) << "F(i) lists a facet twice";
    EXPECT_EQ(lib, mine.global);
    // Facets outside F(c) hold no wrench of c (the complement, checked directly).
    const std::set<int> fset(lib.begin(), lib.end());
    for (std::size_t k = 0; k < on.size(); ++k)
      if (!fset.count(static_cast<int>(k))) {
        for (int p : on[k]) EXPECT_NE(s.w.contact_of[p], c) << "facet " << k << " holds a wrench of contact " << c;
      }
    // Primitive zones: one per boundary primitive, in primitive order, = facets through it.
    ASSERT_EQ(cz.primitive_zones.size(), mine.primitive_zones.size());
    ASSERT_EQ(cz.zone_primitive.size(), cz.primitive_zones.size());
    EXPECT_EQ(cz.zone_primitive, mine.zone_primitive);
    for (std::size_t j = 0; j < cz.primitive_zones.size(); ++j) {
      std::set<int> lib_zone, my_zone;
      for (int lf : cz.primitive_zones[j]) {
        ASSERT_GE(lf, 0);
        ASSERT_LT(lf, static_cast<int>(cz.facets.size()));
        lib_zone.insert(cz.facets[lf]);
      }
      for (int lf : mine.primitive_zones[j]) my_zone.insert(mine.global[lf]);
      EXPECT_EQ(lib_zone, my_zone) << "zone " << j;
      EXPECT_EQ(lib_zone.size(), cz.primitive_zones[j].size()) << "zone " << j << " lists a facet twice";
      EXPECT_FALSE(lib_zone.empty()) << "zone " << j;
    }
    // The union of the primitive zones is F(c).
    std::set<int> uni;
    for (const auto& zone : cz.primitive_zones)
      for (int lf : zone) uni.insert(cz.facets[lf]);
    EXPECT_EQ(uni, fset);
  }
}

TEST(IcrSearchZones, FacetsOfEachContactMatchHullIncidenceBoxHard) {
  const Exact qr2 = box_hard().closure.quality_squared / 4;
  check_zones_against_incidence(box_hard(), qr2, InclusionRule::primitive, Exact(0));
  check_zones_against_incidence(box_hard(), qr2, InclusionRule::paper, rat(1, 50));
}

TEST(IcrSearchZones, FacetsOfEachContactMatchHullIncidenceBoxSfl) {
  check_zones_against_incidence(box_sfl(), box_sfl().closure.quality_squared / 9, InclusionRule::primitive,
                                Exact(0));
}

TEST(IcrSearchZones, FacetsOfEachContactMatchHullIncidenceFandisk) {
  ASSERT_EQ(fandisk_start().size(), 4u);
  check_zones_against_incidence(fandisk_hard(), fandisk_hard().closure.quality_squared / 4,
                                InclusionRule::primitive, Exact(0));
}

TEST(IcrSearchZones, FloatZonesFollowTheFloatHull) {
  const ContactModel m = ContactModel::hard(rat(1, 2), 4);
  const WrenchSet<Float> w = primitive_wrenches(box().contacts<Float>(kBoxStart), m, box().torque_frame<Float>());
  const ConvexHull<Float> hull = convex_hull(w.wrenches);
  ASSERT_EQ(hull.affine_rank, 6);
  const Exact qr2 = rat(1, 400);
  const SearchZones<Float> z = search_zones(hull, w, qr2, InclusionRule::primitive, rat(1, 50));
  ASSERT_EQ(z.facets.size(), hull.facets.size());
  EXPECT_DOUBLE_EQ(z.position_term, 1.0 / 50);
  for (std::size_t k = 0; k < hull.facets.size(); ++k) {
    const double n2 = dot6(hull.facets[k].normal, hull.facets[k].normal);
    EXPECT_NEAR(z.facets[k].threshold, 0.05 * std::sqrt(n2), 1e-15);
  }
  for (int c = 0; c < 4; ++c) {
    std::set<int> expect;
    for (std::size_t k = 0; k < hull.facets.size(); ++k)
      for (int p : hull.facets[k].on_facet)
        if (w.contact_of[p] == c) expect.insert(static_cast<int>(k));
    const auto& f = z.contacts[c].facets;
    EXPECT_EQ(std::set<int>(f.begin(), f.end()), expect);
  }
}

// ---- in_zone_halfspace against independent decisions -----------------------------------------

/// Random rational wrenches near the start's wrenches (so that both outcomes occur).
std::vector<Wrench<Exact>> sample_wrenches(const WrenchSet<Exact>& w, int count, std::mt19937& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, w.size() - 1);
  std::uniform_int_distribution<long> small(-200, 200), scale(50, 150);
  std::vector<Wrench<Exact>> out;
  for (int i = 0; i < count; ++i) {
    Wrench<Exact> x = w.wrenches[pick(rng)];
    const Exact s = rat(scale(rng), 100);
    for (auto& v : x) v = s * v + rat(small(rng), 1000);
    out.push_back(x);
  }
  return out;
}

void compare_halfspaces(const StartHull& s, const Exact& qr2, const Exact& c, unsigned seed) {
  const SearchZones<Exact> z = search_zones(s.hull, s.w, qr2, InclusionRule::primitive, c);
  std::mt19937 rng(seed);
  const auto xs = sample_wrenches(s.w, 60, rng);
  int in = 0, out = 0, called = 0;
  for (const auto& x : xs) {
    for (std::size_t k = 0; k < z.facets.size(); ++k) {
      const auto& a = s.hull.facets[k].normal;
      const bool lib = in_zone_halfspace(z, static_cast<int>(k), x);
      const bool mine = sgn(c) == 0 ? halfspace_exact(a, qr2, x) : robust_halfspace_exact(a, qr2, c, x);
      ASSERT_EQ(lib, mine) << "facet " << k << ", c = " << to_string(c);
      const int m = mpf_margin_sign(a, qr2, c, x);
      if (m != 0) {
        ++called;
        ASSERT_EQ(mine, m > 0) << "the 1024-bit evaluation disagrees, facet " << k;
      }
      (lib ? in : out)++;
    }
  }
  EXPECT_GT(in, 50) << "the samples must exercise both outcomes";
  EXPECT_GT(out, 50);
  EXPECT_GT(called, (in + out) / 2);
}

TEST(IcrSearchZones, HalfspaceMatchesIndependentExactAndHighPrecision) {
  compare_halfspaces(box_hard(), box_hard().closure.quality_squared / 4, Exact(0), 11);
  compare_halfspaces(box_sfl(), box_sfl().closure.quality_squared / 4, Exact(0), 12);
}

TEST(IcrSearchZones, RobustHalfspaceMatchesIndependentExactAndHighPrecision) {
  compare_halfspaces(box_hard(), box_hard().closure.quality_squared / 4, rat(1, 50), 13);
  compare_halfspaces(box_sfl(), box_sfl().closure.quality_squared / 9, rat(3, 100), 14);
  compare_halfspaces(box_hard(), box_hard().closure.quality_squared / 100, rat(1, 5), 15);
}

/// floor and ceil of sqrt(q) * 10^30, as rationals / 10^30.
std::pair<Exact, Exact> sqrt_bracket(const Exact& q) {
  const mpz_class ten30("1000000000000000000000000000000");
  const mpz_class n = q.get_num() * q.get_den() * ten30 * ten30;  // sqrt(q) = sqrt(n) / (den 10^30)
  mpz_class lo;
  mpz_sqrt(lo.get_mpz_t(), n.get_mpz_t());
  const mpz_class hi = lo * lo == n ? lo : lo + 1;
  Exact l(lo, q.get_den() * ten30), h(hi, q.get_den() * ten30);
  l.canonicalize();
  h.canonicalize();
  return {l, h};
}

TEST(IcrSearchZones, HalfspaceDecidesWithinTenToTheMinus30) {
  // x = (r / |a|^2) a has a.x = r: with r just below / above Q_r |a| (irrational here) the
  // decision flips, far below what a double can resolve.
  const StartHull& s = box_hard();
  const Exact qr2 = s.closure.quality_squared / 4;
  const SearchZones<Exact> z = search_zones(s.hull, s.w, qr2, InclusionRule::primitive);
  int checked = 0;
  for (std::size_t k = 0; k < s.hull.facets.size(); k += 7) {
    const auto& a = s.hull.facets[k].normal;
    const Exact a2 = dot_exact(a, a);
    const Exact t2 = qr2 * a2;  // (Q_r |a|)^2
    const auto [lo, hi] = sqrt_bracket(t2);
    if (lo * lo == t2) continue;  // a rational threshold: covered by the exact-boundary test
    ASSERT_LT(lo * lo, t2);
    ASSERT_GT(hi * hi, t2);
    Wrench<Exact> x_lo, x_hi;
    for (int i = 0; i < 6; ++i) {
      x_lo[i] = lo / a2 * a[i];
      x_hi[i] = hi / a2 * a[i];
    }
    EXPECT_FALSE(in_zone_halfspace(z, static_cast<int>(k), x_lo)) << "facet " << k;
    EXPECT_TRUE(in_zone_halfspace(z, static_cast<int>(k), x_hi)) << "facet " << k;
    // The same far points, negated: a.x < 0 with (a.x)^2 above the threshold must be outside.
    Wrench<Exact> neg = x_hi;
    for (auto& v : neg) v = -10 * v;
    EXPECT_FALSE(in_zone_halfspace(z, static_cast<int>(k), neg)) << "facet " << k;
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(IcrSearchZones, ExactBoundaryOfARealFacetIsOutside) {
  // Q_r chosen so that Q_r |a_k| = b_k / 2 is rational for one real facet k: a wrench with
  // a.x = b_k / 2 exactly lies on the boundary of the open half-space H_k.
  const StartHull& s = box_hard();
  for (int k : {s.closure.closest_facet, 0, static_cast<int>(s.hull.facets.size()) / 2}) {
    const auto& a = s.hull.facets[k].normal;
    const Exact a2 = dot_exact(a, a);
    const Exact target = s.hull.facets[k].offset / 2;
    const Exact qr2 = target * target / a2;
    if (k == s.closure.closest_facet) {
      ASSERT_EQ(qr2, s.closure.quality_squared / 4);
    }
    const SearchZones<Exact> z = search_zones(s.hull, s.w, qr2, InclusionRule::primitive);
    Wrench<Exact> x;
    for (int i = 0; i < 6; ++i) x[i] = target / a2 * a[i];
    ASSERT_EQ(dot_exact(a, x), target);
    EXPECT_FALSE(in_zone_halfspace(z, k, x)) << "a.x == Q_r |a| must be outside (open half-space)";
    EXPECT_FALSE(halfspace_exact(a, qr2, x));
    Wrench<Exact> up = x, down = x;
    const Exact eps = Exact(mpz_class(1), mpz_class("1000000000000000000000000000000000000000"));  // 1e-39
    for (int i = 0; i < 6; ++i) {
      up[i] = x[i] * (1 + eps);
      down[i] = x[i] * (1 - eps);
    }
    EXPECT_TRUE(in_zone_halfspace(z, k, up));
    EXPECT_FALSE(in_zone_halfspace(z, k, down));
    // A shift orthogonal to a keeps a.x and the decision.
    Wrench<Exact> ortho = x;
    int i0 = 0, i1 = 1;
    ortho[i0] += a[i1];
    ortho[i1] -= a[i0];
    ASSERT_EQ(dot_exact(a, ortho), target);
    EXPECT_FALSE(in_zone_halfspace(z, k, ortho));
  }
}

/// Hand-made zones with one facet, to put a wrench exactly on the robust boundary
/// a.x - c |f| |a_tau| = Q_r |a| with all three terms rational.
SearchZones<Exact> one_facet_zones(const Wrench<Exact>& a, const Exact& qr2, const Exact& c) {
  SearchZones<Exact> z;
  ZoneFacet<Exact> f;
  f.normal = a;
  f.offset = 1;
  f.threshold = qr2 * dot_exact(a, a);
  f.torque_norm_sq = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
  z.facets.push_back(f);
  ContactZones cz;
  cz.facets = {0};
  cz.primitive_zones = {{0}};
  cz.zone_primitive = {0};
  z.contacts.push_back(cz);
  z.qr_squared = qr2;
  z.position_term = c * c;
  return z;
}

TEST(IcrSearchZones, ExactRobustBoundaryIsOutside) {
  // a = (0,0,4, 0,0,3): |a| = 5, |a_tau| = 3. f = (3,4,0): |f| = 5. c = dp/rho = 1/10 gives
  // c|f||a_tau| = 3/2; Q_r = 1/2 gives Q_r|a| = 5/2. a.x = 3 tau_z: the boundary is tau_z = 4/3.
  const Wrench<Exact> a{0, 0, 4, 0, 0, 3};
  const Exact qr2 = rat(1, 4), c = rat(1, 10);
  const SearchZones<Exact> z = one_facet_zones(a, qr2, c);
  ASSERT_TRUE(z.robust());
  auto x_with = [](const Exact& tz) { return Wrench<Exact>{3, 4, 0, 0, 0, tz}; };
  const Exact eps = rat(1, 1000000000) * rat(1, 1000000000) * rat(1, 1000000000);
  EXPECT_FALSE(in_zone_halfspace(z, 0, x_with(rat(4, 3)))) << "exactly on the robust boundary";
  EXPECT_FALSE(robust_halfspace_exact(a, qr2, c, x_with(rat(4, 3))));
  EXPECT_TRUE(in_zone_halfspace(z, 0, x_with(rat(4, 3) + eps)));
  EXPECT_TRUE(robust_halfspace_exact(a, qr2, c, x_with(rat(4, 3) + eps)));
  EXPECT_FALSE(in_zone_halfspace(z, 0, x_with(rat(4, 3) - eps)));
  // Between the plain and the robust boundary (5/6 < tau_z < 4/3): in H_k, not in the robust one.
  EXPECT_FALSE(in_zone_halfspace(z, 0, x_with(rat(1))));
  const SearchZones<Exact> plain = one_facet_zones(a, qr2, Exact(0));
  EXPECT_TRUE(in_zone_halfspace(plain, 0, x_with(rat(1))));
  EXPECT_FALSE(in_zone_halfspace(plain, 0, x_with(rat(5, 6)))) << "plain boundary a.x = 5/2 exactly";
  EXPECT_TRUE(in_zone_halfspace(plain, 0, x_with(rat(5, 6) + eps)));
  // The force also enters a.x: f = (0,0,1), |f| = 1, a.x = 4 + 3 tau_z, c|f||a_tau| = 3/10:
  // boundary 4 + 3 tau_z = 3/10 + 5/2 -> tau_z = -2/5.
  const Wrench<Exact> y{0, 0, 1, 0, 0, rat(-2, 5)};
  EXPECT_FALSE(in_zone_halfspace(z, 0, y));
  Wrench<Exact> y2 = y;
  y2[5] += eps;
  EXPECT_TRUE(in_zone_halfspace(z, 0, y2));
  // D = A^2 - X - Y > 0 but D^2 <= 4XY: A^2 > X + Y, yet A < sqrt X + sqrt Y.
  // f = (3,4,0), tau_z = 1.2: A = 3.6, sqrt X = 1.5, sqrt Y = 2.5: A^2 = 12.96 > 2.25 + 6.25.
  EXPECT_FALSE(in_zone_halfspace(z, 0, x_with(rat(6, 5))));
  // A <= 0 with A^2 huge: outside.
  EXPECT_FALSE(in_zone_halfspace(z, 0, x_with(rat(-100))));
  // Zero torque part of a: the robust term vanishes, the plain test decides.
  const Wrench<Exact> b{3, 4, 0, 0, 0, 0};
  const SearchZones<Exact> zb = one_facet_zones(b, qr2, c);
  EXPECT_FALSE(in_zone_halfspace(zb, 0, Wrench<Exact>{rat(1, 2), 0, 0, 9, 9, 9})) << "a.x = 3/2 < 5/2";
  EXPECT_FALSE(in_zone_halfspace(zb, 0, Wrench<Exact>{rat(5, 6), 0, 0, 9, 9, 9})) << "a.x = 5/2 exactly";
  EXPECT_TRUE(in_zone_halfspace(zb, 0, Wrench<Exact>{rat(5, 6) + eps, 0, 0, 9, 9, 9}));
}

// ---- passes_rule against the rule written here -------------------------------------------------

TEST(IcrSearchZones, PassesRuleMatchesIndependentRule) {
  const GraspObject& obj = box();
  const ContactModel m = ContactModel::hard(rat(1, 2), 4);
  const StartHull& s = box_hard();
  const auto& pts = obj.float_points();
  int checked = 0, passed = 0;
  for (const Exact& alpha2 : {rat(1, 4), rat(1, 100)}) {
    const Exact qr2 = alpha2 * s.closure.quality_squared;
    for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
      for (const Exact& c : {Exact(0), rat(1, 100)}) {
        const SearchZones<Exact> z = search_zones(s.hull, s.w, qr2, rule, c);
        for (int i = 0; i < 4; ++i) {
          const ZoneData mine = independent_zones(s.hull, s.w, i);
          // The start point and its neighbours up to two rings.
          std::set<int> ring{kBoxStart[i]};
          for (int r = 0; r < 2; ++r) {
            std::set<int> next = ring;
            for (int p : ring)
              for (int k = pts.neighbour_offsets[p]; k < pts.neighbour_offsets[p + 1]; ++k) next.insert(pts.neighbours[k]);
            ring = next;
          }
          for (int p : ring) {
            const auto pw = point_wrenches<Exact>(obj, m, p);
            const bool lib = passes_rule(z, i, pw);
            EXPECT_EQ(lib, independent_rule(mine, rule == InclusionRule::paper, qr2, c, pw))
                << "point " << p << " contact " << i << " rule " << to_string(rule) << " c " << to_string(c);
            EXPECT_EQ(lib, point_in_zone(obj, m, z, i, p));
            ++checked;
            passed += lib;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(passed, 20);
  EXPECT_LT(passed, checked);
}

TEST(IcrSearchZones, StartWrenchesPassPrimitiveRuleBelowQsAndFailAtQs) {
  const StartHull& s = box_hard();
  const Exact qs2 = s.closure.quality_squared;
  const ContactModel m = ContactModel::hard(rat(1, 2), 4);
  const SearchZones<Exact> below = search_zones(s.hull, s.w, qs2 * rat(99, 100), InclusionRule::primitive);
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(passes_rule(below, i, point_wrenches<Exact>(box(), m, kBoxStart[i]))) << "contact " << i;
  // At Q_r = Q_s the closest facet k* has b^2 = Q_s^2 |a|^2: its own wrenches have a.x = Q_r |a|
  // exactly and are outside the open half-space, so a contact whose every zone-serving wrench
  // needs H_k* fails.
  const SearchZones<Exact> at = search_zones(s.hull, s.w, qs2, InclusionRule::primitive);
  const int kstar = s.closure.closest_facet;
  ASSERT_GE(kstar, 0);
  const auto& f = s.hull.facets[kstar];
  ASSERT_EQ(f.offset * f.offset, qs2 * dot_exact(f.normal, f.normal));
  for (int p : f.on_facet) EXPECT_FALSE(in_zone_halfspace(at, kstar, s.w.wrenches[p]));
  bool some_fails = false;
  for (int i = 0; i < 4; ++i) {
    const auto pw = point_wrenches<Exact>(box(), m, kBoxStart[i]);
    const bool lib = passes_rule(at, i, pw);
    EXPECT_EQ(lib, independent_rule(independent_zones(s.hull, s.w, i), false, qs2, Exact(0), pw));
    some_fails |= !lib;
  }
  EXPECT_TRUE(some_fails) << "a contact with a wrench on the closest facet cannot serve that zone at Q_r = Q_s";
}

TEST(IcrSearchZones, InclusionRuleNames) {
  EXPECT_EQ(to_string(InclusionRule::primitive), "primitive");
  EXPECT_EQ(to_string(InclusionRule::paper), "paper");
  EXPECT_EQ(parse_inclusion_rule("primitive"), InclusionRule::primitive);
  EXPECT_EQ(parse_inclusion_rule("paper"), InclusionRule::paper);
  EXPECT_THROW(parse_inclusion_rule("Paper"), InputError);
  EXPECT_THROW(parse_inclusion_rule(""), InputError);
}

TEST(IcrSearchZones, LpRuleName) {
  EXPECT_EQ(to_string(InclusionRule::lp), "lp");
  EXPECT_EQ(parse_inclusion_rule("lp"), InclusionRule::lp);
  EXPECT_THROW(parse_inclusion_rule("LP"), InputError);
}

// ---- the lp rule (P4.7, P4.8) on a hand-made zone ----------------------------------------------

/// search_zones on a hand-made "hull" with two facets, a = e_1 and a = e_2 (offset 1), both
/// through wrench 0, the only primitive of contact 0: one primitive zone
/// {x_1 > Q_r, x_2 > Q_r}. search_zones reads only facets and incidences; every threshold,
/// the lp one included, is the library's.
/// With `torque`, the normals are e_1 + e_6 and e_2 + e_6 (|a| = sqrt(2), |a_tau| = 1).
SearchZones<Exact> two_facet_zones(const Exact& qr2, InclusionRule rule, const Exact& dp_over_rho = 0,
                                   bool torque = false) {
  ConvexHull<Exact> hull;
  hull.num_points = 1;
  hull.affine_rank = 6;
  for (int i : {0, 1}) {
    HullFacet<Exact> f;
    for (auto& v : f.normal) v = 0;
    f.normal[i] = 1;
    if (torque) f.normal[5] = 1;
    f.offset = 1;
    f.on_facet = {0};
    hull.facets.push_back(f);
  }
  WrenchSet<Exact> w;
  w.add(Wrench<Exact>{Exact(1), Exact(1), Exact(0), Exact(0), Exact(0), Exact(0)}, 0);
  return search_zones(hull, w, qr2, rule, dp_over_rho);
}

/// The wrenches (2r, 0, 0, ..) and (0, 2r, 0, ..): neither alone is in the zone; a combination
/// (2r l, 2r (1 - l)) is in it iff both coordinates exceed Q_r, which needs r > Q_r (their sum
/// is 2r), and for r > Q_r the midpoint (r, r) is.
std::vector<Wrench<Exact>> two_wrenches(const Exact& r) {
  Wrench<Exact> a{2 * r, Exact(0), Exact(0), Exact(0), Exact(0), Exact(0)};
  Wrench<Exact> b{Exact(0), 2 * r, Exact(0), Exact(0), Exact(0), Exact(0)};
  return {a, b};
}

TEST(IcrSearchZones, LpAdmitsACombinationThePrimitiveRuleRefuses) {
  const Exact qr2 = rat(1, 4);  // Q_r = 1/2, rational: the thresholds are exact
  const SearchZones<Exact> lp = two_facet_zones(qr2, InclusionRule::lp);
  const SearchZones<Exact> prim = two_facet_zones(qr2, InclusionRule::primitive);
  for (const auto& f : lp.facets) EXPECT_EQ(f.lp_threshold, rat(1, 2));
  const Exact r = rat(1, 2) + rat(1, 1000);
  const auto w = two_wrenches(r);
  const ZoneData mine{{lp.facets[0].normal, lp.facets[1].normal}, {Exact(1), Exact(1)}, {{0, 1}}, {0}, {0, 1}};
  EXPECT_FALSE(independent_rule(mine, false, qr2, Exact(0), w)) << "no single wrench serves the zone";
  EXPECT_FALSE(passes_rule(prim, 0, w));
  const Wrench<Exact> mid{r, r, Exact(0), Exact(0), Exact(0), Exact(0)};
  ASSERT_TRUE(halfspace_exact(lp.facets[0].normal, qr2, mid) && halfspace_exact(lp.facets[1].normal, qr2, mid));
  ZoneTestCounters counters;
  EXPECT_TRUE(passes_rule(lp, 0, w, &counters)) << "the midpoint is in the zone";
  EXPECT_EQ(counters.lps, 1u);
  // On the boundary (r = Q_r: the best combination has x_1 = x_2 = Q_r, the half-spaces are
  // open) and below it, refused.
  EXPECT_FALSE(passes_rule(lp, 0, two_wrenches(rat(1, 2))));
  EXPECT_FALSE(passes_rule(lp, 0, two_wrenches(rat(1, 2) - rat(1, 1000))));
  // A wrench that serves the zone alone needs no LP (the primitive test first).
  ZoneTestCounters single;
  const std::vector<Wrench<Exact>> one{Wrench<Exact>{Exact(1), Exact(1), Exact(0), Exact(0), Exact(0), Exact(0)}};
  EXPECT_TRUE(passes_rule(lp, 0, one, &single));
  EXPECT_EQ(single.lps, 0u);
  // Every wrench outside one facet: refused without an LP.
  ZoneTestCounters refused;
  const std::vector<Wrench<Exact>> low{Wrench<Exact>{Exact(5), rat(1, 2), Exact(0), Exact(0), Exact(0), Exact(0)},
                                       Wrench<Exact>{Exact(7), Exact(0), Exact(0), Exact(0), Exact(0), Exact(0)}};
  EXPECT_FALSE(passes_rule(lp, 0, low, &refused));
  EXPECT_EQ(refused.lps, 0u);
}

TEST(IcrSearchZones, LpThresholdIsARationalUpperBoundAtAnIrrationalBoundary) {
  // Q_r = sqrt(2): the LP compares with rational bounds t of sqrt(2) |a| = sqrt(2).
  const Exact qr2 = 2;
  const SearchZones<Exact> lp = two_facet_zones(qr2, InclusionRule::lp);
  for (const auto& f : lp.facets) {
    EXPECT_GE(sgn(f.lp_threshold), 0);
    EXPECT_GE(f.lp_threshold * f.lp_threshold, qr2 * dot_exact(f.normal, f.normal)) << "t < Q_r |a|";
  }
  // r just below sqrt(2) (within 2^-200, far closer than any rounding of t): no combination is in
  // the zone, so the point must be refused. A threshold rounded down (t < sqrt(2)) admits it.
  const Exact below = sqrt_lower(qr2, 200);
  ASSERT_LT(below * below, qr2);
  EXPECT_FALSE(passes_rule(lp, 0, two_wrenches(below))) << "admitted below the boundary: t is not an upper bound";
  // r above sqrt(2) by a relative 2^-50: inside, and admitted (t exceeds sqrt(2) by far less).
  const Exact above = below * (1 + Exact(1, mpz_class(1) << 50));
  ASSERT_GT(above * above, qr2);
  EXPECT_TRUE(passes_rule(lp, 0, two_wrenches(above))) << "the bound t is too loose";
  // One wrench (r, r) with r above sqrt(2) by 2^-200, below t: the primitive rule admits it, and
  // so must lp (containment, P4.7: the primitive test runs before the LP against t).
  const Exact just = sqrt_lower(qr2, 200) + Exact(1, mpz_class(1) << 199);
  ASSERT_GT(just * just, qr2);
  const std::vector<Wrench<Exact>> single{Wrench<Exact>{just, just, Exact(0), Exact(0), Exact(0), Exact(0)}};
  EXPECT_TRUE(passes_rule(two_facet_zones(qr2, InclusionRule::primitive), 0, single));
  EXPECT_TRUE(passes_rule(lp, 0, single)) << "lp refuses a point the primitive rule admits";
}

TEST(IcrSearchZones, LpRobustCoefficientsCoverEveryDisplacement) {
  // Normals e_1 + e_6 and e_2 + e_6, Q_r^2 = 1/2 (Q_r |a| = 1), dp / rho = 1/10, wrenches
  // (2r, 0, ..) and (0, 2r, ..) with torque 0. The robust LP (P4.8) has rows
  // [2r (1 - c), -2rc], [-2rc, 2r (1 - c)] (c = dp / rho; (dp / rho) |f| |a_tau| = 2rc, rational
  // here), so it admits iff r (1 - 2c) > 1, i.e. r > 5/4; without the position term it would admit
  // every r > 1.
  const Exact c = rat(1, 10), qr2 = rat(1, 2);
  const SearchZones<Exact> lp = two_facet_zones(qr2, InclusionRule::lp, c, true);
  ASSERT_TRUE(lp.robust());
  // The displacement delta = dp (-3/5, 4/5, 0) moves wrench w = (f, 0) to (f, delta x f / rho);
  // cddlib's LP over the displaced wrenches, against the exact thresholds 1, is the truth for it.
  auto displaced_optimum = [&](const Exact& r) {
    const Vec3<Exact> delta{-c * rat(3, 5), c * rat(4, 5), Exact(0)};
    std::vector<std::vector<Exact>> rows(2);
    for (const auto& x : two_wrenches(r)) {
      const Vec3<Exact> f{x[0], x[1], x[2]};
      const Vec3<Exact> m = cross(delta, f);
      const Wrench<Exact> moved{x[0], x[1], x[2], m[0], m[1], m[2]};
      for (int k = 0; k < 2; ++k) rows[k].push_back(dot_exact(lp.facets[k].normal, moved));
    }
    return oracle::cdd_zone_lp_maximum(rows, {Exact(1), Exact(1)});
  };
  // r = 11/10: this displacement leaves no combination in the zone (its optimum is 0.86 r - 1),
  // and the robust LP refuses.
  ASSERT_LE(sgn(displaced_optimum(rat(11, 10))), 0);
  EXPECT_FALSE(passes_rule(lp, 0, two_wrenches(rat(11, 10)))) << "admitted although a displacement within dp breaks it";
  EXPECT_TRUE(passes_rule(two_facet_zones(qr2, InclusionRule::lp, Exact(0), true), 0, two_wrenches(rat(11, 10))))
      << "without position uncertainty the same point is admitted";
  // r = 13/10 > 5/4: admitted, and this displacement indeed keeps a combination in the zone.
  EXPECT_TRUE(passes_rule(lp, 0, two_wrenches(rat(13, 10))));
  EXPECT_GT(sgn(displaced_optimum(rat(13, 10))), 0);
  // Exactly at r = 5/4 the LP optimum is 0: refused (open half-spaces).
  EXPECT_FALSE(passes_rule(lp, 0, two_wrenches(rat(5, 4))));
}

// ---- the filters of the filtered mode against the exact decisions ------------------------------
//
// Arithmetic::filtered answers a zone test with the semi-static double filter (P5.5) and a point
// with interval primitives in three-valued logic (P5.6, P5.7), and goes to rationals only when they
// cannot decide. A decided filter must give the exact answer, so `use_filters = true` and `false`
// must agree on every (facet, wrench) pair and grow the same regions, while the counters show that
// the filters decide most tests. Exactly on a boundary (a.x = Q_r |a|) neither strict side can be
// proven, so the filter must leave the test to rationals, which answer "outside".
//
// The double filter refuses a facet whose integer normal has 900 bits or more (P5.5;
// `filter_usable` is false): every test against it goes to rationals. Real meshes (doubles with
// long mantissas) and SFE models have many such facets, so "most tests decided" is required of the
// usable facets, and the refused ones must all go to rationals.

/// Points within two neighbour rings of p.
std::set<int> two_rings(const GraspObject& object, int p) {
  const auto& pts = object.float_points();
  std::set<int> ring{p};
  for (int r = 0; r < 2; ++r) {
    std::set<int> next = ring;
    for (int q : ring)
      for (int k = pts.neighbour_offsets[q]; k < pts.neighbour_offsets[q + 1]; ++k) next.insert(pts.neighbours[k]);
    ring = next;
  }
  return ring;
}

struct FilterTotals {
  ZoneTestCounters usable, refused;  ///< filtered plain-zone tests against usable / refused facets
  std::size_t pairs = 0, robust_pairs = 0, pairs_in = 0;
  std::size_t points_tested = 0, points_exact = 0, boundary_cases = 0;
};

/// A neighbour p of start point i exactly at the edge of the primitive rule. With the key
/// sgn(a.x) (a.x)^2 / |a|^2 (increasing in a.x / |a|), p passes at Q_r iff its score
/// min over zones of max over wrenches of min over the zone's facets of the key exceeds Q_r^2; at
/// Q_r^2 = score the atom (a, x) attaining it lies exactly on its boundary, p fails, and p passes for
/// every smaller Q_r. The point with Q_s^2 / 16 < score < Q_s^2 nearest Q_s^2 / 4 is taken.
struct BoundaryCase {
  int facet = -1, point = -1;
  Wrench<Exact> x;
  Exact qr2;
};

const Exact& just_below() {
  static const Exact b = 1 - Exact(mpz_class(1), mpz_class(1) << 100);
  return b;
}

/// `z`: the library's zones (any Q_r), used only to pick the input; the test re-derives its answers.
std::optional<BoundaryCase> boundary_case(const GraspObject& object, const ContactModel& m,
                                          const SearchZones<Exact>& z, const Exact& qs2, int contact,
                                          int start_point) {
  const auto& pts = object.float_points();
  const ContactZones& cz = z.contacts[contact];
  std::optional<BoundaryCase> best;
  for (int n = pts.neighbour_offsets[start_point]; n < pts.neighbour_offsets[start_point + 1]; ++n) {
    const int p = pts.neighbours[n];
    if (is_zero(object.contact<Exact>(p).normal)) continue;
    const auto pw = point_wrenches<Exact>(object, m, p);
    std::optional<BoundaryCase> score;  // min over zones
    for (const auto& zone : cz.primitive_zones) {
      std::optional<BoundaryCase> served;  // max over wrenches
      for (const auto& x : pw) {
        std::optional<BoundaryCase> weakest;  // min over the zone's facets
        for (int lf : zone) {
          const Wrench<Exact>& a = z.facets[cz.facets[lf]].normal;
          const Exact A = dot_exact(a, x);
          const Exact key = sgn(A) * A * A / dot_exact(a, a);
          if (!weakest || key < weakest->qr2) weakest = BoundaryCase{cz.facets[lf], p, x, key};
        }
        if (!served || weakest->qr2 > served->qr2) served = weakest;
      }
      if (!score || served->qr2 < score->qr2) score = served;
    }
    if (!score || score->qr2 * 16 <= qs2 || score->qr2 >= qs2) continue;
    if (!best || abs(score->qr2 - qs2 / 4) < abs(best->qr2 - qs2 / 4)) best = score;
  }
  return best;
}

/// Contact i: its region grown with and without the filters, and in_zone_halfspace both ways on
/// `samples` (facet, wrench) pairs drawn (fixed seed) from the wrenches of the points within two
/// rings of the start and on either side of the exact region's boundary, against the facets of F(i)
/// (three draws in four) or any facet.
void compare_filter_on_contact(const GraspObject& object, const ContactModel& m, const SearchZones<Exact>& z_off,
                               int i, int start_point, bool grow, int samples, std::mt19937& rng, FilterTotals& t) {
  SCOPED_TRACE("contact " + std::to_string(i) + (z_off.robust() ? " robust" : ""));
  SearchZones<Exact> z_on = z_off;
  z_on.use_filters = true;
  std::set<int> points = two_rings(object, start_point);
  if (grow) {
    const bool keep_start = !z_off.robust();
    GrowthStats st_off, st_on;
    const std::vector<int> r_off = grow_region(object, m, z_off, i, start_point, keep_start, &st_off);
    const std::vector<int> r_on = grow_region(object, m, z_on, i, start_point, keep_start, &st_on);
    EXPECT_EQ(r_on, r_off) << "regions grown with and without the filters";
    EXPECT_EQ(st_off.points_exact, 0u);
    EXPECT_EQ(st_off.zone_tests.exact_fallbacks, 0u);
    EXPECT_EQ(st_on.points_tested, st_off.points_tested);
    if (z_off.robust()) {
      EXPECT_EQ(st_on.points_exact, 0u) << "no interval filter under position uncertainty";
    } else {
      t.points_tested += st_on.points_tested;
      t.points_exact += st_on.points_exact;
    }
    for (int p : boundary_points(object, r_off)) points.insert(p);
    for (int p : outer_neighbours(object, r_off)) points.insert(p);
  }
  std::vector<std::vector<Wrench<Exact>>> wrenches;
  for (int p : points)
    if (!is_zero(object.contact<Exact>(static_cast<int>(p)).normal)) wrenches.push_back(point_wrenches<Exact>(object, m, p));
  ASSERT_FALSE(wrenches.empty());
  const std::vector<int>& own = z_off.contacts[i].facets;
  ASSERT_FALSE(own.empty());
  std::uniform_int_distribution<std::size_t> pick_point(0, wrenches.size() - 1), pick_own(0, own.size() - 1),
      pick_any(0, z_off.facets.size() - 1);
  std::uniform_int_distribution<int> quarter(0, 3);
  ZoneTestCounters off;
  for (int n = 0; n < samples; ++n) {
    const auto& pw = wrenches[pick_point(rng)];
    const Wrench<Exact>& x = pw[std::uniform_int_distribution<std::size_t>(0, pw.size() - 1)(rng)];
    const int k = quarter(rng) != 0 ? own[pick_own(rng)] : static_cast<int>(pick_any(rng));
    const bool expect = in_zone_halfspace(z_off, k, x, &off);
    ZoneTestCounters* on = z_off.robust() ? nullptr : z_off.facets[k].filter_usable ? &t.usable : &t.refused;
    ASSERT_EQ(in_zone_halfspace(z_on, k, x, on), expect) << "facet " << k;
    ++(z_off.robust() ? t.robust_pairs : t.pairs);
    t.pairs_in += expect;
  }
  EXPECT_EQ(off.exact_fallbacks, 0u) << "without the filter nothing falls back";
}

/// Which growths to run: exact growth is slow with many primitives and long coordinates, and the
/// robust growth is the same (rational) code with or without the filters.
struct Budget {
  std::set<int> grow_plain{0, 1, 2, 3}, grow_robust{0, 1, 2, 3};
  std::size_t boundary_cases = 2;  ///< at most, from the first contacts that have one
  std::set<InclusionRule> grow_at_boundary{InclusionRule::primitive, InclusionRule::paper};
};

/// The start is `preferred` when it is force closure under m, else a grasp searched for m.
void compare_filters(const std::string& name, const GraspObject& object, const ContactModel& m,
                     const std::vector<int>& preferred, unsigned seed, const Budget& budget) {
  SCOPED_TRACE(name);
  ASSERT_EQ(preferred.size(), 4u);
  std::vector<int> start = preferred;
  StartHull s = start_hull(object, m, start);
  if (!s.closure.force_closure()) {
    start = find_start_grasp(object, m);
    ASSERT_EQ(start.size(), 4u);
    s = start_hull(object, m, start);
  }
  ASSERT_TRUE(s.closure.force_closure());
  std::mt19937 rng(seed);
  FilterTotals t;
  for (const Exact& dp : {Exact(0), rat(1, 100)}) {
    const bool robust = sgn(dp) != 0;
    const SearchZones<Exact> z_off =
        search_zones(s.hull, s.w, s.closure.quality_squared / 4, InclusionRule::primitive, Exact(dp / object.rho()));
    for (int i = 0; i < 4; ++i)
      compare_filter_on_contact(object, m, z_off, i, start[i],
                                (robust ? budget.grow_robust : budget.grow_plain).count(i) > 0, robust ? 300 : 1500,
                                rng, t);
  }
  // Exactly on a boundary.
  const SearchZones<Exact> layout = search_zones(s.hull, s.w, s.closure.quality_squared / 4, InclusionRule::primitive);
  for (int i = 0; i < 4 && t.boundary_cases < budget.boundary_cases; ++i) {
    const std::optional<BoundaryCase> b = boundary_case(object, m, layout, s.closure.quality_squared, i, start[i]);
    if (!b) continue;
    SCOPED_TRACE("boundary of facet " + std::to_string(b->facet) + ", point " + std::to_string(b->point));
    ++t.boundary_cases;
    const Wrench<Exact>& a = s.hull.facets[b->facet].normal;
    ASSERT_EQ(dot_exact(a, b->x) * dot_exact(a, b->x), b->qr2 * dot_exact(a, a)) << "a.x = Q_r |a| exactly";
    ASSERT_FALSE(halfspace_exact(a, b->qr2, b->x));
    const Exact eps(mpz_class(1), mpz_class(1) << 60);
    Wrench<Exact> up = b->x, down = b->x;
    for (int j = 0; j < 6; ++j) {
      up[j] *= 1 + eps;
      down[j] *= 1 - eps;
    }
    ASSERT_TRUE(halfspace_exact(a, b->qr2, up));
    ASSERT_FALSE(halfspace_exact(a, b->qr2, down));
    const std::vector<Wrench<Exact>> pw = point_wrenches<Exact>(object, m, b->point);
    const ZoneData mine = independent_zones(s.hull, s.w, i);
    ASSERT_FALSE(independent_rule(mine, false, b->qr2, Exact(0), pw)) << "the edge point fails at its score";
    ASSERT_TRUE(independent_rule(mine, false, b->qr2 * just_below(), Exact(0), pw)) << "and passes just below";
    for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
      SCOPED_TRACE(to_string(rule));
      const bool paper = rule == InclusionRule::paper;
      const SearchZones<Exact> z_off = search_zones(s.hull, s.w, b->qr2, rule);
      SearchZones<Exact> z_on = z_off;
      z_on.use_filters = true;
      ZoneTestCounters c;
      EXPECT_FALSE(in_zone_halfspace(z_on, b->facet, b->x, &c)) << "on the boundary: outside (strict >)";
      EXPECT_EQ(c.tests, 1u);
      EXPECT_EQ(c.exact_fallbacks, 1u) << "the filter cannot prove a strict side of an equality";
      EXPECT_FALSE(in_zone_halfspace(z_off, b->facet, b->x));
      EXPECT_TRUE(in_zone_halfspace(z_on, b->facet, up));
      EXPECT_FALSE(in_zone_halfspace(z_on, b->facet, down));
      const bool expect = independent_rule(mine, paper, b->qr2, Exact(0), pw);
      EXPECT_EQ(passes_rule(z_on, i, pw), expect) << "point " << b->point;
      EXPECT_EQ(passes_rule(z_off, i, pw), expect) << "point " << b->point;
      if (!budget.grow_at_boundary.count(rule)) continue;
      // The boundary point neighbours the start, so the search decides it, as the rule written here.
      auto grown = [&](const Exact& qr2) {
        SearchZones<Exact> zo = search_zones(s.hull, s.w, qr2, rule);
        const std::vector<int> r_off = grow_region(object, m, zo, i, start[i], true);
        zo.use_filters = true;
        const std::vector<int> r_on = grow_region(object, m, zo, i, start[i], true);
        EXPECT_EQ(r_on, r_off) << "region at Q_r^2 = " << to_string(qr2);
        return std::find(r_on.begin(), r_on.end(), b->point) != r_on.end();
      };
      EXPECT_EQ(grown(b->qr2), expect) << "point " << b->point;
      if (!paper) EXPECT_TRUE(grown(b->qr2 * just_below())) << "point " << b->point;
    }
  }
  EXPECT_GT(t.pairs_in, 0u);
  EXPECT_LT(t.pairs_in, t.pairs + t.robust_pairs);
  EXPECT_EQ(t.usable.tests + t.refused.tests, t.pairs);
  EXPECT_EQ(t.refused.exact_fallbacks, t.refused.tests) << "a refused facet always goes to rationals";
  EXPECT_GT(t.usable.tests, 0u);
  EXPECT_LT(t.usable.exact_fallbacks * 10, t.usable.tests) << "the double filter should decide most tests";
  EXPECT_GT(t.points_tested, 0u);
  EXPECT_LT(t.points_exact * 10, t.points_tested) << "the interval filter should decide most points";
  EXPECT_GT(t.boundary_cases, 0u);
  ::testing::Test::RecordProperty(name + " pairs",
                                  std::to_string(t.pairs) + " plain, " + std::to_string(t.robust_pairs) + " robust");
  ::testing::Test::RecordProperty(name + " double filter fallbacks",
                                  std::to_string(t.usable.exact_fallbacks) + " of " + std::to_string(t.usable.tests) +
                                      " on usable facets, " + std::to_string(t.refused.tests) + " on refused facets");
  ::testing::Test::RecordProperty(name + " points left to exact",
                                  std::to_string(t.points_exact) + " of " + std::to_string(t.points_tested));
}

std::vector<ContactModel> filter_models() {
  return {ContactModel::hard(rat(1, 2), 4), ContactModel::sfl(rat(1, 2), rat(1, 5), 4),
          ContactModel::sfe(rat(1, 2), rat(1, 5), 3, 2)};
}

/// Full growth for hard contacts; fewer exact growths for SFL (robust: contact 0, or none on a real
/// mesh) and SFE (plain: contacts 0 and 2; one boundary case, its half-space only; no robust growth).
Budget budget_for(const ContactModel& m, bool real_mesh) {
  Budget b;
  if (m.type() == ContactType::sfl) b.grow_robust = real_mesh ? std::set<int>{} : std::set<int>{0};
  if (m.type() == ContactType::sfe) {
    b.grow_plain = {0, 2};
    b.grow_robust = {};
    b.boundary_cases = 1;
    b.grow_at_boundary = {};
  }
  return b;
}

TEST(IcrSearchZones, FiltersGiveTheExactDecisionsBox) {
  unsigned seed = 21;
  for (const ContactModel& m : filter_models())
    compare_filters("box " + to_string(m.type()), box(), m, kBoxStart, seed++, budget_for(m, false));
}

TEST(IcrSearchZones, FiltersGiveTheExactDecisionsEllipsoid) {
  const std::vector<int> hard_start = find_start_grasp(ellipsoid(), ContactModel::hard(rat(1, 2), 4));
  unsigned seed = 31;
  for (const ContactModel& m : filter_models())
    compare_filters("ellipsoid " + to_string(m.type()), ellipsoid(), m, hard_start, seed++, budget_for(m, false));
}

TEST(IcrSearchZones, FiltersGiveTheExactDecisionsFandisk) {
  ASSERT_EQ(fandisk_start().size(), 4u);
  unsigned seed = 41;
  for (const ContactModel& m : filter_models())
    if (m.type() != ContactType::sfe)
      compare_filters("fandisk " + to_string(m.type()), fandisk(), m, fandisk_start(), seed++, budget_for(m, true));
}

TEST(IcrSearchZones, FiltersGiveTheExactDecisionsFandiskSfe) {
  ASSERT_EQ(fandisk_start().size(), 4u);
  const ContactModel m = filter_models().back();
  ASSERT_EQ(m.type(), ContactType::sfe);
  compare_filters("fandisk sfe", fandisk(), m, fandisk_start(), 51, budget_for(m, true));
}

}  // namespace
}  // namespace certgrasp
