// Tests of include/certgrasp/icr/region_growing.hpp: the regions are exactly the connected
// components of the zone test around the start (maximality: every mesh neighbour outside a region
// fails the test, decided both by the library and by the rule written in tests/icr; every region
// point passes it, except the start kept without position uncertainty), the BFS bookkeeping, and
// the containment theorems of docs/design.md section 4: `primitive` regions contain `paper` regions,
// a larger Q_r gives subsets, dp > 0 gives subsets of dp = 0 (and a larger dp smaller ones), for
// every friction and contact model tried (each on its own start hull; regions of different hulls
// are not compared). Exact and filtered regions are the same vectors; float regions agree on the
// well-conditioned box and, on real meshes, differ only through points at the rounding level of a
// zone boundary.

#include "certgrasp/icr/region_growing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "contact/point_wrench_cache.hpp"
#include "icr/icr_test_support.hpp"

namespace certgrasp {
namespace {

using namespace icr_test;

const std::vector<int> kBoxStart{2140, 2212, 2408, 2646};

ContactModel hard4() { return ContactModel::hard(rat(1, 2), 4); }
ContactModel sfl4() { return ContactModel::sfl(rat(1, 2), rat(1, 5), 4); }

const std::vector<int>& start_of(const GraspObject& object) {
  static std::map<const GraspObject*, std::vector<int>> cache;
  auto it = cache.find(&object);
  if (it == cache.end()) it = cache.emplace(&object, find_start_grasp(object, hard4())).first;
  return it->second;
}

IcrSettings settings(const ContactModel& m, const std::vector<int>& start, InclusionRule rule, const Exact& alpha,
                     const Uncertainty& u = {}) {
  IcrSettings s{.model = m, .contacts = start, .alpha = alpha, .rule = rule, .uncertainty = u};
  return s;
}

void report(const std::string& what, const std::string& line) {
  std::cout << "[ TREND    ] " << what << ": " << line << std::endl;
  ::testing::Test::RecordProperty(what, line);
}

std::string sizes_string(const std::vector<std::vector<int>>& regions) {
  std::ostringstream s;
  for (std::size_t i = 0; i < regions.size(); ++i) s << (i ? " " : "") << regions[i].size();
  s << " (mean " << mean_size(regions) << ")";
  return s.str();
}

// ---- maximality, membership, connectivity, bookkeeping ----------------------------------------

/// Checks the certified region set of `r` against the zone test: library point_in_zone and the
/// rule written here on zones rebuilt from a hull recomputed here.
void check_maximal(const std::string& name, const GraspObject& object, const IcrSettings& s,
                   const IcrResult<Exact>& r) {
  SCOPED_TRACE(name);
  const RegionSet<Exact>& cert = r.certified();
  ASSERT_TRUE(cert.zones.has_value()) << "the start must pass under this setting";
  const SearchZones<Exact>& z = *cert.zones;
  // The certified model of these regions: mu_min, and under theta the force primitives scaled
  // by the bound of docs/design.md section 7 (recomputed here from mu_min and theta).
  ContactModel model = s.model.with_mu(cert.mu);
  if (sgn(s.uncertainty.theta_degrees) > 0 && cert.kind == "minimal") {
    EXPECT_EQ(cert.force_scale, normal_cone_force_scale(cert.mu, s.uncertainty.theta_degrees));
    EXPECT_EQ(cert.torsion_dropped, s.model.type() != ContactType::hard);
    model = model.force_only().with_force_scale(cert.force_scale);
  }
  const bool keep_start = sgn(cert.dp) == 0;
  const Exact c = cert.dp / object.rho();
  // The hull and the zones, rebuilt here.
  const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(s.contacts), model, object.torque_frame<Exact>());
  const ConvexHull<Exact> hull = convex_hull(w.wrenches);
  const bool paper = s.rule == InclusionRule::paper;
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    SCOPED_TRACE("contact " + std::to_string(i));
    const std::vector<int>& region = cert.regions[i];
    const ZoneData mine = independent_zones(hull, w, static_cast<int>(i));
    if (region.empty()) {
      ASSERT_FALSE(keep_start);
      EXPECT_FALSE(point_in_zone(object, model, z, static_cast<int>(i), s.contacts[i]));
      EXPECT_FALSE(independent_rule(mine, paper, r.qr_squared, c, point_wrenches<Exact>(object, model, s.contacts[i])));
      EXPECT_FALSE(cert.empty_reasons[i].empty());
      continue;
    }
    EXPECT_EQ(region.front(), s.contacts[i]);
    EXPECT_EQ(std::set<int>(region.begin(), region.end()).size(), region.size()) << "a point listed twice";
    for (int p : region) {
      ASSERT_GE(p, 0);
      ASSERT_LT(static_cast<std::size_t>(p), object.num_points());
      if (keep_start && p == s.contacts[i]) continue;
      EXPECT_TRUE(point_in_zone(object, model, z, static_cast<int>(i), p)) << "region point " << p;
      EXPECT_TRUE(independent_rule(mine, paper, r.qr_squared, c, point_wrenches<Exact>(object, model, p)))
          << "region point " << p << " fails the rule written here";
    }
    const std::vector<int> outside = outer_neighbours(object, region);
    for (int p : outside) {
      EXPECT_FALSE(point_in_zone(object, model, z, static_cast<int>(i), p)) << "neighbour " << p << " passes";
      if (!is_zero(object.contact<Exact>(static_cast<int>(p)).normal)) {
        EXPECT_FALSE(independent_rule(mine, paper, r.qr_squared, c, point_wrenches<Exact>(object, model, p)))
            << "neighbour " << p << " passes the rule written here: the region is not maximal";
      }
    }
    EXPECT_TRUE(connected(object, region)) << "a region must be connected through neighbours";
    // Every point seen by the BFS is tested once (or skipped when degenerate).
    const GrowthStats& st = cert.stats[i];
    EXPECT_EQ(st.points_tested + st.points_skipped, region.size() - 1 + outside.size() + (keep_start ? 0 : 1));
  }
}

TEST(IcrRegionGrowing, MaximalConnectedBoxHardBothRules) {
  for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
    const IcrSettings s = settings(hard4(), kBoxStart, rule, rat(1, 2));
    check_maximal("box hard " + to_string(rule), box(), s, independent_contact_regions<Exact>(box(), s));
  }
}

TEST(IcrRegionGrowing, MaximalConnectedBoxSfl) {
  const IcrSettings s = settings(sfl4(), kBoxStart, InclusionRule::primitive, rat(1, 3));
  check_maximal("box sfl", box(), s, independent_contact_regions<Exact>(box(), s));
}

TEST(IcrRegionGrowing, MaximalConnectedCylinderAndFandisk) {
  {
    const IcrSettings s = settings(sfl4(), start_of(cylinder()), InclusionRule::primitive, rat(1, 2));
    check_maximal("cylinder sfl", cylinder(), s, independent_contact_regions<Exact>(cylinder(), s));
  }
  {
    ASSERT_EQ(start_of(fandisk()).size(), 4u);
    const IcrSettings s = settings(hard4(), start_of(fandisk()), InclusionRule::primitive, rat(1, 2));
    check_maximal("fandisk hard", fandisk(), s, independent_contact_regions<Exact>(fandisk(), s));
  }
}

TEST(IcrRegionGrowing, MaximalUnderPositionAndNormalUncertainty) {
  {
    Uncertainty u;
    u.dp = rat(1, 100);
    const IcrSettings s = settings(hard4(), kBoxStart, InclusionRule::primitive, rat(1, 3), u);
    const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
    ASSERT_TRUE(r.minimal.has_value());
    check_maximal("box hard dp=1/100", box(), s, r);
    // Not kept without testing: the start itself passes the robust test.
    for (int i = 0; i < 4; ++i)
      if (!r.minimal->regions[i].empty()) {
        EXPECT_TRUE(point_in_zone(box(), hard4(), *r.minimal->zones, i, kBoxStart[i]));
      }
  }
  {
    Uncertainty u;
    u.theta_degrees = 3;
    u.kappa = rat(21, 20);
    const IcrSettings s = settings(hard4(), start_of(ellipsoid()), InclusionRule::primitive, rat(1, 3), u);
    const IcrResult<Exact> r = independent_contact_regions<Exact>(ellipsoid(), s);
    ASSERT_TRUE(r.minimal.has_value());
    ASSERT_TRUE(r.mu_min.has_value());
    EXPECT_EQ(r.minimal->mu, *r.mu_min);
    check_maximal("ellipsoid hard theta=3 kappa=21/20", ellipsoid(), s, r);
  }
}

TEST(IcrRegionGrowing, GrowRegionKeepStartAndRange) {
  // Paper zones at alpha = 1/2: the start's own wrenches are not in the intersection of all
  // half-spaces of F(i) on this box (checked with the rule written here), so a tested start gives
  // an empty region and a kept one a region that holds the start.
  const ContactModel m = hard4();
  const WrenchSet<Exact> w = primitive_wrenches(box().contacts<Exact>(kBoxStart), m, box().torque_frame<Exact>());
  const ConvexHull<Exact> hull = convex_hull(w.wrenches);
  const Exact qr2 = evaluate_closure(hull).quality_squared / 4;
  const SearchZones<Exact> paper = search_zones(hull, w, qr2, InclusionRule::paper);
  const SearchZones<Exact> prim = search_zones(hull, w, qr2, InclusionRule::primitive);
  int failing_starts = 0;
  for (int i = 0; i < 4; ++i) {
    const bool start_passes = independent_rule(independent_zones(hull, w, i), true, qr2, Exact(0),
                                               point_wrenches<Exact>(box(), m, kBoxStart[i]));
    GrowthStats st;
    const auto tested = grow_region(box(), m, paper, i, kBoxStart[i], false, &st);
    if (!start_passes) {
      ++failing_starts;
      EXPECT_TRUE(tested.empty());
      EXPECT_EQ(st.points_tested, 1u);
    }
    const auto kept = grow_region(box(), m, paper, i, kBoxStart[i], true);
    ASSERT_FALSE(kept.empty());
    EXPECT_EQ(kept.front(), kBoxStart[i]);
    // Primitive zones below Q_s: the start passes, so testing it or not gives the same region.
    EXPECT_EQ(grow_region(box(), m, prim, i, kBoxStart[i], false), grow_region(box(), m, prim, i, kBoxStart[i], true));
  }
  EXPECT_GT(failing_starts, 0);
  EXPECT_THROW(grow_region(box(), m, prim, 0, -1, true), InputError);
  EXPECT_THROW(grow_region(box(), m, prim, 0, static_cast<int>(box().num_points()), true), InputError);
}

// The filters of the filtered mode (interval primitives, Kleene logic, semi-static zone tests)
// give the regions of the all-rational path, on every model, both linearisations and both rules.
// At alpha = 1 a start point whose wrench lies on the closest facet sits exactly on that zone's
// threshold: there the intervals cannot decide and the exact path must take over.
TEST(IcrRegionGrowing, FilteredAndExactGrowTheSameRegions) {
  const std::vector<ContactModel> models = {hard4(), sfl4(), ContactModel::hard(rat(3, 10), 5, Linearisation::outer),
                                            ContactModel::sfe(rat(1, 2), rat(1, 5), 3, 2)};
  std::size_t tested = 0, exact_points = 0, exact_at_alpha_one = 0;
  for (const GraspObject* object : {&box(), &ellipsoid()}) {
    const std::vector<int>& start = start_of(*object);
    for (const ContactModel& m : models) {
      const WrenchSet<Exact> w = primitive_wrenches(object->contacts<Exact>(start), m, object->torque_frame<Exact>());
      const ConvexHull<Exact> hull = convex_hull(w.wrenches);
      const ClosureResult<Exact> c = evaluate_closure(hull);
      if (!c.force_closure()) continue;
      for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper, InclusionRule::lp}) {
        for (const Exact& alpha2 : {rat(1, 4), Exact(1)}) {
          SearchZones<Exact> exact = search_zones(hull, w, c.quality_squared * alpha2, rule);
          SearchZones<Exact> filtered = exact;
          filtered.use_filters = true;
          const bool keep_start = alpha2 != 1;  // at alpha = 1 only the start points are tested
          for (int i = 0; i < static_cast<int>(start.size()); ++i) {
            GrowthStats se, sf;
            const auto re = grow_region(*object, m, exact, i, start[i], keep_start, &se);
            const auto rf = grow_region(*object, m, filtered, i, start[i], keep_start, &sf);
            EXPECT_EQ(rf, re) << to_string(rule) << " contact " << i;
            EXPECT_EQ(se.points_exact, 0u);
            EXPECT_EQ(se.zone_tests.exact_fallbacks, 0u);
            EXPECT_EQ(sf.zone_tests.lps, se.zone_tests.lps) << "the filters decide no zone the LP would";
            if (rule == InclusionRule::lp) continue;  // zones no wrench serves go to the exact LP
            tested += sf.points_tested;
            exact_points += sf.points_exact;
            if (!keep_start) exact_at_alpha_one += sf.points_exact;
          }
          if (!keep_start) break;
        }
      }
    }
  }
  EXPECT_GT(tested, 0u);
  EXPECT_LT(exact_points * 20, tested) << "the intervals should settle most points";
  EXPECT_GT(exact_at_alpha_one, 0u) << "points exactly on a threshold must reach the exact path";
  ::testing::Test::RecordProperty("points_tested", static_cast<int>(tested));
  ::testing::Test::RecordProperty("points_left_to_exact", static_cast<int>(exact_points));
}

TEST(IcrRegionGrowing, PointWrenchesAreTheGraspGenerator) {
  // point_wrenches(p) must be exactly the wrenches primitive_wrenches gives a grasp at p.
  for (const ContactModel& m : {hard4(), sfl4(), ContactModel::sfe(rat(1, 2), rat(1, 5), 4, 2)}) {
    const WrenchSet<Exact> w = primitive_wrenches(box().contacts<Exact>(kBoxStart), m, box().torque_frame<Exact>());
    for (int i = 0; i < 4; ++i) {
      const auto pw = point_wrenches<Exact>(box(), m, kBoxStart[i]);
      ASSERT_EQ(pw.size(), static_cast<std::size_t>(m.primitives_per_contact()));
      std::vector<Wrench<Exact>> mine;
      for (std::size_t p = 0; p < w.size(); ++p)
        if (w.contact_of[p] == i) mine.push_back(w.wrenches[p]);
      EXPECT_EQ(pw, mine);
    }
  }
}

TEST(IcrRegionGrowing, PointWrenchCacheKeepsTheGraspGenerator) {
  // The synthesis cache must hand out exactly primitive_wrenches' wrenches and the generator
  // report's mu scale for each point, in both arithmetics, and keep them (same storage).
  for (const ContactModel& m : {hard4(), ContactModel::sfe(rat(1, 2), rat(1, 5), 4, 2)}) {
    GeneratorReport report;
    const WrenchSet<Exact> w =
        primitive_wrenches(box().contacts<Exact>(kBoxStart), m, box().torque_frame<Exact>(), &report);
    const WrenchSet<Float> wf = primitive_wrenches(box().contacts<Float>(kBoxStart), m, box().torque_frame<Float>());
    internal::PointWrenchCache<Exact> exact(box(), m);
    internal::PointWrenchCache<Float> fl(box(), m);
    for (int i = 3; i >= 0; --i) {
      std::vector<Wrench<Exact>> mine;
      std::vector<Wrench<Float>> mine_f;
      for (std::size_t p = 0; p < w.size(); ++p)
        if (w.contact_of[p] == i) mine.push_back(w.wrenches[p]);
      for (std::size_t p = 0; p < wf.size(); ++p)
        if (wf.contact_of[p] == i) mine_f.push_back(wf.wrenches[p]);
      const auto& first = exact.wrenches(kBoxStart[i]);
      EXPECT_EQ(first, mine);
      EXPECT_EQ(&exact.wrenches(kBoxStart[i]), &first);
      EXPECT_EQ(exact.mu_scale(kBoxStart[i]), report.mu_scale[i]);
      EXPECT_EQ(fl.wrenches(kBoxStart[i]), mine_f);
    }
  }
}

// ---- containment theorems ----------------------------------------------------------------------

void expect_subsets(const std::string& what, const std::vector<std::vector<int>>& small,
                    const std::vector<std::vector<int>>& large) {
  ASSERT_EQ(small.size(), large.size());
  for (std::size_t i = 0; i < small.size(); ++i)
    EXPECT_TRUE(subset(small[i], large[i])) << what << ": region " << i << " (" << small[i].size()
                                            << " points) is not inside the larger one (" << large[i].size() << ")";
}

/// One setting of the rule-containment tests.
struct RuleCase {
  std::string name;
  const GraspObject* object;
  ContactModel model;
  std::vector<int> start;
  Exact alpha;
};

TEST(IcrRegionGrowing, PrimitiveRegionsContainPaperRegions) {
  ASSERT_EQ(start_of(cylinder()).size(), 4u);
  ASSERT_EQ(start_of(fandisk()).size(), 4u);
  const std::vector<RuleCase> cases{{"box hard 1/2", &box(), hard4(), kBoxStart, rat(1, 2)},
                                {"box hard 1/20", &box(), hard4(), kBoxStart, rat(1, 20)},
                                {"box sfl 1/10", &box(), sfl4(), kBoxStart, rat(1, 10)},
                                {"cylinder hard 1/10", &cylinder(), hard4(), start_of(cylinder()), rat(1, 10)},
                                {"fandisk hard 1/2", &fandisk(), hard4(), start_of(fandisk()), rat(1, 2)}};
  double prim_sum = 0, paper_sum = 0;
  for (const auto& c : cases) {
    const auto prim = independent_contact_regions<Exact>(*c.object, settings(c.model, c.start, InclusionRule::primitive, c.alpha));
    const auto paper = independent_contact_regions<Exact>(*c.object, settings(c.model, c.start, InclusionRule::paper, c.alpha));
    expect_subsets(c.name + " paper in primitive", paper.nominal.regions, prim.nominal.regions);
    prim_sum += mean_size(prim.nominal.regions);
    paper_sum += mean_size(paper.nominal.regions);
    report(c.name, "primitive " + sizes_string(prim.nominal.regions) + ", paper " + sizes_string(paper.nominal.regions));
  }
  report("primitive vs paper (mean over cases)", std::to_string(prim_sum / cases.size()) + " vs " +
                                                     std::to_string(paper_sum / cases.size()));
}

TEST(IcrRegionGrowing, LpRegionsContainPrimitiveRegionsAndAreMaximal) {
  // lp ⊇ primitive (P4.7), and the lp regions are exactly the components of the lp rule decided
  // here (one wrench per zone, or cddlib's LP, tests/icr/icr_test_support.hpp) on zones rebuilt
  // from a hull recomputed here: every member passes it, every outer neighbour fails it. The LP's
  // right-hand sides are the library's, checked here to be tight upper bounds of Q_r |a_k|.
  ASSERT_EQ(start_of(fandisk()).size(), 4u);
  ASSERT_EQ(start_of(cylinder()).size(), 4u);
  const std::vector<RuleCase> cases{{"box hard 1/2", &box(), hard4(), kBoxStart, rat(1, 2)},
                                {"box sfl 1/10", &box(), sfl4(), kBoxStart, rat(1, 10)},
                                {"cylinder hard 1/3", &cylinder(), hard4(), start_of(cylinder()), rat(1, 3)},
                                {"fandisk hard 1/2", &fandisk(), hard4(), start_of(fandisk()), rat(1, 2)}};
  std::size_t lp_only = 0, prim_total = 0, lp_total = 0;
  const Exact slack = 1 + Exact(1, mpz_class(1) << 60);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const IcrSettings sp = settings(c.model, c.start, InclusionRule::primitive, c.alpha);
    const IcrSettings sl = settings(c.model, c.start, InclusionRule::lp, c.alpha);
    const auto prim = independent_contact_regions<Exact>(*c.object, sp);
    const auto lp = independent_contact_regions<Exact>(*c.object, sl);
    expect_subsets(c.name + " primitive in lp", prim.nominal.regions, lp.nominal.regions);
    ASSERT_TRUE(lp.nominal.zones.has_value());
    const SearchZones<Exact>& z = *lp.nominal.zones;
    const WrenchSet<Exact> w =
        primitive_wrenches(c.object->contacts<Exact>(c.start), c.model, c.object->torque_frame<Exact>());
    const ConvexHull<Exact> hull = convex_hull(w.wrenches);
    for (std::size_t i = 0; i < c.start.size(); ++i) {
      const ZoneData mine = independent_zones(hull, w, static_cast<int>(i));
      std::vector<Exact> t;
      for (std::size_t k = 0; k < mine.normals.size(); ++k) {
        const Exact& tk = z.facets[mine.global[k]].lp_threshold;
        const Exact y = lp.qr_squared * dot_exact(mine.normals[k], mine.normals[k]);
        ASSERT_GE(sgn(tk), 0);
        ASSERT_GE(tk * tk, y) << "lp threshold below Q_r |a|";
        ASSERT_LE(tk * tk, y * slack * slack) << "lp threshold not tight";
        t.push_back(tk);
      }
      const std::vector<int>& region = lp.nominal.regions[i];
      ASSERT_FALSE(region.empty());
      EXPECT_EQ(region.front(), c.start[i]);
      for (int p : region) {
        if (p == c.start[i]) continue;
        EXPECT_TRUE(independent_lp_rule(mine, t, lp.qr_squared, point_wrenches<Exact>(*c.object, c.model, p)))
            << "region point " << p << " fails the lp rule decided here";
      }
      for (int p : outer_neighbours(*c.object, region)) {
        if (is_zero(c.object->contact<Exact>(p).normal)) continue;
        EXPECT_FALSE(independent_lp_rule(mine, t, lp.qr_squared, point_wrenches<Exact>(*c.object, c.model, p)))
            << "neighbour " << p << " passes the lp rule decided here: the region is not maximal";
      }
      EXPECT_TRUE(connected(*c.object, region));
      lp_only += region.size() - prim.nominal.regions[i].size();
      prim_total += prim.nominal.regions[i].size();
      lp_total += region.size();
    }
    report(c.name, "primitive " + sizes_string(prim.nominal.regions) + ", lp " + sizes_string(lp.nominal.regions));
  }
  EXPECT_GT(lp_only, 0u) << "lp admits points the primitive rule refuses on these meshes";
  report("lp vs primitive (points over all cases)", std::to_string(lp_total) + " vs " + std::to_string(prim_total));
}

TEST(IcrRegionGrowing, NonTrivialPaperRegionsSixContacts) {
  // Six hard contacts with little friction, where paper regions exceed the start: maximality for
  // the paper rule and containment in the primitive regions.
  const ContactModel m = ContactModel::hard(rat(1, 5), 3);
  const std::vector<int> start = find_nontrivial_paper_grasp(box(), m, 6, rat(1, 2), 3);
  ASSERT_EQ(start.size(), 6u);
  for (const Exact& alpha : {rat(1, 2), rat(1, 10)}) {
    const IcrSettings sp = settings(m, start, InclusionRule::paper, alpha);
    const IcrSettings sq = settings(m, start, InclusionRule::primitive, alpha);
    const auto paper = independent_contact_regions<Exact>(box(), sp);
    const auto prim = independent_contact_regions<Exact>(box(), sq);
    check_maximal("box n=6 paper alpha " + to_string(alpha), box(), sp, paper);
    check_maximal("box n=6 primitive alpha " + to_string(alpha), box(), sq, prim);
    expect_subsets("box n=6 paper in primitive", paper.nominal.regions, prim.nominal.regions);
    bool nontrivial = false;
    for (const auto& r : paper.nominal.regions) nontrivial |= r.size() > 1;
    EXPECT_TRUE(nontrivial);
    report("box hard n=6 mu=1/5 m=3 alpha " + to_string(alpha),
           "primitive " + sizes_string(prim.nominal.regions) + ", paper " + sizes_string(paper.nominal.regions));
  }
}

TEST(IcrRegionGrowing, LargerRequiredQualityGivesSubsets) {
  for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
    std::vector<std::vector<int>> previous;
    std::ostringstream line;
    for (const Exact& alpha : {rat(1, 20), rat(1, 4), rat(1, 2), rat(3, 4), Exact(1)}) {
      const auto r = independent_contact_regions<Exact>(box(), settings(hard4(), kBoxStart, rule, alpha));
      if (!previous.empty()) expect_subsets("alpha " + to_string(alpha) + " " + to_string(rule), r.nominal.regions, previous);
      previous = r.nominal.regions;
      line << "alpha " << to_string(alpha) << ": " << mean_size(r.nominal.regions) << "; ";
    }
    report("box hard " + to_string(rule) + " vs alpha", line.str());
  }
  // And on a real mesh.
  ASSERT_EQ(start_of(fandisk()).size(), 4u);
  const auto lo = independent_contact_regions<Exact>(fandisk(), settings(hard4(), start_of(fandisk()), InclusionRule::primitive, rat(1, 3)));
  const auto hi = independent_contact_regions<Exact>(fandisk(), settings(hard4(), start_of(fandisk()), InclusionRule::primitive, rat(2, 3)));
  expect_subsets("fandisk alpha 2/3 in 1/3", hi.nominal.regions, lo.nominal.regions);
}

TEST(IcrRegionGrowing, PositionUncertaintyGivesSubsets) {
  for (const ContactModel& m : {hard4(), sfl4()}) {
    std::vector<std::vector<int>> previous;
    std::ostringstream line;
    for (const Exact& dp : {Exact(0), rat(1, 200), rat(1, 100), rat(1, 50), rat(1, 20)}) {
      Uncertainty u;
      u.dp = dp;
      const auto r = independent_contact_regions<Exact>(box(), settings(m, kBoxStart, InclusionRule::primitive, rat(1, 4), u));
      if (sgn(dp) > 0) {
        ASSERT_TRUE(r.minimal.has_value());
        expect_subsets("dp " + to_string(dp) + " minimal in nominal", r.minimal->regions, r.nominal.regions);
        expect_subsets("dp " + to_string(dp) + " in the previous dp", r.minimal->regions, previous);
      }
      previous = r.certified().regions;
      line << "dp " << to_string(dp) << ": " << mean_size(previous) << "; ";
    }
    report("box " + to_string(m.type()) + " vs dp", line.str());
  }
}

// ---- exact vs float ------------------------------------------------------------------------------

std::string region_difference(const std::vector<int>& a, const std::vector<int>& b) {
  const std::set<int> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  std::ostringstream s;
  s << "exact only:";
  for (int p : sa)
    if (!sb.count(p)) s << " " << p;
  s << "; float only:";
  for (int p : sb)
    if (!sa.count(p)) s << " " << p;
  return s.str();
}

TEST(IcrRegionGrowing, ExactAndFloatAgreeOnTheBox) {
  for (const ContactModel& m : {hard4(), sfl4()}) {
    for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
      const IcrSettings s = settings(m, kBoxStart, rule, rat(1, 2));
      const auto ex = independent_contact_regions<Exact>(box(), s);
      const auto fl = independent_contact_regions<Float>(box(), s);
      EXPECT_NEAR(fl.qs, ex.qs, 1e-12);
      ASSERT_EQ(fl.nominal.regions.size(), ex.nominal.regions.size());
      for (std::size_t i = 0; i < ex.nominal.regions.size(); ++i) {
        const auto& a = ex.nominal.regions[i];
        const auto& b = fl.nominal.regions[i];
        EXPECT_EQ(std::set<int>(a.begin(), a.end()), std::set<int>(b.begin(), b.end()))
            << to_string(m.type()) << " " << to_string(rule) << " region " << i << ": " << region_difference(a, b);
      }
    }
  }
}

// ---- exact, filtered and float on real meshes ------------------------------------------------------

constexpr unsigned long kMarginBits = 256;

/// (a.x - Q_r |a|) / (|a| |x|) from the exact data, in 256-bit floating point (qr2 = Q_r^2).
double relative_margin(const Wrench<Exact>& a, const Exact& qr2, const Wrench<Exact>& x) {
  auto big = [](const Exact& q) {
    mpf_class r(0, kMarginBits);
    r = q;
    return r;
  };
  auto root = [&](const Exact& q) {
    mpf_class r(0, kMarginBits);
    mpf_sqrt(r.get_mpf_t(), big(q).get_mpf_t());
    return r;
  };
  const Exact a2 = dot_exact(a, a);
  const mpf_class scale = root(a2 * dot_exact(x, x));
  if (scale == 0) return HUGE_VAL;
  mpf_class m(0, kMarginBits);
  m = (big(dot_exact(a, x)) - root(qr2 * a2)) / scale;
  return m.get_d();
}

/// The smallest |relative margin| among the atoms of a contact's rule at one point: every facet of
/// F(i) against every wrench of the point.
double closest_atom(const ZoneData& z, const Exact& qr2, const std::vector<Wrench<Exact>>& wrenches) {
  double best = HUGE_VAL;
  for (const auto& a : z.normals)
    for (const auto& x : wrenches) best = std::min(best, std::fabs(relative_margin(a, qr2, x)));
  return best;
}

/// The connected component of `start` among the points accepted by `pass`, searched here (the
/// start kept untested, points with a zero normal never join); every decision is stored in
/// `decided`.
std::set<int> component(const GraspObject& object, int start, const std::function<bool(int)>& pass,
                        std::map<int, bool>& decided) {
  const auto& pts = object.float_points();
  std::set<int> in{start};
  std::vector<int> stack{start};
  while (!stack.empty()) {
    const int h = stack.back();
    stack.pop_back();
    for (int k = pts.neighbour_offsets[h]; k < pts.neighbour_offsets[h + 1]; ++k) {
      const int s = pts.neighbours[k];
      if (in.count(s) || decided.count(s)) continue;
      const bool ok = !is_zero(pts.normals[s]) && pass(s);
      decided[s] = ok;
      if (ok) {
        in.insert(s);
        stack.push_back(s);
      }
    }
  }
  return in;
}

/// A rational Q_r (Q_r^2 < Q_s^2) within 2^-64 below a.x / |a| for a facet a of F(i) and a wrench x
/// of a neighbour of start point i with Q_s^2 / 16 < (a.x)^2 / |a|^2 < Q_s^2 (the one nearest
/// Q_s^2 / 4): that half-space decision sits below the float rounding level.
struct NearBoundary {
  Exact qr;
  int contact = -1, point = -1;
};

std::optional<NearBoundary> near_boundary_qr(const GraspObject& object, const ContactModel& m,
                                             const ConvexHull<Exact>& hull, const WrenchSet<Exact>& w,
                                             const std::vector<int>& start, const Exact& qs2) {
  const auto& pts = object.float_points();
  std::optional<Exact> best_v2;
  NearBoundary out;
  for (int i = 0; i < static_cast<int>(start.size()); ++i) {
    const ZoneData z = independent_zones(hull, w, i);
    for (int k = pts.neighbour_offsets[start[i]]; k < pts.neighbour_offsets[start[i] + 1]; ++k) {
      const int p = pts.neighbours[k];
      if (is_zero(object.contact<Exact>(p).normal)) continue;
      for (const auto& x : point_wrenches<Exact>(object, m, p))
        for (const auto& a : z.normals) {
          const Exact A = dot_exact(a, x);
          if (sgn(A) <= 0) continue;
          const Exact v2 = A * A / dot_exact(a, a);
          if (v2 * 16 <= qs2 || v2 >= qs2) continue;
          if (!best_v2 || abs(v2 - qs2 / 4) < abs(*best_v2 - qs2 / 4)) {
            best_v2 = v2;
            out.contact = i;
            out.point = p;
          }
        }
    }
  }
  if (!best_v2) return std::nullopt;
  mpf_class v(0, kMarginBits), v2(0, kMarginBits);
  v2 = *best_v2;
  mpf_sqrt(v.get_mpf_t(), v2.get_mpf_t());
  const mpz_class two64 = mpz_class(1) << 64;
  mpf_class scaled(0, kMarginBits);
  scaled = v * two64;
  out.qr = Exact(mpz_class(scaled), two64);
  out.qr.canonicalize();
  return out;
}

// Float decides every half-space in double and certifies nothing; exact and filtered decide them
// exactly and give the same regions (P5.8). The exact region is the connected component of the
// start among the points passing the rule re-decided here (P4.1 on zones rebuilt here), the float
// region the component among the points passing the float rule. So the regions can differ only
// through points where the two rules disagree, and the float rule can only disagree with the exact
// one at a point having an atom (a facet of F(i) against a wrench of the point) within rounding
// error of its boundary: |a.x - Q_r |a|| < 1e-9 |a| |x| (the double errors are near 1e-15 here).
// Second Q_r: a rational put within 2^-64 of one such boundary on purpose.
TEST(IcrRegionGrowing, ExactFilteredAndFloatOnRealMeshes) {
  const ContactModel m = hard4();
  std::size_t compared = 0, disagreements = 0, differing_points = 0;
  for (const GraspObject* obj : {&cylinder(), &fandisk()}) {
    const std::vector<int>& start = start_of(*obj);
    ASSERT_EQ(start.size(), 4u);
    const WrenchSet<Exact> w = primitive_wrenches(obj->contacts<Exact>(start), m, obj->torque_frame<Exact>());
    const ConvexHull<Exact> hull = convex_hull(w.wrenches);
    const ClosureResult<Exact> closure = evaluate_closure(hull);
    ASSERT_TRUE(closure.force_closure());
    const std::optional<NearBoundary> nb = near_boundary_qr(*obj, m, hull, w, start, closure.quality_squared);
    ASSERT_TRUE(nb.has_value()) << "no start neighbour has a wrench in the wanted range";
    // That point is decided by both searches (it neighbours the start), at the rounding level.
    EXPECT_LT(closest_atom(independent_zones(hull, w, nb->contact), nb->qr * nb->qr,
                           point_wrenches<Exact>(*obj, m, nb->point)),
              1e-18);
    IcrSettings near = settings(m, start, InclusionRule::primitive, rat(1, 2));
    near.alpha.reset();
    near.qr = nb->qr;
    for (const IcrSettings& base : {settings(m, start, InclusionRule::primitive, rat(1, 2)), near}) {
      const std::string name = std::string(obj == &fandisk() ? "fandisk" : "cylinder") +
                               (base.alpha ? " alpha 1/2" : " Q_r " + to_string(*base.qr));
      SCOPED_TRACE(name);
      IcrSettings se = base, sf = base;
      se.arithmetic = Arithmetic::exact;
      sf.arithmetic = Arithmetic::filtered;
      const IcrResult<Exact> ex = independent_contact_regions<Exact>(*obj, se);
      const IcrResult<Exact> fi = independent_contact_regions<Exact>(*obj, sf);
      const IcrResult<Float> fl = independent_contact_regions<Float>(*obj, base);
      EXPECT_TRUE(ex.nominal.certified);
      EXPECT_TRUE(ex.nominal.not_certified_reason.empty());
      EXPECT_TRUE(fi.nominal.certified);
      EXPECT_TRUE(fi.nominal.not_certified_reason.empty());
      EXPECT_FALSE(fl.nominal.certified);
      EXPECT_FALSE(fl.nominal.not_certified_reason.empty());
      EXPECT_EQ(ex.qs_squared, closure.quality_squared);
      EXPECT_EQ(fi.qs_squared, ex.qs_squared);
      EXPECT_EQ(fi.qr_squared, ex.qr_squared);
      EXPECT_EQ(fi.nominal.regions, ex.nominal.regions) << "filtered and exact regions must be the same vectors";
      EXPECT_NEAR(fl.qs, std::sqrt(to_double(closure.quality_squared)), 1e-9 * fl.qs);
      ASSERT_TRUE(fl.nominal.zones.has_value());
      const Exact qr2 = ex.qr_squared;
      for (int i = 0; i < 4; ++i) {
        SCOPED_TRACE("contact " + std::to_string(i));
        const ZoneData mine = independent_zones(hull, w, i);
        auto exact_rule = [&](int p) {
          return independent_rule(mine, false, qr2, Exact(0), point_wrenches<Exact>(*obj, m, p));
        };
        auto float_rule = [&](int p) { return point_in_zone<Float>(*obj, m, *fl.nominal.zones, i, p); };
        std::map<int, bool> exact_pass, float_pass;
        const std::set<int> exact_component = component(*obj, start[i], exact_rule, exact_pass);
        const std::set<int> float_component = component(*obj, start[i], float_rule, float_pass);
        const std::vector<int>& re = ex.nominal.regions[i];
        const std::vector<int>& rf = fl.nominal.regions[i];
        ASSERT_FALSE(re.empty());
        EXPECT_EQ(re.front(), start[i]);
        EXPECT_EQ(std::set<int>(re.begin(), re.end()), exact_component);
        EXPECT_EQ(re.size(), exact_component.size()) << "a point listed twice";
        ASSERT_FALSE(rf.empty());
        EXPECT_EQ(rf.front(), start[i]);
        EXPECT_EQ(std::set<int>(rf.begin(), rf.end()), float_component);
        std::set<int> difference;
        std::set_symmetric_difference(exact_component.begin(), exact_component.end(), float_component.begin(),
                                      float_component.end(), std::inserter(difference, difference.end()));
        differing_points += difference.size();
        // Every point either search decided: the two rules, and how close its nearest atom is.
        std::set<int> decided;
        for (const auto& [p, pass] : exact_pass) decided.insert(p);
        for (const auto& [p, pass] : float_pass) decided.insert(p);
        for (int p : decided) {
          if (is_zero(obj->contact<Exact>(static_cast<int>(p)).normal)) continue;
          const bool e = exact_pass.count(p) ? exact_pass.at(p) : exact_rule(p);
          const bool f = float_pass.count(p) ? float_pass.at(p) : float_rule(p);
          ++compared;
          if (e != f) {
            ++disagreements;
            const double margin = closest_atom(mine, qr2, point_wrenches<Exact>(*obj, m, p));
            EXPECT_LT(margin, 1e-9) << "point " << p << ": exact says " << e << ", float says " << f
                                    << " with every atom at relative margin >= " << margin;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 100u);
  ::testing::Test::RecordProperty("points_compared", static_cast<int>(compared));
  ::testing::Test::RecordProperty("rule_disagreements", static_cast<int>(disagreements));
  ::testing::Test::RecordProperty("region_differences", static_cast<int>(differing_points));
}

// ---- provable monotonicity, for each friction and contact model ----------------------------------

/// Containments checked per relation, and how many were strict (so that no relation is vacuous).
struct Nesting {
  std::map<std::string, int> checked, strict;
};

void expect_nested(const std::string& relation, const std::string& what, const std::vector<std::vector<int>>& small,
                   const std::vector<std::vector<int>>& large, Nesting& count) {
  expect_subsets(relation + ": " + what, small, large);
  for (std::size_t i = 0; i < small.size() && i < large.size(); ++i) {
    ++count.checked[relation];
    if (small[i].size() < large[i].size()) ++count.strict[relation];
  }
}

/// The relations that hold among regions grown from ONE start hull (object, model and start fixed),
/// whatever friction or contact model made that hull:
///  (d) with dp = 0 every region is non-empty and lists its start first (P4.4: kept untested);
///  (a) paper regions lie in primitive regions (P4.2: primitive admits every point paper admits, and
///      the component of the start can only grow with the set of admitted points);
///  (b) a smaller Q_r gives supersets (every H_k grows, and both rules are monotone in the H_k);
///  (c) a larger dp gives subsets, dp = 0 the largest (the robust half-spaces shrink as dp grows,
///      P4.5; dp > 0 tests the start, dp = 0 keeps it). The nominal regions ignore dp.
/// `alphas` decreasing, `dps` increasing; (c) runs at the first alpha.
void check_monotone(const std::string& name, const GraspObject& object, const ContactModel& model,
                    const std::vector<int>& start, const std::vector<Exact>& alphas, const std::vector<Exact>& dps,
                    Nesting& count) {
  SCOPED_TRACE(name);
  ASSERT_TRUE(exact_closure(object, model, start).force_closure());
  const std::vector<InclusionRule> rules{InclusionRule::primitive, InclusionRule::paper};
  std::map<InclusionRule, std::vector<std::vector<int>>> previous, at_first_alpha;
  for (const Exact& alpha : alphas) {
    std::map<InclusionRule, std::vector<std::vector<int>>> now;
    for (InclusionRule rule : rules) {
      const auto r = independent_contact_regions<Exact>(object, settings(model, start, rule, alpha));
      EXPECT_TRUE(r.nominal.certified);
      ASSERT_EQ(r.nominal.regions.size(), start.size());
      for (std::size_t i = 0; i < start.size(); ++i) {
        ASSERT_FALSE(r.nominal.regions[i].empty()) << "(d) region " << i << " alpha " << to_string(alpha);
        EXPECT_EQ(r.nominal.regions[i].front(), start[i]) << "(d) region " << i << " alpha " << to_string(alpha);
      }
      if (previous.count(rule))
        expect_nested("(b) smaller Q_r", to_string(rule) + " up to alpha " + to_string(alpha), previous[rule],
                      r.nominal.regions, count);
      now[rule] = r.nominal.regions;
    }
    expect_nested("(a) paper in primitive", "alpha " + to_string(alpha), now[InclusionRule::paper],
                  now[InclusionRule::primitive], count);
    if (previous.empty()) at_first_alpha = now;
    previous = now;
  }
  for (InclusionRule rule : rules) {
    std::vector<std::vector<int>> larger = at_first_alpha[rule];
    for (const Exact& dp : dps) {
      Uncertainty u;
      u.dp = dp;
      const auto r = independent_contact_regions<Exact>(object, settings(model, start, rule, alphas.front(), u));
      ASSERT_TRUE(r.minimal.has_value());
      EXPECT_EQ(r.minimal->dp, dp);
      EXPECT_EQ(r.minimal->mu, model.mu());
      EXPECT_TRUE(r.minimal->certified);
      EXPECT_EQ(r.nominal.regions, at_first_alpha[rule]) << "the nominal regions do not depend on dp";
      expect_nested("(c) larger dp", to_string(rule) + " up to dp " + to_string(dp), r.minimal->regions, larger,
                    count);
      larger = r.minimal->regions;
    }
  }
}

/// A rational q with q^2 <= x (x >= 0), within 2^-30 of sqrt(x).
Exact sqrt_below(const Exact& x) {
  const mpz_class scaled = (x.get_num() << 60) / x.get_den();
  mpz_class r;
  mpz_sqrt(r.get_mpz_t(), scaled.get_mpz_t());
  Exact q(r, mpz_class(1) << 30);
  q.canonicalize();
  return q;
}

/// Every relation must have been strict somewhere, or the sweep would not test it.
void expect_not_vacuous(const Nesting& count) {
  EXPECT_EQ(count.checked.size(), 3u);
  for (const auto& [relation, n] : count.checked) {
    const auto it = count.strict.find(relation);
    const int strict = it == count.strict.end() ? 0 : it->second;
    EXPECT_GT(strict, 0) << relation << ": every containment was an equality, the sweep tests nothing";
    ::testing::Test::RecordProperty(relation, std::to_string(strict) + " strict of " + std::to_string(n));
  }
}

TEST(IcrRegionGrowing, MonotoneForEachFrictionAndContactModelBox) {
  Nesting count;
  const std::vector<Exact> alphas{rat(1, 2), rat(1, 4)}, dps{rat(1, 100), rat(1, 50)};
  for (const Exact& mu : {rat(2, 5), rat(1, 2), rat(7, 10), Exact(1)})
    check_monotone("box hard mu " + to_string(mu), box(), ContactModel::hard(mu, 4), kBoxStart, alphas, dps, count);
  for (const Exact& mu_t : {rat(1, 5), rat(1, 2)})
    check_monotone("box sfl mu_t " + to_string(mu_t), box(), ContactModel::sfl(rat(1, 2), mu_t, 4), kBoxStart, alphas,
                   dps, count);
  expect_not_vacuous(count);
}

TEST(IcrRegionGrowing, MonotoneForEachContactModelRealMeshes) {
  ASSERT_EQ(start_of(cylinder()).size(), 4u);
  ASSERT_EQ(start_of(fandisk()).size(), 4u);
  Nesting count;
  for (const ContactModel& m : {hard4(), sfl4()})
    check_monotone("cylinder " + to_string(m.type()), cylinder(), m, start_of(cylinder()), {rat(1, 2), rat(1, 4)},
                   {rat(1, 100), rat(1, 50)}, count);
  // The robust tests are all rational: on fandisk (long coordinates) dp runs with hard contacts only.
  check_monotone("fandisk hard", fandisk(), hard4(), start_of(fandisk()), {rat(1, 2), rat(1, 3)},
                 {rat(1, 200), rat(1, 100)}, count);
  check_monotone("fandisk sfl", fandisk(), sfl4(), start_of(fandisk()), {rat(1, 2), rat(1, 3)}, {}, count);
  expect_not_vacuous(count);
}

// Friction reduction alone (theta = 0): the minimal model is the nominal one with mu / kappa exactly
// (docs/design.md section 7), so at the same absolute Q_r the minimal regions are the regions grown from
// the hull of mu / kappa, with and without dp; they are certified and the nominal ones are not.
// (Regions for different kappa come from different hulls and are not nested in general.)
TEST(IcrRegionGrowing, FrictionReductionIsTheReducedFrictionHull) {
  struct Case {
    const GraspObject* object;
    std::vector<int> start;
    Exact kappa;
  };
  ASSERT_EQ(start_of(fandisk()).size(), 4u);
  const std::vector<Case> cases{{&box(), kBoxStart, rat(11, 10)},
                                {&box(), kBoxStart, rat(5, 4)},
                                {&box(), kBoxStart, rat(3, 2)},
                                {&fandisk(), start_of(fandisk()), rat(5, 4)}};
  for (const Case& c : cases) {
    SCOPED_TRACE((c.object == &box() ? "box kappa " : "fandisk kappa ") + to_string(c.kappa));
    const Exact mu_k = rat(1, 2) / c.kappa;
    const ContactModel reduced = ContactModel::hard(mu_k, 4);
    const ClosureResult<Exact> rc = exact_closure(*c.object, reduced, c.start);
    ASSERT_TRUE(rc.force_closure());
    // Q_r <= Q_s(mu / kappa) / 3 <= Q_s(mu): with m = 4 the reduced cone's primitives are convex
    // combinations of the nominal ones (n is the mean of the four ring primitives).
    const Exact qr = sqrt_below(rc.quality_squared / 9);
    for (const Exact& dp : {Exact(0), rat(1, 100)}) {
      Uncertainty u;
      u.kappa = c.kappa;
      u.dp = dp;
      IcrSettings s = settings(hard4(), c.start, InclusionRule::primitive, Exact(1), u);
      s.alpha.reset();
      s.qr = qr;
      const auto r = independent_contact_regions<Exact>(*c.object, s);
      ASSERT_TRUE(r.minimal.has_value());
      EXPECT_EQ(r.minimal->mu, mu_k);
      EXPECT_EQ(r.minimal->force_scale, 1);
      EXPECT_TRUE(r.minimal->certified);
      EXPECT_FALSE(r.nominal.certified);
      EXPECT_FALSE(r.nominal.not_certified_reason.empty());
      EXPECT_EQ(r.minimal->start.quality_squared, rc.quality_squared);
      Uncertainty only_dp;
      only_dp.dp = dp;
      IcrSettings d = settings(reduced, c.start, InclusionRule::primitive, Exact(1), only_dp);
      d.alpha.reset();
      d.qr = qr;
      const auto direct = independent_contact_regions<Exact>(*c.object, d);
      EXPECT_EQ(r.minimal->regions, direct.certified().regions) << "dp " << to_string(dp);
      for (std::size_t i = 0; i < c.start.size() && sgn(dp) == 0; ++i) {
        ASSERT_FALSE(r.minimal->regions[i].empty());
        EXPECT_EQ(r.minimal->regions[i].front(), c.start[i]);
      }
    }
  }
}

}  // namespace
}  // namespace certgrasp
