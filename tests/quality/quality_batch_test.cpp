// Tests of include/certgrasp/quality/quality_batch.hpp: every row of a batch is what the single
// call (grasp_quality, wrench_set_quality) answers for that grasp alone, whatever the number of
// threads; bad rows are named before any hull is built.

#include "certgrasp/quality/quality_batch.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "certgrasp/errors.hpp"
#include "icr/icr_test_support.hpp"
#include "quality/outside_certificate.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using icr_test::ellipsoid;
using icr_test::rat;

/// `count` grasps of `n` distinct usable points drawn with a fixed seed, and the start grasp of
/// find_start_grasp (force closure) first.
std::vector<std::vector<int>> grasps_on(const GraspObject& object, const ContactModel& model, int count, int n) {
  std::vector<std::vector<int>> out{icr_test::find_start_grasp(object, model, n)};
  std::mt19937 rng(5);
  while (static_cast<int>(out.size()) < count) {
    std::vector<int> g;
    while (static_cast<int>(g.size()) < n) {
      const int p = test_support::pick(rng, 0, static_cast<int>(object.num_points()) - 1);
      if (object.usable(p) && std::find(g.begin(), g.end(), p) == g.end()) g.push_back(p);
    }
    out.push_back(g);
  }
  return out;
}

void expect_row_is(const QualityRow& row, const GraspQuality& q, Arithmetic mode, const std::string& where) {
  const QualitySide& side = q.inner ? *q.inner : *q.outer;
  ASSERT_TRUE(row.decided()) << where << ": " << row.error;
  EXPECT_EQ(row.status, side.status()) << where;
  EXPECT_EQ(row.certifies, q.certifies) << where;
  EXPECT_EQ(row.quality, side.quality()) << where;
  EXPECT_EQ(row.quality_lower, q.quality_lower) << where;
  EXPECT_EQ(row.quality_upper, q.quality_upper) << where;
  if (is_certified(mode)) {
    EXPECT_EQ(row.rank, side.exact.rank) << where;
    ASSERT_TRUE(row.quality_squared.has_value()) << where;
    EXPECT_EQ(*row.quality_squared, side.exact.quality_squared) << where;
  } else {
    EXPECT_EQ(row.rank, side.floating.rank) << where;
    EXPECT_FALSE(row.quality_squared.has_value()) << where;
  }
}

TEST(QualityBatch, RowsAreTheSingleGraspAnswersForAnyThreadCount) {
  const GraspObject& object = ellipsoid();
  const ContactModel model = ContactModel::hard(rat(1, 2), 8);
  const std::vector<std::vector<int>> grasps = grasps_on(object, model, 24, 4);
  int interior = 0;
  for (const Arithmetic mode : {Arithmetic::filtered, Arithmetic::floating}) {
    const GraspQualitySettings settings{model, QualityLinearisation::inner, {}, mode};
    for (const int threads : {1, 2}) {
      const std::vector<QualityRow> rows =
          grasp_quality_batch(object, grasps, settings, BatchSettings{.threads = threads, .exact_values = true});
      ASSERT_EQ(rows.size(), grasps.size());
      for (std::size_t i = 0; i < grasps.size(); ++i) {
        const GraspQuality q = grasp_quality(object, grasps[i], settings);
        expect_row_is(rows[i], q, mode, to_string(mode) + " threads " + std::to_string(threads) + " row " + std::to_string(i));
        interior += rows[i].status == ClosureStatus::interior;
      }
    }
  }
  EXPECT_GE(interior, 4) << "the start grasp at least is force closure in every run";
  // Without exact_values the rows keep no rational.
  const GraspQualitySettings filtered{model, QualityLinearisation::inner, {}, Arithmetic::filtered};
  for (const QualityRow& r : grasp_quality_batch(object, grasps, filtered)) EXPECT_FALSE(r.quality_squared);
}

TEST(QualityBatch, SandwichAndOuterRowsCarryWhatTheyProve) {
  const GraspObject& object = ellipsoid();
  const ContactModel model = ContactModel::hard(rat(1, 2), 6);
  const std::vector<std::vector<int>> grasps = grasps_on(object, model, 6, 4);
  for (const QualityLinearisation lin : {QualityLinearisation::outer, QualityLinearisation::sandwich}) {
    const GraspQualitySettings settings{model, lin, {}, Arithmetic::filtered};
    const std::vector<QualityRow> rows =
        grasp_quality_batch(object, grasps, settings, BatchSettings{.threads = 2, .exact_values = true});
    for (std::size_t i = 0; i < grasps.size(); ++i)
      expect_row_is(rows[i], grasp_quality(object, grasps[i], settings), Arithmetic::filtered,
                    to_string(lin) + " row " + std::to_string(i));
  }
}

TEST(QualityBatch, ABadRowIsNamedBeforeAnyHullIsBuilt) {
  const GraspObject& object = ellipsoid();
  const GraspQualitySettings settings{ContactModel::hard(rat(1, 2), 8), QualityLinearisation::inner, {},
                                      Arithmetic::filtered};
  const int n = static_cast<int>(object.num_points());
  const std::vector<std::vector<std::vector<int>>> bad = {
      {{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}, {12, 13, n, 14}},  // row 3: out of range
      {{0, 1, 2, 3}, {4, 5, 4, 7}},                                    // row 1: duplicate
  };
  const std::vector<std::string> named = {"row 3", "row 1"};
  for (std::size_t k = 0; k < bad.size(); ++k) {
    try {
      grasp_quality_batch(object, bad[k], settings);
      ADD_FAILURE() << "no error for case " << k;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "grasps");
      EXPECT_NE(std::string(e.what()).find(named[k]), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(grasp_quality_batch(object, {{0, 1, 2, 3}}, settings, BatchSettings{.threads = -1}), InputError);
  EXPECT_TRUE(grasp_quality_batch(object, {}, settings).empty());
}

TEST(QualityBatch, WrenchSetRowsAreTheSingleSetAnswers) {
  std::mt19937 rng(9);
  std::vector<WrenchSet<Exact>> sets;
  for (int k = 0; k < 8; ++k) {
    WrenchSet<Exact> w;
    for (const auto& p : test_support::random_odd_denominators(rng, 14 + k)) w.add(p, 0);
    sets.push_back(w);
  }
  // A degenerate set (all wrenches in the hyperplane w_5 = 0) and the cross-polytope (interior).
  WrenchSet<Exact> flat;
  for (auto p : test_support::random_odd_denominators(rng, 16)) {
    p[5] = 0;
    flat.add(p, 0);
  }
  sets.push_back(flat);
  WrenchSet<Exact> cross;
  for (const auto& p : test_support::cross_polytope()) cross.add(p, 0);
  sets.push_back(cross);
  for (const Arithmetic mode : {Arithmetic::filtered, Arithmetic::exact, Arithmetic::floating}) {
    const std::vector<QualityRow> rows =
        wrench_set_quality_batch(sets, mode, BatchSettings{.threads = 2, .exact_values = true});
    ASSERT_EQ(rows.size(), sets.size());
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const WrenchSetQuality q = wrench_set_quality(sets[i], mode);
      ASSERT_TRUE(rows[i].decided()) << rows[i].error;
      EXPECT_EQ(rows[i].status, q.status()) << to_string(mode) << " " << i;
      EXPECT_EQ(rows[i].quality, q.quality()) << to_string(mode) << " " << i;
      EXPECT_EQ(rows[i].certifies, q.certifies) << to_string(mode) << " " << i;
      if (is_certified(mode)) EXPECT_EQ(*rows[i].quality_squared, q.exact.quality_squared) << i;
    }
    EXPECT_EQ(rows[8].status, ClosureStatus::degenerate) << to_string(mode);
    EXPECT_EQ(rows[9].status, ClosureStatus::interior) << to_string(mode);
    if (is_certified(mode)) EXPECT_EQ(*rows[9].quality_squared, rat(1, 6));
  }
}

// internal::certify_outside (docs/design.md P3.3) on boxes around the cross-polytope shifted by
// 3 e_1 (every point has w_1 >= 2: outside, rank 6); without the points +-e_6 (rank 5: the
// status is degenerate, never outside); and with one more box that contains the origin but whose
// midpoint lies on the far side (the separation must hold on the whole box, not the midpoint).
TEST(OutsideCertificate, SeparationAndRankHoldOnEveryPointOfTheBoxes) {
  using Interval = CGAL::Interval_nt<false>;
  CGAL::Protect_FPU_rounding<true> upward;
  auto boxes_of = [](const test_support::Points& pts, double halfwidth) {
    std::vector<Wrench<Interval>> out;
    for (const auto& p : pts) {
      Wrench<Interval> w;
      for (int k = 0; k < 6; ++k) {
        const double x = to_double(p[k]) + (k == 0 ? 3.0 : 0.0);
        w[k] = Interval(x - halfwidth, x + halfwidth);
      }
      out.push_back(w);
    }
    return out;
  };
  const test_support::Points cross = test_support::cross_polytope();
  EXPECT_TRUE(internal::certify_outside(boxes_of(cross, 0)));
  EXPECT_TRUE(internal::certify_outside(boxes_of(cross, 1e-9)));
  const test_support::Points flat(cross.begin(), cross.begin() + 10);  // +-e_1 .. +-e_5
  EXPECT_FALSE(internal::certify_outside(boxes_of(flat, 0)));
  std::vector<Wrench<Interval>> with_origin = boxes_of(cross, 0);
  Wrench<Interval> near;
  for (int k = 0; k < 6; ++k) near[k] = Interval(0);
  near[0] = Interval(-1e-3, 3e-3);  // contains 0; midpoint 1e-3 on the positive side
  with_origin.push_back(near);
  EXPECT_FALSE(internal::certify_outside(with_origin));
  // Fewer than 7 boxes have rank < 6.
  EXPECT_FALSE(internal::certify_outside(std::vector<Wrench<Interval>>(with_origin.begin(), with_origin.begin() + 6)));
}

TEST(QualityBatch, ACancelledBatchThrows) {
  const GraspObject& object = ellipsoid();
  const GraspQualitySettings settings{ContactModel::hard(rat(1, 2), 8), QualityLinearisation::inner, {},
                                      Arithmetic::filtered};
  RunControl control;
  control.token = CancellationToken();
  control.token->request_stop();
  EXPECT_THROW(grasp_quality_batch(object, {{0, 1, 2, 3}, {4, 5, 6, 7}}, settings, {}, control), Cancelled);
}

}  // namespace
}  // namespace certgrasp
