// Tests of include/certgrasp/quality/grasp_quality.hpp: what a result certifies about the true
// grasp (docs/design.md section 6), and the sandwich Q_inner <= Q_true <= Q_outer checked across
// linearisations of different fineness (a lower bound from m edges can never exceed an upper bound
// from m' edges, whatever m and m'), on real grasps of the project's meshes.

#include "certgrasp/quality/grasp_quality.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "certgrasp/errors.hpp"
#include "icr/icr_test_support.hpp"

namespace certgrasp {
namespace {

using icr_test::box;
using icr_test::ellipsoid;
using icr_test::rat;

TEST(Certifies, OnlyInnerInteriorAndOuterNonInteriorProveAnything) {
  const ClosureStatus all[] = {ClosureStatus::interior, ClosureStatus::boundary, ClosureStatus::outside,
                               ClosureStatus::degenerate};
  for (Arithmetic mode : {Arithmetic::exact, Arithmetic::filtered}) {
    for (ClosureStatus s : all) {
      const bool interior = s == ClosureStatus::interior;
      EXPECT_EQ(certifies(s, Linearisation::inner, mode), interior ? Certifies::force_closure : Certifies::nothing);
      EXPECT_EQ(certifies(s, Linearisation::outer, mode),
                interior ? Certifies::nothing : Certifies::not_force_closure);
      EXPECT_EQ(certifies_wrench_set(s, mode), interior ? Certifies::force_closure : Certifies::not_force_closure);
    }
  }
  for (ClosureStatus s : all) {
    EXPECT_EQ(certifies(s, Linearisation::inner, Arithmetic::floating), Certifies::nothing);
    EXPECT_EQ(certifies(s, Linearisation::outer, Arithmetic::floating), Certifies::nothing);
    EXPECT_EQ(certifies_wrench_set(s, Arithmetic::floating), Certifies::nothing);
  }
  EXPECT_EQ(to_string(Certifies::not_force_closure), "not_force_closure");
  EXPECT_EQ(parse_quality_linearisation("sandwich"), QualityLinearisation::sandwich);
  EXPECT_THROW(parse_quality_linearisation("middle"), InputError);
}

GraspQuality quality(const GraspObject& object, const std::vector<int>& contacts, const ContactModel& model,
                     QualityLinearisation lin, Arithmetic mode = Arithmetic::filtered) {
  GraspQualitySettings s{.model = model, .linearisation = lin, .arithmetic = mode};
  return grasp_quality(object, contacts, s);
}

// The grasp of the review: outer with 4 edges holds the origin inside, outer with 32 edges does
// not, so the true grasp is not force closure. An outer interior must never claim force closure.
TEST(GraspQuality, OuterInteriorIsNotForceClosure) {
  const std::vector<int> grasp{59, 1151, 1022};
  const GraspQuality coarse = quality(box(), grasp, ContactModel::hard(rat(1, 5), 4), QualityLinearisation::outer);
  EXPECT_EQ(coarse.outer->exact.status, ClosureStatus::interior);
  EXPECT_EQ(coarse.certifies, Certifies::nothing);
  const GraspQuality fine = quality(box(), grasp, ContactModel::hard(rat(1, 5), 32), QualityLinearisation::sandwich);
  EXPECT_NE(fine.outer->exact.status, ClosureStatus::interior);
  EXPECT_EQ(fine.certifies, Certifies::not_force_closure);
  EXPECT_EQ(fine.quality_upper, 0.0);
  EXPECT_EQ(*fine.quality_lower_squared, 0);
  // The inner hull of any fineness must then miss the origin too.
  for (int m : {4, 12, 24}) {
    const GraspQuality in = quality(box(), grasp, ContactModel::hard(rat(1, 5), m), QualityLinearisation::inner);
    EXPECT_FALSE(in.inner->exact.force_closure()) << "m = " << m;
    EXPECT_EQ(in.certifies, Certifies::nothing);
  }
}

struct Case {
  const GraspObject* object;
  std::vector<int> contacts;
  ContactModel model;
};

std::vector<Case> sandwich_cases() {
  std::vector<Case> cases;
  const ContactModel hard = ContactModel::hard(rat(1, 2), 4);
  const ContactModel sfl = ContactModel::sfl(rat(3, 10), rat(1, 10), 4);
  const ContactModel sfe = ContactModel::sfe(rat(3, 10), rat(1, 10), 4, 2);
  for (const ContactModel& m : {hard, sfl, sfe}) {
    cases.push_back({&box(), {2140, 2212, 2408, 2646}, m});
    const std::vector<int> e = icr_test::find_start_grasp(ellipsoid(), m, 3);
    if (!e.empty()) cases.push_back({&ellipsoid(), e, m});
  }
  return cases;
}

ContactModel refined(const ContactModel& m, int n) {
  switch (m.type()) {
    case ContactType::hard: return ContactModel::hard(m.mu(), n);
    case ContactType::sfl: return ContactModel::sfl(m.mu(), m.mu_torsion(), n);
    case ContactType::sfe: return ContactModel::sfe(m.mu(), m.mu_torsion(), n, n <= 4 ? 1 : 2);
    case ContactType::frictionless: return m;
  }
  return m;
}

// Every lower bound below every upper bound, across fineness: a model whose outer hull were too
// small (or whose inner primitives left the true set) would break some pair.
TEST(GraspQuality, SandwichLowerBoundsNeverExceedUpperBounds) {
  const std::vector<Case> cases = sandwich_cases();
  ASSERT_GE(cases.size(), 5u);
  int decided = 0;
  for (const Case& c : cases) {
    std::vector<Exact> lowers, uppers;
    for (int n : {3, 4, 8, 12}) {
      const GraspQuality g = quality(*c.object, c.contacts, refined(c.model, n), QualityLinearisation::sandwich);
      ASSERT_TRUE(g.quality_lower_squared && g.quality_upper_squared);
      EXPECT_LE(*g.quality_lower_squared, *g.quality_upper_squared);
      EXPECT_LE(g.quality_lower, g.quality_upper);
      // The bracket's ends are the two hulls' qualities.
      EXPECT_EQ(*g.quality_lower_squared, g.inner->exact.quality_squared);
      EXPECT_EQ(*g.quality_upper_squared, g.outer->exact.quality_squared);
      const bool fc = g.inner->exact.force_closure(), nfc = !g.outer->exact.force_closure();
      EXPECT_EQ(g.certifies, fc    ? Certifies::force_closure
                             : nfc ? Certifies::not_force_closure
                                   : Certifies::nothing);
      decided += g.certifies != Certifies::nothing;
      lowers.push_back(*g.quality_lower_squared);
      uppers.push_back(*g.quality_upper_squared);
    }
    for (const Exact& lo : lowers)
      for (const Exact& up : uppers) EXPECT_LE(lo, up) << to_string(c.model.type());
  }
  EXPECT_GT(decided, 0);
}

TEST(GraspQuality, ExactFilteredAndFloatAgreeAndFloatCertifiesNothing) {
  const ContactModel m = ContactModel::hard(rat(1, 2), 8);
  const std::vector<int> grasp{2140, 2212, 2408, 2646};
  const GraspQuality e = quality(box(), grasp, m, QualityLinearisation::sandwich, Arithmetic::exact);
  const GraspQuality f = quality(box(), grasp, m, QualityLinearisation::sandwich, Arithmetic::filtered);
  const GraspQuality d = quality(box(), grasp, m, QualityLinearisation::sandwich, Arithmetic::floating);
  EXPECT_EQ(*e.quality_lower_squared, *f.quality_lower_squared);
  EXPECT_EQ(*e.quality_upper_squared, *f.quality_upper_squared);
  EXPECT_EQ(e.certifies, Certifies::force_closure);
  EXPECT_EQ(f.certifies, Certifies::force_closure);
  EXPECT_EQ(d.certifies, Certifies::nothing);
  EXPECT_FALSE(d.quality_lower_squared.has_value());
  EXPECT_NEAR(d.quality_lower, e.quality_lower, 1e-9);
  EXPECT_NEAR(d.quality_upper, e.quality_upper, 1e-9);
}

TEST(GraspQuality, UncertaintyOnlyWithTheInnerLinearisation) {
  GraspQualitySettings s{.model = ContactModel::hard(rat(1, 2), 8),
                         .linearisation = QualityLinearisation::sandwich,
                         .arithmetic = Arithmetic::filtered};
  s.uncertainty.theta_degrees = 5;
  EXPECT_THROW(grasp_quality(box(), {2140, 2212, 2408, 2646}, s), InputError);
  s.linearisation = QualityLinearisation::inner;
  s.uncertainty.dp = rat(1, 100);
  EXPECT_THROW(grasp_quality(box(), {2140, 2212, 2408, 2646}, s), InputError);
  s.uncertainty.dp = 0;
  s.uncertainty.theta_degrees = 30;  // atan(1/2) = 26.6 degrees: no friction left
  EXPECT_THROW(grasp_quality(box(), {2140, 2212, 2408, 2646}, s), GeometryError);
}

// Under normal uncertainty the certified quality uses the minimal model, whose primitives are
// those of the nominal model with mu_min, scaled by s: Q scales by s exactly when the torque
// part is linear in f (hard fingers), so Q^2(theta) = s^2 Q^2(mu_min model without scale).
TEST(GraspQuality, NormalUncertaintyScalesTheMinimalModel) {
  const ContactModel m = ContactModel::hard(rat(1, 2), 8);
  const std::vector<int> grasp{2140, 2212, 2408, 2646};
  GraspQualitySettings s{.model = m, .linearisation = QualityLinearisation::inner, .arithmetic = Arithmetic::filtered};
  s.uncertainty.theta_degrees = 10;
  const GraspQuality g = grasp_quality(box(), grasp, s);
  const ContactModel& used = g.inner->model;
  ASSERT_EQ(g.certifies, Certifies::force_closure);
  EXPECT_LT(used.force_scale(), 1);
  EXPECT_EQ(used.mu(), *certified_mu_min(m.mu(), s.uncertainty));
  const GraspQuality plain =
      quality(box(), grasp, ContactModel::hard(used.mu(), 8), QualityLinearisation::inner, Arithmetic::exact);
  EXPECT_EQ(g.inner->exact.quality_squared,
            used.force_scale() * used.force_scale() * plain.inner->exact.quality_squared);
}

// contact_quality: the grasp given as points and normals (the object's exact contacts and frame)
// answers what grasp_quality answers for the indices, in every mode and linearisation; float
// mode rounds the exact contacts itself (the object keeps its own rounded points), so there the
// status agrees and Q to 1e-12.
TEST(ContactQuality, PointsAndNormalsAnswerWhatTheIndicesAnswer) {
  const GraspObject& object = ellipsoid();
  const ContactModel model = ContactModel::hard(rat(1, 2), 6);
  const std::vector<int> grasp = icr_test::find_start_grasp(object, model, 4);
  ASSERT_FALSE(grasp.empty());
  const std::vector<Contact<Exact>> contacts = object.contacts<Exact>(grasp);
  for (const QualityLinearisation lin :
       {QualityLinearisation::inner, QualityLinearisation::outer, QualityLinearisation::sandwich}) {
    for (const Arithmetic mode : {Arithmetic::filtered, Arithmetic::exact, Arithmetic::floating}) {
      const GraspQualitySettings settings{model, lin, {}, mode};
      const GraspQuality a = grasp_quality(object, grasp, settings);
      const GraspQuality b = contact_quality(contacts, object.torque_frame<Exact>(), settings);
      const std::string where = to_string(lin) + " " + to_string(mode);
      EXPECT_EQ(b.certifies, a.certifies) << where;
      const QualitySide& sa = a.inner ? *a.inner : *a.outer;
      const QualitySide& sb = b.inner ? *b.inner : *b.outer;
      EXPECT_EQ(sb.status(), sa.status()) << where;
      if (is_certified(mode)) {
        EXPECT_EQ(sb.exact.quality_squared, sa.exact.quality_squared) << where;
        EXPECT_EQ(b.quality_upper_squared, a.quality_upper_squared) << where;
      } else {
        EXPECT_NEAR(sb.quality(), sa.quality(), 1e-12 * sa.quality()) << where;
      }
    }
  }
  const GraspQualitySettings settings{model, QualityLinearisation::inner, {}, Arithmetic::filtered};
  EXPECT_THROW(contact_quality({}, object.torque_frame<Exact>(), settings), InputError);
  std::vector<Contact<Exact>> zero = contacts;
  zero[2].normal = {0, 0, 0};
  try {
    contact_quality(zero, object.torque_frame<Exact>(), settings);
    ADD_FAILURE() << "a zero normal was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "normals");
    EXPECT_NE(std::string(e.what()).find("contact 2"), std::string::npos) << e.what();
  }
  TorqueFrame<Exact> bad = object.torque_frame<Exact>();
  bad.rho = 0;
  EXPECT_THROW(contact_quality(contacts, bad, settings), InputError);
}

}  // namespace
}  // namespace certgrasp
