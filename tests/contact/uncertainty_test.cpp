// Tests of include/certgrasp/contact/uncertainty.hpp: the certified rational bounds of tan, mu_min and
// mu_max. References: long double (<cmath>) and a 600-bit evaluation written here with GMP's mpf
// (pi by Machin's formula, atan and sin/cos by their series), whose error (~1e-170) is far below
// the gaps being checked; exact identities (tan 45 = 1, tan^2 60 = 3, 3 tan^2 30 = 1) need no
// reference at all.

#include "certgrasp/contact/uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp {
namespace {

constexpr int kBits = 600;

Exact rat(long p, long q = 1) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

mpf_class F(const Exact& x) {
  mpf_class r(0, kBits);
  r = x;
  return r;
}

/// atan(x) for |x| <= 1/4 by its series (terms fall by x^2 <= 1/16 each: 160 terms suffice).
mpf_class atan_small(const mpf_class& x) {
  mpf_class sum(x, kBits), term(x, kBits), x2(0, kBits), t(0, kBits);
  x2 = x * x;
  for (int k = 1; k < 260; ++k) {
    term = -term * x2;
    t = term / (2 * k + 1);
    sum += t;
  }
  return sum;
}
/// atan(x) for 0 <= x <= 1: two halvings atan(x) = 2 atan(x / (1 + sqrt(1 + x^2))).
mpf_class atan_mp(const mpf_class& x0) {
  mpf_class x(x0, kBits), s(0, kBits);
  for (int h = 0; h < 2; ++h) {
    s = 1 + x * x;
    mpf_sqrt(s.get_mpf_t(), s.get_mpf_t());
    x = x / (1 + s);
  }
  mpf_class r(0, kBits);
  r = 4 * atan_small(x);
  return r;
}
const mpf_class& pi_mp() {
  static const mpf_class pi = [] {
    mpf_class a(0, kBits), b(0, kBits), r(0, kBits);
    a = 1;
    a /= 5;
    b = 1;
    b /= 239;
    r = 16 * atan_small(a) - 4 * atan_small(b);
    return r;
  }();
  return pi;
}
/// sin and cos for |x| < 2 by their series (300 terms).
mpf_class sin_mp(const mpf_class& x) {
  mpf_class sum(x, kBits), term(x, kBits), x2(0, kBits);
  x2 = x * x;
  for (int k = 1; k < 300; ++k) {
    term = -term * x2 / ((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}
mpf_class cos_mp(const mpf_class& x) {
  mpf_class sum(1, kBits), term(1, kBits), x2(0, kBits);
  x2 = x * x;
  for (int k = 1; k < 300; ++k) {
    term = -term * x2 / ((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}
mpf_class tan_mp(const mpf_class& x) {
  mpf_class r(0, kBits);
  r = sin_mp(x) / cos_mp(x);
  return r;
}
mpf_class radians(const Exact& degrees) {
  mpf_class r(0, kBits);
  r = F(degrees) * pi_mp() / 180;
  return r;
}
/// tan(atan(m) + d degrees), all in 600 bits (atan(m) for 0 <= m <= 1).
mpf_class tan_shift(const Exact& m, const Exact& d) {
  mpf_class a(0, kBits);
  a = atan_mp(F(m)) + radians(d);
  return tan_mp(a);
}

TEST(IcrUncertainty, ReferenceSelfCheck) {
  // The 600-bit reference itself: pi, tan 45, atan 1 = pi / 4, tan(pi/6)^2 = 1/3.
  mpf_class pi_ref("3.14159265358979323846264338327950288419716939937510582097494459230781640628620899", kBits);
  mpf_class d(0, kBits);
  d = abs(pi_mp() - pi_ref);
  EXPECT_LT(d, mpf_class("1e-78", kBits));
  d = abs(tan_mp(radians(45)) - 1);
  EXPECT_LT(d, mpf_class("1e-150", kBits));
  d = abs(4 * atan_mp(F(Exact(1))) - pi_mp());
  EXPECT_LT(d, mpf_class("1e-150", kBits));
  mpf_class t(0, kBits);
  t = tan_mp(radians(30));
  d = abs(3 * t * t - 1);
  EXPECT_LT(d, mpf_class("1e-150", kBits));
}

TEST(IcrUncertainty, PaperExampleMuMin) {
  // mu = 0.3, theta = 3 deg: tan(atan 0.3 - 3 deg) = 0.243759748..., the paper prints 0.2438.
  Uncertainty u;
  u.theta_degrees = 3;
  const std::optional<Exact> m = certified_mu_min(parse_rational("0.3"), u);
  ASSERT_TRUE(m.has_value());
  const long double ld = std::tan(std::atan(0.3L) - 3.0L * 3.141592653589793238462643383279502884L / 180.0L);
  const long double got = static_cast<long double>(to_double(*m));
  EXPECT_EQ(Exact(to_double(*m)), *m) << "mu_min is rounded to a double";
  EXPECT_LE(got, ld) << "mu_min must not exceed the real value";
  EXPECT_LE((ld - got) / ld, 1e-15L) << "and be within 1e-15 of it";
  // The 600-bit reference: exact comparison of the rational with it.
  const mpf_class ref = tan_shift(parse_rational("0.3"), Exact(-3));
  EXPECT_LE(F(*m), ref);
  mpf_class rel(0, kBits);
  rel = (ref - F(*m)) / ref;
  EXPECT_LT(rel, mpf_class("1e-15", kBits));
  EXPECT_EQ(std::lround(to_double(*m) * 1e4), 2438) << "0.2438 to 4 digits";
  EXPECT_NEAR(to_double(*m), 0.243759748586, 1e-12);
}

TEST(IcrUncertainty, KappaOnlyIsExact) {
  Uncertainty u;
  u.kappa = 2;
  EXPECT_EQ(certified_mu_min(rat(1, 2), u), std::optional<Exact>(rat(1, 4)));
  u.kappa = rat(3, 2);
  EXPECT_EQ(certified_mu_min(rat(3, 10), u), std::optional<Exact>(rat(1, 5)));
  u.kappa = 3;  // 1/6 is not a double: no rounding without theta
  EXPECT_EQ(certified_mu_min(rat(1, 2), u), std::optional<Exact>(rat(1, 6)));
  u.kappa = 1;
  EXPECT_EQ(certified_mu_min(rat(7, 10), u), std::optional<Exact>(rat(7, 10)));
  EXPECT_EQ(mu_max_upper(rat(7, 10), u), std::optional<Exact>(rat(7, 10))) << "no theta: mu_max = mu";
  u.kappa = 1000;
  EXPECT_EQ(certified_mu_min(rat(1, 2), u), std::optional<Exact>(rat(1, 2000)));
}

TEST(IcrUncertainty, KappaAndThetaCombined) {
  // mu_min = tan(atan(mu / kappa) - theta): mu = 1/2, kappa = 11/10, theta = 2 deg.
  Uncertainty u;
  u.kappa = rat(11, 10);
  u.theta_degrees = 2;
  const std::optional<Exact> m = certified_mu_min(rat(1, 2), u);
  ASSERT_TRUE(m.has_value());
  const mpf_class ref = tan_shift(rat(5, 11), Exact(-2));
  EXPECT_LE(F(*m), ref);
  mpf_class rel(0, kBits);
  rel = (ref - F(*m)) / ref;
  EXPECT_LT(rel, mpf_class("1e-15", kBits));
  // Fractional degrees and a larger mu.
  u.kappa = rat(5, 4);
  u.theta_degrees = rat(5, 2);
  const std::optional<Exact> m2 = certified_mu_min(Exact(1), u);
  ASSERT_TRUE(m2.has_value());
  const mpf_class ref2 = tan_shift(rat(4, 5), rat(-5, 2));
  EXPECT_LE(F(*m2), ref2);
  rel = (ref2 - F(*m2)) / ref2;
  EXPECT_LT(rel, mpf_class("1e-15", kBits));
}

TEST(IcrUncertainty, MuMaxIsAnUpperBound) {
  for (const auto& [mu, theta] : std::vector<std::pair<Exact, Exact>>{{rat(3, 10), Exact(3)}, {rat(1, 2), Exact(2)},
                                                                     {Exact(1), Exact(30)}, {rat(1, 2), rat(1, 10)}}) {
    Uncertainty u;
    u.theta_degrees = theta;
    const std::optional<Exact> m = mu_max_upper(mu, u);
    ASSERT_TRUE(m.has_value()) << to_string(mu) << " " << to_string(theta);
    const mpf_class ref = tan_shift(mu, theta);
    EXPECT_GE(F(*m), ref) << to_string(mu) << " " << to_string(theta);
    mpf_class rel(0, kBits);
    rel = (F(*m) - ref) / ref;
    EXPECT_LT(rel, mpf_class("1e-15", kBits));
  }
}

TEST(IcrUncertainty, TanBoundsBracketTanTightly) {
  const std::vector<Exact> angles{rat(1, 1000), rat(1, 2), Exact(1),  Exact(3),  Exact(10), Exact(30),
                                  Exact(45),    Exact(60), Exact(80), Exact(89), rat(179, 2)};
  const Exact tiny = rat(1, 100000) * rat(1, 100000) * rat(1, 100000) * rat(1, 100000);  // 1e-20
  for (const Exact& a : angles) {
    SCOPED_TRACE("theta = " + to_string(a));
    const Exact lo = tan_degrees_lower(a), hi = tan_degrees_upper(a);
    ASSERT_GT(sgn(lo), 0);
    EXPECT_LT(lo, hi);
    EXPECT_LT(hi - lo, tiny * lo) << "the bounds are within 1e-20 of each other (relative)";
    const mpf_class t = tan_mp(radians(a));
    EXPECT_LE(F(lo), t);
    EXPECT_GE(F(hi), t);
    // And against long double, where its own error (~1e-19 relative) allows.
    const long double ld = std::tan(to_double(a) * 3.141592653589793238462643383279502884L / 180.0L);
    EXPECT_NEAR(static_cast<double>(ld), to_double(lo), 1e-15 * static_cast<double>(ld));
  }
  // Exact identities, no reference needed.
  EXPECT_LE(tan_degrees_lower(45), Exact(1));
  EXPECT_GE(tan_degrees_upper(45), Exact(1));
  const Exact l60 = tan_degrees_lower(60), u60 = tan_degrees_upper(60);
  EXPECT_LE(l60 * l60, Exact(3));
  EXPECT_GE(u60 * u60, Exact(3));
  const Exact l30 = tan_degrees_lower(30), u30 = tan_degrees_upper(30);
  EXPECT_LE(3 * l30 * l30, Exact(1));
  EXPECT_GE(3 * u30 * u30, Exact(1));
  EXPECT_EQ(tan_degrees_lower(0), Exact(0));
  EXPECT_EQ(tan_degrees_upper(0), Exact(0));
  EXPECT_THROW(tan_degrees_upper(-1), InputError);
  EXPECT_THROW(tan_degrees_lower(90), InputError);
  EXPECT_THROW(tan_degrees_upper(100), InputError);
}

TEST(IcrUncertainty, NoFrictionLeftGivesNullopt) {
  Uncertainty u;
  // atan(1) = 45 deg exactly: theta = 45 leaves nothing, 44 leaves tan 1 deg.
  u.theta_degrees = 45;
  EXPECT_FALSE(certified_mu_min(Exact(1), u).has_value());
  u.theta_degrees = 46;
  EXPECT_FALSE(certified_mu_min(Exact(1), u).has_value());
  u.theta_degrees = 89;
  EXPECT_FALSE(certified_mu_min(Exact(1), u).has_value());
  u.theta_degrees = 44;
  const auto m = certified_mu_min(Exact(1), u);
  ASSERT_TRUE(m.has_value());
  EXPECT_GT(sgn(*m), 0);
  EXPECT_LE(F(*m), tan_mp(radians(1)));
  // With kappa: atan(1/4) = 14.036 deg.
  u.kappa = 2;
  u.theta_degrees = 14;
  EXPECT_TRUE(certified_mu_min(rat(1, 2), u).has_value());
  u.theta_degrees = rat(141, 10);
  EXPECT_FALSE(certified_mu_min(rat(1, 2), u).has_value());
  // mu_max: atan(mu) + theta >= 90 deg gives nullopt.
  Uncertainty v;
  v.theta_degrees = 45;
  EXPECT_FALSE(mu_max_upper(Exact(1), v).has_value());
  v.theta_degrees = 44;
  const auto M = mu_max_upper(Exact(1), v);
  ASSERT_TRUE(M.has_value());
  EXPECT_GE(F(*M), tan_mp(radians(89)));
}

TEST(IcrUncertainty, ValidateRejectsOutOfRange) {
  Uncertainty u;
  EXPECT_NO_THROW(u.validate());
  EXPECT_FALSE(u.any());
  EXPECT_FALSE(u.friction_changes());
  auto field_of = [](const Uncertainty& x) -> std::string {
    try {
      x.validate();
    } catch (const InputError& e) {
      return e.field();
    }
    return "";
  };
  Uncertainty k;
  k.kappa = rat(1, 2);
  EXPECT_EQ(field_of(k), "kappa");
  k.kappa = rat(99, 100);
  EXPECT_EQ(field_of(k), "kappa");
  k.kappa = 1;
  EXPECT_EQ(field_of(k), "");
  Uncertainty t;
  t.theta_degrees = -1;
  EXPECT_EQ(field_of(t), "normal-uncertainty");
  t.theta_degrees = rat(-1, 1000000);
  EXPECT_EQ(field_of(t), "normal-uncertainty");
  t.theta_degrees = 90;
  EXPECT_EQ(field_of(t), "normal-uncertainty");
  t.theta_degrees = rat(179, 2);
  EXPECT_EQ(field_of(t), "");
  EXPECT_TRUE(t.any());
  EXPECT_TRUE(t.friction_changes());
  Uncertainty d;
  d.dp = -1;
  EXPECT_EQ(field_of(d), "position-uncertainty");
  d.dp = rat(1, 100);
  EXPECT_EQ(field_of(d), "");
  EXPECT_TRUE(d.any());
  EXPECT_FALSE(d.friction_changes());
  Uncertainty kk;
  kk.kappa = rat(11, 10);
  EXPECT_TRUE(kk.any());
  EXPECT_TRUE(kk.friction_changes());
}

}  // namespace
}  // namespace certgrasp
