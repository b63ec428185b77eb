// Tests of the certified minimal model under normal-direction uncertainty (contact/uncertainty.hpp:
// normal_cone_force_scale, minimal_model; docs/design.md section 7, proof P7), with ACTUALLY TILTED
// normals: for exactly unit rational nominal normals N, rational unit normals n' within theta of N
// are built in the worst directions (towards and away from each primitive's tangential part, at
// the cone's rim) and at random; every minimal primitive must lie in the true friction cone of n'
// (friction mu / kappa) with f.n' <= 1, checked in exact rationals here. The same checks on the
// unscaled model show that the scale is needed (they fail without it), and the rim tilts show the
// scale is close to the smallest sufficient one.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/contact/uncertainty.hpp"
#include "certgrasp/errors.hpp"
#include "icr/icr_test_support.hpp"

namespace certgrasp {
namespace {

using icr_test::rat;

/// The exactly unit rational vector of stereographic coordinates (u, v): (2u, 2v, u^2+v^2-1) / (u^2+v^2+1).
Vec3<Exact> unit_from_stereo(const Exact& u, const Exact& v) {
  const Exact d = u * u + v * v + 1;
  return {2 * u / d, 2 * v / d, (u * u + v * v - 1) / d};
}

/// A unit rational vector near the double unit vector x (x[2] != 1).
Vec3<Exact> rational_unit_near(const std::array<double, 3>& x) {
  const double den = 1 - x[2];
  return unit_from_stereo(exact_from_double(x[0] / den), exact_from_double(x[1] / den));
}

Exact dot3(const Vec3<Exact>& a, const Vec3<Exact>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// True friction cone of unit n' with friction mu, truncated at f.n' <= 1, decided exactly here.
bool in_true_truncated_cone(const Vec3<Exact>& f, const Vec3<Exact>& n, const Exact& mu) {
  const Exact fn = dot3(f, n);
  if (sgn(fn) < 0 || fn > 1) return false;
  return dot3(f, f) - fn * fn <= mu * mu * fn * fn;
}

struct TiltReport {
  int normals = 0;      ///< tilted normals checked (inside the cone, proven)
  bool all_inside = true;
  Exact max_height = 0;  ///< largest f.n' seen
};

/// Checks the primitives `forces` about the unit nominal N against tilted normals within theta.
TiltReport check_tilts(const std::vector<Vec3<Exact>>& forces, const Vec3<Exact>& N, double theta_degrees,
                       const Exact& mu_true, std::mt19937& rng) {
  TiltReport r;
  const double theta = theta_degrees * M_PI / 180;
  // n' is within theta of N when n'.N >= cos(theta); the bound used is above cos(theta).
  const Exact cos_bound = exact_from_double(std::cos(theta)) + rat(1, 1000000000000L);
  const std::array<double, 3> n{to_double(N[0]), to_double(N[1]), to_double(N[2])};
  auto tilted = [&](const std::array<double, 3>& e, double phi) {
    // cos(phi) N + sin(phi) e for a unit e orthogonal to N.
    std::array<double, 3> x;
    for (int i = 0; i < 3; ++i) x[i] = std::cos(phi) * n[i] + std::sin(phi) * e[i];
    return x;
  };
  auto try_normal = [&](const std::array<double, 3>& x) {
    if (x[2] > 1 - 1e-6) return;
    const Vec3<Exact> np = rational_unit_near(x);
    if (dot3(np, N) < cos_bound) return;  // not proven inside the cone: not used
    ++r.normals;
    for (const auto& f : forces) {
      if (!in_true_truncated_cone(f, np, mu_true)) r.all_inside = false;
      const Exact h = dot3(f, np);
      if (h > r.max_height) r.max_height = h;
    }
  };
  std::normal_distribution<double> g(0, 1);
  for (const auto& f : forces) {
    // Tangential direction of f in double, and the rim tilts towards and away from it.
    std::array<double, 3> t;
    const double fn = to_double(dot3(f, N));
    for (int i = 0; i < 3; ++i) t[i] = to_double(f[i]) - fn * n[i];
    const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (tl == 0) continue;
    for (auto& x : t) x /= tl;
    for (double side : {1.0, -1.0})
      for (double frac : {1 - 1e-9, 1 - 1e-6, 0.5})
        try_normal(tilted({side * t[0], side * t[1], side * t[2]}, frac * theta));
    // n' along f itself (when f lies within theta of N): f.n' = |f|, the worst case for beta <= theta.
    const double alpha = std::atan2(tl, fn);
    if (alpha < theta) try_normal(tilted(t, alpha * (1 - 1e-9)));
  }
  for (int k = 0; k < 40; ++k) {
    // Random directions in the cone.
    std::array<double, 3> e{g(rng), g(rng), g(rng)};
    const double d = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
    for (int i = 0; i < 3; ++i) e[i] -= d * n[i];
    const double el = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    for (auto& x : e) x /= el;
    try_normal(tilted(e, std::uniform_real_distribution<double>(0, 1)(rng) * theta));
  }
  return r;
}

std::vector<Vec3<Exact>> forces_of(const Vec3<Exact>& N, const ContactModel& m) {
  return contact_primitives<Exact>(N, m).forces;
}

TEST(NormalUncertainty, MinimalPrimitivesLieInEveryTiltedTrueCone) {
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> coord(-9, 9);
  int checked = 0, unscaled_escapes = 0;
  for (const Exact& mu : {rat(1, 2), rat(3, 10), Exact(1)}) {
    for (int theta : {3, 10, 20}) {
      for (const Exact& kappa : {Exact(1), rat(3, 2)}) {
        Uncertainty u;
        u.kappa = kappa;
        u.theta_degrees = theta;
        const ContactModel nominal = ContactModel::hard(mu, 8);
        const std::optional<ContactModel> m = minimal_model(nominal, u);
        if (!m) continue;  // no friction left: nothing to check
        EXPECT_LT(m->force_scale(), 1);
        for (int trial = 0; trial < 6; ++trial) {
          const Vec3<Exact> N = unit_from_stereo(rat(coord(rng), 7), rat(coord(rng), 5));
          const TiltReport scaled = check_tilts(forces_of(N, *m), N, theta, mu / kappa, rng);
          ASSERT_GT(scaled.normals, 20);
          EXPECT_TRUE(scaled.all_inside) << "mu " << to_string(mu) << " theta " << theta;
          // The rim tilt towards a primitive nearly reaches f.n' = 1: the scale is tight.
          EXPECT_GT(to_double(scaled.max_height), 1 - 1e-6) << "mu " << to_string(mu) << " theta " << theta;
          ++checked;
          // Without the scale some tilted normal sees f.n' > 1: the check above can fail.
          const TiltReport plain = check_tilts(forces_of(N, nominal.with_mu(m->mu())), N, theta, mu / kappa, rng);
          unscaled_escapes += !plain.all_inside;
        }
      }
    }
  }
  EXPECT_GT(checked, 60);
  EXPECT_EQ(unscaled_escapes, checked);
}

// The case of the review: mu = 1/2, theta = 10 degrees; the worst f.n' of the unscaled model is
// cos(beta - theta) / cos(beta) = 1.0365..., so s must be at most 1 / 1.0365.
TEST(NormalUncertainty, ScaleOfTheReviewCase) {
  Uncertainty u;
  u.theta_degrees = 10;
  const Exact mu_min = *certified_mu_min(rat(1, 2), u);
  const Exact s = normal_cone_force_scale(mu_min, u.theta_degrees);
  const long double beta = std::atan(static_cast<long double>(to_double(mu_min)));
  const long double theta = 10.0L * 3.14159265358979323846264338327950288L / 180;
  const long double bound = std::cos(beta) / std::cos(beta - theta);
  EXPECT_LE(static_cast<long double>(to_double(s)), bound);
  EXPECT_GT(static_cast<long double>(to_double(s)), bound - 1e-15L);
  EXPECT_NEAR(1 / to_double(s), 1.0365, 5e-5);
  // beta <= theta: the bound is cos(beta) = 1 / sqrt(1 + mu_min^2).
  const Exact small = rat(1, 100);
  const Exact s2 = normal_cone_force_scale(small, 10);
  EXPECT_LE(s2 * s2 * (1 + small * small), 1);
  EXPECT_GT(to_double(s2), 1 / std::sqrt(1 + 1e-4) - 1e-15);
  EXPECT_EQ(normal_cone_force_scale(rat(1, 2), 0), 1);
  EXPECT_THROW(normal_cone_force_scale(0, 5), InputError);
}

TEST(NormalUncertainty, SoftFingersKeepOnlyTheForcePrimitivesUnderTheta) {
  Uncertainty u;
  u.theta_degrees = 5;
  for (const ContactModel& soft : {ContactModel::sfl(rat(1, 2), rat(1, 10), 6),
                                   ContactModel::sfe(rat(1, 2), rat(1, 10), 6, 3)}) {
    const std::optional<ContactModel> m = minimal_model(soft, u);
    ASSERT_TRUE(m.has_value());
    EXPECT_TRUE(m->torsion_dropped());
    EXPECT_EQ(m->type(), ContactType::hard);
    EXPECT_EQ(m->primitives_per_contact(), 6);
    const ContactPrimitives<Exact> p = contact_primitives<Exact>(Vec3<Exact>{1, 2, 3}, *m);
    for (const Exact& t : p.torsion) EXPECT_EQ(t, 0);
  }
  // Friction uncertainty alone keeps the torsion primitives (the normal is known).
  Uncertainty k;
  k.kappa = 2;
  const std::optional<ContactModel> m = minimal_model(ContactModel::sfl(rat(1, 2), rat(1, 10), 6), k);
  EXPECT_FALSE(m->torsion_dropped());
  EXPECT_EQ(m->primitives_per_contact(), 8);
  EXPECT_EQ(m->force_scale(), 1);
  EXPECT_EQ(m->mu(), rat(1, 4));
  // Outer models have no certified minimal model.
  EXPECT_THROW(minimal_model(ContactModel::hard(rat(1, 2), 6, Linearisation::outer), u), InputError);
  EXPECT_THROW(ContactModel::hard(rat(1, 2), 6).with_force_scale(rat(3, 2)), InputError);
}

// ICR under normal uncertainty: the minimal regions are grown with the minimal model (scaled,
// certified), and every sampled grasp from them has quality >= Q_r with those primitives, which by
// the test above lie in the true set of every admissible normal.
TEST(NormalUncertainty, MinimalRegionsUseTheScaledModelAndHoldQr) {
  const GraspObject& box = icr_test::box();
  IcrSettings s{.model = ContactModel::hard(rat(1, 2), 6), .contacts = {2140, 2212, 2408, 2646}, .alpha = rat(1, 2)};
  s.uncertainty.theta_degrees = 4;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box, s);
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->certified);
  EXPECT_LT(r.minimal->force_scale, 1);
  const std::optional<ContactModel> m = minimal_model(s.model, s.uncertainty);
  EXPECT_EQ(r.minimal->force_scale, m->force_scale());
  std::mt19937 rng(7);
  const auto grasps = icr_test::draw_grasps(box, r.minimal->regions, 12, rng);
  ASSERT_GE(grasps.size(), 6u);
  for (const auto& g : grasps) {
    const ClosureResult<Exact> c = icr_test::exact_closure(box, *m, g);
    ASSERT_TRUE(c.force_closure());
    EXPECT_GE(c.quality_squared, r.qr_squared);
  }
  // SFE under theta: certified with the force primitives only, and said so.
  IcrSettings soft = s;
  soft.model = ContactModel::sfe(rat(1, 2), rat(1, 10), 6, 2);
  const IcrResult<Exact> rs = independent_contact_regions<Exact>(box, soft);
  ASSERT_TRUE(rs.minimal.has_value());
  EXPECT_TRUE(rs.minimal->torsion_dropped);
  EXPECT_TRUE(rs.minimal->certified);
}

}  // namespace
}  // namespace certgrasp
