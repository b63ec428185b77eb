// Tests of include/certgrasp/icr/region_growing.hpp: the regions are exactly the connected
// components of the zone test around the start (maximality: every mesh neighbour outside a region
// fails the test, decided both by the library and by the rule written in tests/icr; every region
// point passes it, except the start kept without position uncertainty), the BFS bookkeeping, and
// the containment theorems of design.md section 4: `primitive` regions contain `paper` regions,
// a larger Q_r gives subsets, dp > 0 gives subsets of dp = 0 (and a larger dp smaller ones).
// Exact and float regions agree on the well-conditioned box. Trends are printed, not asserted.

#include "certgrasp/icr/region_growing.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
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
  IcrSettings s{m, start, alpha, {}, rule, u};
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
  // by the bound of design.md section 7 (recomputed here from mu_min and theta).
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
      if (!is_zero(object.exact_points().normals[p])) {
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
      for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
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

// ---- containment theorems ----------------------------------------------------------------------

void expect_subsets(const std::string& what, const std::vector<std::vector<int>>& small,
                    const std::vector<std::vector<int>>& large) {
  ASSERT_EQ(small.size(), large.size());
  for (std::size_t i = 0; i < small.size(); ++i)
    EXPECT_TRUE(subset(small[i], large[i])) << what << ": region " << i << " (" << small[i].size()
                                            << " points) is not inside the larger one (" << large[i].size() << ")";
}

TEST(IcrRegionGrowing, PrimitiveRegionsContainPaperRegions) {
  struct Case {
    std::string name;
    const GraspObject* object;
    ContactModel model;
    std::vector<int> start;
    Exact alpha;
  };
  ASSERT_EQ(start_of(cylinder()).size(), 4u);
  ASSERT_EQ(start_of(fandisk()).size(), 4u);
  const std::vector<Case> cases{{"box hard 1/2", &box(), hard4(), kBoxStart, rat(1, 2)},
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

TEST(IcrRegionGrowing, ExactAndFloatOnRealMeshesReported) {
  // Not asserted (float decisions near a zone boundary may differ): the differences are reported.
  for (const GraspObject* obj : {&cylinder(), &fandisk()}) {
    ASSERT_EQ(start_of(*obj).size(), 4u);
    const IcrSettings s = settings(hard4(), start_of(*obj), InclusionRule::primitive, rat(1, 2));
    const auto ex = independent_contact_regions<Exact>(*obj, s);
    const auto fl = independent_contact_regions<Float>(*obj, s);
    std::ostringstream line;
    int differing = 0;
    for (std::size_t i = 0; i < ex.nominal.regions.size(); ++i) {
      const auto& a = ex.nominal.regions[i];
      const auto& b = fl.nominal.regions[i];
      if (std::set<int>(a.begin(), a.end()) != std::set<int>(b.begin(), b.end())) {
        ++differing;
        line << "region " << i << " " << region_difference(a, b) << "; ";
      }
    }
    report(obj == &fandisk() ? "fandisk hard exact vs float" : "cylinder hard exact vs float",
           differing == 0 ? "identical" : line.str());
  }
}

// ---- trends (measured, reported, not asserted) ------------------------------------------------------

TEST(IcrRegionGrowing, TrendsFrictionAndContactModel) {
  std::ostringstream mu_line;
  for (const Exact& mu : {rat(2, 5), rat(1, 2), rat(7, 10), Exact(1)}) {
    const ContactModel m = ContactModel::hard(mu, 4);
    if (!exact_closure(box(), m, kBoxStart).force_closure()) {
      mu_line << "mu " << to_string(mu) << ": start not force closure; ";
      continue;
    }
    const auto r = independent_contact_regions<Exact>(box(), settings(m, kBoxStart, InclusionRule::primitive, rat(1, 2)));
    mu_line << "mu " << to_string(mu) << ": " << mean_size(r.nominal.regions) << "; ";
  }
  report("box hard primitive alpha=1/2 vs mu", mu_line.str());
  std::ostringstream model_line;
  for (const ContactModel& m : {hard4(), sfl4(), ContactModel::sfl(rat(1, 2), rat(1, 2), 4)}) {
    const auto r = independent_contact_regions<Exact>(box(), settings(m, kBoxStart, InclusionRule::primitive, rat(1, 2)));
    model_line << to_string(m.type()) << " mu_t " << to_string(m.mu_torsion()) << ": " << mean_size(r.nominal.regions) << "; ";
  }
  report("box primitive alpha=1/2 vs contact model", model_line.str());
  std::ostringstream kappa_line;
  for (const Exact& kappa : {rat(11, 10), rat(5, 4), rat(3, 2)}) {
    Uncertainty u;
    u.kappa = kappa;
    const auto r = independent_contact_regions<Exact>(box(), settings(hard4(), kBoxStart, InclusionRule::primitive, rat(1, 4), u));
    kappa_line << "kappa " << to_string(kappa) << ": nominal " << mean_size(r.nominal.regions) << ", minimal "
               << (r.minimal ? mean_size(r.minimal->regions) : 0.0) << "; ";
  }
  report("box hard primitive alpha=1/4 nominal vs minimal", kappa_line.str());
}

}  // namespace
}  // namespace certgrasp
