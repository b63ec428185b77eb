// The ICR objectives of synthesize() (include/certgrasp/synthesis/grasp_search.hpp, docs/design.md
// section 6): the returned start's certified regions are at least as large as those of the best-Q
// start under the same settings (a property: the best-Q start is among the ranked candidates),
// the reported sizes are those of an independent ICR computation of the same start, and the
// regions are certified: grasps drawn from them (boundary points included) have Q^2 >= Q_r^2 by
// the brute-force oracle (tests/oracle/brute_force_hull.hpp), and the start's exact Q^2 is the
// oracle's.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "icr/icr_test_support.hpp"
#include "oracle/brute_force_hull.hpp"

namespace certgrasp {
namespace {

using namespace icr_test;

const ContactModel kHard4 = ContactModel::hard(rat(1, 2), 4);

SynthesisSettings search_settings(SynthesisObjective objective, int best = 1) {
  SynthesisSettings s{.model = kHard4, .fingers = 4, .seed = 3, .restarts = 6, .best = best};
  s.objective.objective = objective;
  if (objective != SynthesisObjective::quality) {
    s.objective.alpha = rat(1, 2);
    s.objective.candidates = 6;
  }
  return s;
}

/// The certified regions of a start, computed here with the ICR module directly.
std::vector<std::vector<int>> regions_of(const GraspObject& object, const std::vector<int>& start,
                                         const std::optional<Exact>& alpha, const std::optional<Exact>& qr) {
  IcrSettings s{.model = kHard4, .contacts = start, .alpha = alpha, .qr = qr};
  return independent_contact_regions<Exact>(object, s).certified().regions;
}

std::size_t value(const std::vector<std::vector<int>>& regions, SynthesisObjective o) {
  std::size_t total = 0, smallest = regions.empty() ? 0 : regions.front().size();
  for (const auto& r : regions) {
    total += r.size();
    smallest = std::min(smallest, r.size());
  }
  if (smallest == 0) total = 0;
  return o == SynthesisObjective::icr_min ? smallest : total;
}

std::vector<std::size_t> sizes(const std::vector<std::vector<int>>& regions) {
  std::vector<std::size_t> out;
  for (const auto& r : regions) out.push_back(r.size());
  return out;
}

/// Grasps with one point per region have Q^2 >= qr2 by the brute-force oracle.
void check_certified(const GraspObject& object, const std::vector<std::vector<int>>& regions, const Exact& qr2,
                     unsigned seed) {
  std::mt19937 rng(seed);
  const auto grasps = draw_grasps(object, regions, 6, rng);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) {
    const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(g), kHard4, object.torque_frame<Exact>());
    EXPECT_GE(oracle::oracle_quality_squared(w.wrenches), qr2);
  }
}

TEST(RegionObjective, WinnerHasRegionsAtLeastThoseOfTheBestQStartAndTheyAreCertified) {
  const GraspObject& object = box();
  const SynthesisResult by_quality = synthesize(object, search_settings(SynthesisObjective::quality));
  ASSERT_FALSE(by_quality.grasps.empty());
  const std::vector<int>& best_q = by_quality.grasps.front().contacts;
  const auto best_q_regions = regions_of(object, best_q, rat(1, 2), std::nullopt);
  bool larger_somewhere = false;
  for (SynthesisObjective o : {SynthesisObjective::icr_total, SynthesisObjective::icr_min}) {
    SCOPED_TRACE(to_string(o));
    const SynthesisResult r = synthesize(object, search_settings(o));
    ASSERT_EQ(r.grasps.size(), 1u);
    EXPECT_GE(r.candidates_ranked, 2u);
    const SynthesizedGrasp& w = r.grasps.front();
    const auto regions = regions_of(object, w.contacts, rat(1, 2), std::nullopt);
    EXPECT_EQ(w.region_sizes, sizes(regions));
    EXPECT_EQ(o == SynthesisObjective::icr_min ? w.region_min : w.region_total, value(regions, o));
    EXPECT_GE(value(regions, o), value(best_q_regions, o));
    larger_somewhere |= value(regions, o) > value(best_q_regions, o);
    // Certified force closure with its exact Q^2, and certified regions.
    const WrenchSet<Exact> ws = primitive_wrenches(object.contacts<Exact>(w.contacts), kHard4, object.torque_frame<Exact>());
    EXPECT_EQ(w.exact.status, ClosureStatus::interior);
    EXPECT_EQ(w.exact.quality_squared, oracle::oracle_quality_squared(ws.wrenches));
    check_certified(object, regions, rat(1, 4) * w.exact.quality_squared, 11);
  }
  EXPECT_TRUE(larger_somewhere) << "the objective never changed the start: the comparison is vacuous here";
}

TEST(RegionObjective, ReturnedGraspsAreRankedByTheirRegions) {
  const GraspObject& object = box();
  SynthesisSettings s = search_settings(SynthesisObjective::icr_total, 6);
  s.objective.alpha.reset();
  s.objective.qr = rat(1, 20);
  const SynthesisResult r = synthesize(object, s);
  ASSERT_GE(r.grasps.size(), 2u);
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    const SynthesizedGrasp& g = r.grasps[k];
    const bool reaches = g.exact.quality_squared >= rat(1, 400);
    const auto regions = reaches ? regions_of(object, g.contacts, std::nullopt, rat(1, 20))
                                 : std::vector<std::vector<int>>(4);
    EXPECT_EQ(g.region_total, value(regions, SynthesisObjective::icr_total)) << "grasp " << k;
    if (!reaches) EXPECT_NE(g.region_note.find("< Q_r"), std::string::npos) << g.region_note;
    if (k > 0) EXPECT_GE(r.grasps[k - 1].region_total, g.region_total) << "not ranked by total region size";
  }
}

TEST(RegionObjective, RefusesSettingsItCannotCertify) {
  SynthesisSettings s = search_settings(SynthesisObjective::icr_total);
  s.arithmetic = Arithmetic::floating;
  EXPECT_THROW(synthesize(box(), s), InputError);
  s = search_settings(SynthesisObjective::icr_min);
  s.objective.qr = rat(1, 10);  // alpha is set too
  EXPECT_THROW(synthesize(box(), s), InputError);
  s = search_settings(SynthesisObjective::icr_min);
  s.objective.candidates = 0;
  EXPECT_THROW(synthesize(box(), s), InputError);
  s = search_settings(SynthesisObjective::icr_total);
  s.objective.alpha = rat(3, 2);
  EXPECT_THROW(synthesize(box(), s), InputError);
  EXPECT_EQ(parse_synthesis_objective("icr-min"), SynthesisObjective::icr_min);
  EXPECT_THROW(parse_synthesis_objective("regions"), InputError);
}

}  // namespace
}  // namespace certgrasp
