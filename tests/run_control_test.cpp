// Tests of include/certgrasp/run_control.hpp: a token cancelled from another thread stops the hull
// engines, the quality, the ICR and the synthesis soon after the request (Cancelled); a stop
// requested from the progress callback stops each polled stage at its next step; the progress
// counts are monotone per stage and end with done == total; and a run under a RunControl that is
// never cancelled returns what the same run returns without one.

#include "certgrasp/run_control.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "icr/icr_test_support.hpp"
#include "support/hull_checks.hpp"

namespace certgrasp {
namespace {

using icr_test::box;
using icr_test::rat;
using Clock = std::chrono::steady_clock;

const std::vector<int> kBoxGrasp = {2140, 2212, 2408, 2646};

/// Every other point of the box: a grasp whose hull takes minutes (thousands of wrenches).
std::vector<int> huge_grasp() {
  std::vector<int> g;
  for (int p = 0; p < static_cast<int>(box().num_points()); p += 2) g.push_back(p);
  return g;
}

/// Runs `work(control)`, requests the stop from another thread after `delay`, and returns the
/// seconds from the request to the end of `work`, which must throw Cancelled.
double seconds_to_stop(const std::function<void(const RunControl&)>& work,
                       std::chrono::milliseconds delay = std::chrono::milliseconds(300)) {
  RunControl control;
  control.token = CancellationToken();
  Clock::time_point requested{};
  std::thread canceller([&] {
    std::this_thread::sleep_for(delay);
    requested = Clock::now();
    control.token->request_stop();
  });
  bool cancelled = false;
  try {
    work(control);
  } catch (const Cancelled&) {
    cancelled = true;
  }
  const Clock::time_point end = Clock::now();
  canceller.join();
  EXPECT_TRUE(cancelled) << "the computation ended without Cancelled";
  return std::chrono::duration<double>(end - requested).count();
}

// A generous bound: the measured latencies are far below (docs/robustness.md), this one only
// has to hold on a loaded machine.
constexpr double kStopBound = 5.0;

TEST(RunControl, TokenIsSharedByCopiesAndChecks) {
  RunControl control;
  EXPECT_NO_THROW(control.check());
  control.token = CancellationToken();
  const CancellationToken copy = *control.token;
  EXPECT_FALSE(copy.stop_requested());
  EXPECT_NO_THROW(control.check());
  copy.request_stop();
  EXPECT_TRUE(control.token->stop_requested());
  EXPECT_THROW(control.check(), Cancelled);
}

TEST(RunControl, CancelStopsFilteredQualityInQhull) {
  const GraspQualitySettings s{ContactModel::hard(rat(1, 2), 8)};
  const std::vector<int> grasp = huge_grasp();
  EXPECT_LT(seconds_to_stop([&](const RunControl& c) { grasp_quality(box(), grasp, s, c); }), kStopBound);
}

TEST(RunControl, CancelStopsFloatQuality) {
  GraspQualitySettings s{ContactModel::hard(rat(1, 2), 8)};
  s.arithmetic = Arithmetic::floating;
  const std::vector<int> grasp = huge_grasp();
  EXPECT_LT(seconds_to_stop([&](const RunControl& c) { grasp_quality(box(), grasp, s, c); }), kStopBound);
}

TEST(RunControl, CancelStopsExactHull) {
  const std::vector<int> grasp = huge_grasp();
  const WrenchSet<Exact> w =
      primitive_wrenches(box().contacts<Exact>(grasp), ContactModel::hard(rat(1, 2), 8), box().torque_frame<Exact>());
  EXPECT_LT(seconds_to_stop([&](const RunControl& c) { convex_hull<Exact>(w.wrenches, c); }), kStopBound);
}

TEST(RunControl, CancelStopsIcr) {
  // The interrupt test's run (tests/robustness/interrupt_test.cpp): minutes long.
  const IcrSettings s{.model = ContactModel::hard(rat(1, 2), 256), .contacts = kBoxGrasp, .alpha = rat(1, 2)};
  EXPECT_LT(seconds_to_stop([&](const RunControl& c) { independent_contact_regions<Exact>(box(), s, c); }),
            kStopBound);
}

TEST(RunControl, CancelStopsSynthesis) {
  SynthesisSettings s{.model = ContactModel::hard(rat(1, 2), 8), .fingers = 4};
  s.restarts = 100000;
  EXPECT_LT(seconds_to_stop([&](const RunControl& c) { synthesize(box(), s, {}, c); }), kStopBound);
}

/// The progress calls of one run, by stage, with `stop_at` (if not empty) requesting the stop
/// from within the first call of that stage.
struct Recorder {
  explicit Recorder(std::string stop_at = "") : stop_at(std::move(stop_at)) {
    control.token = CancellationToken();
    control.progress_interval = 0;
    control.progress = [this](std::string_view stage, std::size_t done, std::size_t total) {
      calls[std::string(stage)].push_back({done, total});
      if (stage == this->stop_at) control.token->request_stop();
    };
  }
  /// Per run of a stage (the calls up to one with done == total): `done` monotone and below a
  /// known total, the total constant, the run ending with done == total; every run ended.
  void expect_well_formed() const {
    for (const auto& [stage, list] : calls) {
      ASSERT_FALSE(list.empty());
      std::size_t begin = 0;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const auto [done, total] = list[i];
        if (i > begin) EXPECT_LE(list[i - 1].first, done) << stage;
        if (done == total) {
          if (i > begin && list[begin].second != 0) EXPECT_LE(total, list[begin].second) << stage;
          begin = i + 1;
        } else {
          EXPECT_EQ(total, list[begin].second) << stage;
          if (total != 0) EXPECT_LT(done, total) << stage;
        }
      }
      EXPECT_EQ(begin, list.size()) << stage << ": the last run of the stage did not end";
    }
  }
  std::string stop_at;
  RunControl control;
  std::map<std::string, std::vector<std::pair<std::size_t, std::size_t>>> calls;
};

TEST(RunControl, UncancelledQualityIsUnchangedAndReportsTheCertificate) {
  for (Arithmetic mode : {Arithmetic::filtered, Arithmetic::exact}) {
    GraspQualitySettings s{ContactModel::hard(rat(1, 2), 8)};
    s.arithmetic = mode;
    const GraspQuality plain = grasp_quality(box(), kBoxGrasp, s);
    Recorder rec;
    const GraspQuality watched = grasp_quality(box(), kBoxGrasp, s, rec.control);
    EXPECT_EQ(watched.inner->exact.quality_squared, plain.inner->exact.quality_squared);
    EXPECT_EQ(watched.inner->exact.num_facets, plain.inner->exact.num_facets);
    EXPECT_EQ(watched.filter.filtered, plain.filter.filtered);
    ASSERT_TRUE(rec.calls.count("certificate")) << to_string(mode);
    if (mode == Arithmetic::exact) EXPECT_TRUE(rec.calls.count("exact hull"));
    rec.expect_well_formed();
    // The certificate places every proposed simplex: its final count is its announced total.
    EXPECT_EQ(rec.calls["certificate"].back().first, rec.calls["certificate"].front().second);
  }
}

TEST(RunControl, UncancelledFloatHullIsUnchanged) {
  const WrenchSet<Float> w =
      primitive_wrenches(box().contacts<Float>(kBoxGrasp), ContactModel::hard(rat(1, 2), 8), box().torque_frame<Float>());
  const ConvexHull<Float> plain = convex_hull<Float>(w.wrenches);
  Recorder rec;
  test_support::expect_same_facets(convex_hull<Float>(w.wrenches, rec.control), plain);
}

TEST(RunControl, UncancelledIcrIsUnchangedAndReportsEveryRegion) {
  for (int threads : {1, 3}) {
    IcrSettings s{.model = ContactModel::hard(rat(1, 2), 8), .contacts = kBoxGrasp, .alpha = rat(1, 2)};
    s.uncertainty.kappa = 2;
    s.threads = threads;
    const IcrResult<Exact> plain = independent_contact_regions<Exact>(box(), s);
    Recorder rec;
    const IcrResult<Exact> watched = independent_contact_regions<Exact>(box(), s, rec.control);
    EXPECT_EQ(watched.nominal.regions, plain.nominal.regions);
    ASSERT_TRUE(watched.minimal && plain.minimal);
    EXPECT_EQ(watched.minimal->regions, plain.minimal->regions);
    rec.expect_well_formed();
    for (const std::string kind : {"nominal", "minimal"}) {
      const RegionSet<Exact>& rs = kind == "nominal" ? watched.nominal : *watched.minimal;
      ASSERT_TRUE(rs.zones || kind == "minimal");
      if (!rs.zones) continue;  // the start grasp fails under mu_min: nothing is grown
      for (std::size_t i = 0; i < kBoxGrasp.size(); ++i) {
        const std::string stage = kind + " region " + std::to_string(i + 1);
        ASSERT_TRUE(rec.calls.count(stage)) << stage;
        EXPECT_EQ(rec.calls[stage].back().first, rs.stats[i].points_tested) << stage;
      }
    }
  }
}

TEST(RunControl, UncancelledSynthesisIsUnchanged) {
  SynthesisSettings s{.model = ContactModel::hard(rat(1, 2), 4), .fingers = 3};
  s.restarts = 3;
  const SynthesisResult plain = synthesize(box(), s);
  Recorder rec;
  const SynthesisResult watched = synthesize(box(), s, {}, rec.control);
  ASSERT_EQ(watched.grasps.size(), plain.grasps.size());
  for (std::size_t k = 0; k < plain.grasps.size(); ++k) {
    EXPECT_EQ(watched.grasps[k].contacts, plain.grasps[k].contacts);
    EXPECT_EQ(watched.grasps[k].exact.quality_squared, plain.grasps[k].exact.quality_squared);
  }
  EXPECT_EQ(watched.evaluations, plain.evaluations);
  rec.expect_well_formed();
  ASSERT_TRUE(rec.calls.count("climbs"));
  EXPECT_EQ(rec.calls["climbs"].back().first, 3u);
}

TEST(RunControl, StopFromTheProgressCallbackEndsEachStage) {
  GraspQualitySettings exact{ContactModel::hard(rat(1, 2), 8)};
  exact.arithmetic = Arithmetic::exact;
  for (const std::string stage : {"exact hull", "certificate"}) {
    Recorder rec(stage);
    EXPECT_THROW(grasp_quality(box(), kBoxGrasp, exact, rec.control), Cancelled) << stage;
    EXPECT_EQ(rec.calls[stage].size(), 1u) << stage;  // the next step saw the request
  }
  const IcrSettings icr{.model = ContactModel::hard(rat(1, 2), 8), .contacts = kBoxGrasp, .alpha = rat(1, 2),
                        .threads = 1};
  Recorder rec("nominal region 2");
  EXPECT_THROW(independent_contact_regions<Exact>(box(), icr, rec.control), Cancelled);
  EXPECT_EQ(rec.calls["nominal region 2"].size(), 1u);
  EXPECT_FALSE(rec.calls.count("nominal region 3"));
  SynthesisSettings synth{.model = ContactModel::hard(rat(1, 2), 4), .fingers = 3};
  synth.restarts = 3;
  Recorder climbs("climbs");
  EXPECT_THROW(synthesize(box(), synth, {}, climbs.control), Cancelled);
}

}  // namespace
}  // namespace certgrasp
