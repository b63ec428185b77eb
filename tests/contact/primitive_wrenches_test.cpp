// Tests of include/certgrasp/contact/primitive_wrenches.hpp: the certified generator of
// docs/design.md sections 1-2, checked against computations written here from the contract.
//
// Inner: for random exact normals (axis-aligned, generic, non-dyadic, scaled by 1e-200 and
// 1e200), every primitive wrench of primitive_wrenches() is decoded back into (f, t) with the
// contract's formula w = (f, ((p - c) x f + t N) / rho): the residual rho * torque - (p - c) x f
// must be exactly parallel to N (so the torsion is a rational multiple of the exact normal), and
// the decoded primitive must lie in the ideal set, decided both by the library's
// primitive_inside_ideal_set and by an independent squared test written below.
//
// Outer: the containment "CH(outer primitives + origin) contains the ideal set truncated at
// f.n <= 1" is decided exactly. Sound approach, no sampling needed: take ONE contact at p = c
// and rho = 1, so each wrench is (f, t N); the map (f, t) -> (f, t N) is linear and injective,
// so work in the local coordinates y = (f1, f2, f3, t) (hard finger: (f1, f2, f3)). To use the
// 6D exact hull, pad with +-e_k for the unused coordinates k and include the origin: the slice
// {x_k = 0} of that 6D hull is exactly conv(primitives + origin) (a point (y, 0) of the hull has
// equal weights on +e_k and -e_k, so y is a sub-convex combination of the primitives, i.e. a
// convex combination with the origin). Hence the slice is {y : a'.y <= b} over the 6D facets,
// and the ideal set S is inside iff support_S(a') <= b for every facet. With A = a_f.N,
// X = |a_f|^2 |N|^2 - A^2 (|N| times the tangential part of a_f, squared), the support
// functions of S multiplied by |N| are
//   hard: A + mu sqrt(X)
//   SFL:  max(A + mu sqrt(X), A + mu_l |a_t|)        (double cone, eq. 4)
//   SFE:  A + sqrt(mu^2 X + mu_e^2 a_t^2)             (ellipsoid, eq. 5)
// to be compared with b |N| = b sqrt(s): decided exactly by squaring (leq_with_roots below).
// The brute-force oracle confirms the padded hull on the small cases. In addition, as the brief
// asks, sampled ideal boundary points pulled inside by a relative 1e-9 are tested against the
// facets exactly; a control shows that the inner primitives do miss such points.

#include "certgrasp/contact/primitive_wrenches.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "oracle/brute_force_hull.hpp"

namespace certgrasp {
namespace {

using std::numbers::pi;
using V = Vec3<Exact>;

Exact rat(long p, long q) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

Exact pow10(int e) {
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
  return e >= 0 ? Exact(p) : Exact(Exact(1) / Exact(p));
}

/// A label for traces.
std::string str(const V& v) { return "(" + to_string(v[0]) + ", " + to_string(v[1]) + ", " + to_string(v[2]) + ")"; }

/// The test normals: axis-aligned (several lengths and signs), generic doubles, non-dyadic
/// rationals, and generic ones scaled by 1e-200 and 1e200 (fixed seed).
std::vector<V> test_normals() {
  std::vector<V> out;
  for (int i = 0; i < 3; ++i)
    for (const Exact& len : {Exact(1), Exact(-1), Exact(4), rat(-1, 3)}) {
      V n{0, 0, 0};
      n[i] = len;
      out.push_back(n);
    }
  out.push_back({rat(1, 3), rat(-2, 7), rat(5, 11)});
  out.push_back({1, 1, 1});
  out.push_back({rat(3, 5), rat(4, 5), 0});
  std::mt19937_64 rng(271828);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 8; ++k) out.push_back({Exact(u(rng)), Exact(u(rng)), Exact(u(rng))});
  const V g{Exact(u(rng)), Exact(u(rng)), Exact(u(rng))};
  out.push_back(pow10(-200) * g);
  out.push_back(pow10(200) * g);
  out.push_back(pow10(-200) * V{Exact(0), Exact(1), Exact(0)});
  out.push_back(pow10(200) * V{rat(1, 3), rat(-2, 7), rat(5, 11)});
  return out;
}

std::vector<ContactModel> models(Linearisation lin) {
  return {ContactModel::hard(rat(1, 2), 3, lin),        ContactModel::hard(rat(3, 10), 8, lin),
          ContactModel::hard(Exact(2), 5, lin),         ContactModel::sfl(rat(1, 2), rat(1, 10), 4, lin),
          ContactModel::sfl(rat(3, 10), rat(7, 3), 7, lin), ContactModel::sfe(rat(1, 2), rat(1, 10), 4, 2, lin),
          ContactModel::sfe(rat(3, 10), rat(2, 1), 3, 1, lin), ContactModel::sfe(rat(4, 5), rat(1, 3), 6, 3, lin)};
}

std::string describe(const ContactModel& m) {
  return to_string(m.type()) + "/" + to_string(m.linearisation()) + " mu=" + to_string(m.mu()) +
         " mu_t=" + to_string(m.mu_torsion()) + " m/J=" + std::to_string(m.edges()) +
         " K=" + std::to_string(m.latitudes());
}

/// sqrt(a) + sqrt(b) <= sqrt(c), a, b, c >= 0, decided exactly.
bool sum_of_roots_leq(const Exact& a, const Exact& b, const Exact& c) {
  const Exact d = c - a - b;  // need 2 sqrt(ab) <= d
  return sgn(d) >= 0 && 4 * a * b <= d * d;
}

/// Independent exact membership of a primitive (force f, torsion vector t N) in the ideal set
/// about the exact normal N, with f.n_hat <= 1 (inner) or without that cap (cap = false).
/// In terms of squares: fn2 = f_n^2, ft2 = |f_t|^2, tau2 = tau_n^2.
bool independent_inside(const V& N, const V& f, const Exact& t, const ContactModel& model, bool cap) {
  const Exact s = squared_norm(N);
  const Exact fN = dot(f, N);
  if (sgn(fN) <= 0) return false;
  const Exact fn2 = fN * fN / s;
  if (cap && fn2 > 1) return false;
  const Exact ft2 = squared_norm(f) - fn2;
  const Exact tau2 = t * t * s;
  const Exact mu2 = model.mu() * model.mu();
  const Exact mt2 = model.mu_torsion() * model.mu_torsion();
  switch (model.type()) {
    case ContactType::hard: return sgn(t) == 0 && ft2 <= mu2 * fn2;
    case ContactType::sfl: return sum_of_roots_leq(ft2 / mu2, tau2 / mt2, fn2);  // |f_t|/mu + |tau|/mu_l <= f_n
    case ContactType::sfe: return ft2 / mu2 + tau2 / mt2 <= fn2;
    case ContactType::frictionless: return sgn(t) == 0 && sgn(ft2) == 0;  // f = f_n n_hat
  }
  return false;
}

struct Decoded {
  V f;
  Exact t;  ///< torsion vector = t N
};

/// Decodes one wrench with the contract's formula; fails the test when the residual torque is
/// not parallel to N.
Decoded decode(const Wrench<Exact>& w, const V& p, const V& N, const TorqueFrame<Exact>& frame) {
  Decoded d;
  d.f = {w[0], w[1], w[2]};
  const V torque{w[3], w[4], w[5]};
  const V residual = frame.rho * torque - cross(p - frame.center, d.f);
  const V par = cross(residual, N);
  EXPECT_TRUE(sgn(par[0]) == 0 && sgn(par[1]) == 0 && sgn(par[2]) == 0)
      << "torsion not along the exact normal: residual " << str(residual);
  d.t = dot(residual, N) / squared_norm(N);
  return d;
}

/// f.n_hat as a double, computed from exact squares: sqrt(to_double((f.N)^2 / |N|^2)).
double normal_component(const V& f, const V& N) {
  const Exact fN = dot(f, N);
  return std::sqrt(to_double(fN * fN / squared_norm(N)));
}

V random_point(std::mt19937_64& rng) {
  auto r = [&] { return rat(static_cast<long>(rng() % 2001) - 1000, static_cast<long>(rng() % 97) + 1); };
  return {r(), r(), r()};
}

// ------------------------------------------------------------------ inner

TEST(PrimitiveWrenchesInner, EveryPrimitiveCertifiedAndTorqueFollowsContract) {
  std::mt19937_64 rng(161803);
  int checked = 0;
  for (const auto& model : models(Linearisation::inner)) {
    for (const V& N : test_normals()) {
      SCOPED_TRACE(describe(model) + " N=" + str(N));
      const V p = random_point(rng);
      TorqueFrame<Exact> frame{random_point(rng), rat(static_cast<long>(rng() % 50) + 1, static_cast<long>(rng() % 7) + 1)};
      GeneratorReport report;
      const WrenchSet<Exact> w = primitive_wrenches<Exact>({Contact<Exact>{p, N}}, model, frame, &report);
      ASSERT_EQ(static_cast<int>(w.size()), model.primitives_per_contact());
      ASSERT_EQ(w.num_contacts, 1);
      for (int c : w.contact_of) ASSERT_EQ(c, 0);
      for (std::size_t j = 0; j < w.size(); ++j) {
        const Decoded d = decode(w.wrenches[j], p, N, frame);
        ASSERT_GT(dot(d.f, N), 0);
        ASSERT_LE(dot(d.f, N) * dot(d.f, N), squared_norm(N)) << "f.n_hat > 1";  // inner cap
        ASSERT_TRUE(primitive_inside_ideal_set(N, d.f, d.t, model)) << "primitive " << j;
        ASSERT_TRUE(independent_inside(N, d.f, d.t, model, true)) << "primitive " << j;
        if (model.type() == ContactType::hard) ASSERT_EQ(d.t, 0);
        // Normalisation f.n_hat = 1 up to the certified shrink (about 1e-16).
        ASSERT_NEAR(normal_component(d.f, N), 1.0, 1e-15);
        ++checked;
      }
      // The effective mu is the shrunk one: <= mu and within 1e-15 relative.
      ASSERT_EQ(report.mu_scale.size(), 1u);
      EXPECT_LE(report.mu_effective, model.mu());
      EXPECT_GE(to_double(report.mu_effective / model.mu()), 1 - 1e-15);
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(PrimitiveWrenchesInner, PrimitivesSitOnTheIdealBoundary) {
  // Up to the certified shrink, each primitive is the eq. 1 / 6 / 7 point: cone edges have
  // |f_t| = mu f_n, SFL torsion wrenches have f_t = 0 and |tau| = mu_l, SFE points satisfy the
  // ellipsoid with equality; and the cone edges are 2 pi / m apart.
  for (const auto& model : models(Linearisation::inner)) {
    for (const V& N : test_normals()) {
      SCOPED_TRACE(describe(model) + " N=" + str(N));
      const ContactPrimitives<Exact> prims = contact_primitives<Exact>(N, model);
      const Exact s = squared_norm(N);
      const double mu = to_double(model.mu()), mt = to_double(model.mu_torsion());
      std::vector<V> tangents;
      for (std::size_t j = 0; j < prims.forces.size(); ++j) {
        const V& f = prims.forces[j];
        const Exact fN = dot(f, N);
        const V ft = f - Exact(fN / s) * N;
        const double ft_len = std::sqrt(to_double(squared_norm(ft)));
        const double tau = std::sqrt(to_double(prims.torsion[j] * prims.torsion[j] * s));
        const auto& sp = model.sphere_points()[j];
        if (model.type() == ContactType::sfe) {
          ASSERT_NEAR(ft_len * ft_len / (mu * mu) + tau * tau / (mt * mt), 1.0, 1e-14);
        } else if (sp[2] == 0) {
          ASSERT_NEAR(ft_len, mu, 1e-14 * mu);
          ASSERT_EQ(prims.torsion[j], 0);
          tangents.push_back(ft);
        } else {
          ASSERT_EQ(squared_norm(ft), 0);
          ASSERT_NEAR(tau, mt, 1e-14 * mt);
        }
      }
      for (std::size_t j = 0; j + 1 < tangents.size(); ++j) {
        const double c = to_double(dot(tangents[j], tangents[j + 1])) /
                         std::sqrt(to_double(squared_norm(tangents[j]) * squared_norm(tangents[j + 1])));
        ASSERT_NEAR(c, std::cos(2 * pi / tangents.size()), 1e-13);
      }
    }
  }
}

TEST(PrimitiveWrenchesInner, IdealSetPredicateRejectsOutsidePoints) {
  // The library predicate against hand-made points (n = e_3 scaled by 2).
  const V N{0, 0, 2};
  const auto hard = ContactModel::hard(rat(1, 2), 8);
  EXPECT_TRUE(primitive_inside_ideal_set(N, {rat(1, 2), 0, 1}, 0, hard));          // on the cone
  EXPECT_FALSE(primitive_inside_ideal_set(N, {rat(501, 1000), 0, 1}, 0, hard));    // just outside
  EXPECT_FALSE(primitive_inside_ideal_set(N, {0, 0, rat(1001, 1000)}, 0, hard));   // f.n_hat > 1
  EXPECT_FALSE(primitive_inside_ideal_set(N, {0, 0, -1}, 0, hard));                // pulling
  EXPECT_FALSE(primitive_inside_ideal_set(N, {0, 0, 1}, rat(1, 100), hard));       // hard: no torsion
  EXPECT_FALSE(primitive_inside_ideal_set({0, 0, 0}, {0, 0, 1}, 0, hard));         // zero normal
  const auto sfl = ContactModel::sfl(rat(1, 2), rat(1, 10), 8);
  // |f_t|/mu + |tau|/mu_l <= f_n: tau = t |N| = 2 t. f_t = 1/4 uses half, tau = 1/20 the rest.
  EXPECT_TRUE(primitive_inside_ideal_set(N, {rat(1, 4), 0, 1}, rat(1, 40), sfl));
  EXPECT_FALSE(primitive_inside_ideal_set(N, {rat(1, 4), 0, 1}, rat(1, 39), sfl));
  EXPECT_TRUE(primitive_inside_ideal_set(N, {0, 0, 1}, rat(-1, 20), sfl));
  EXPECT_FALSE(primitive_inside_ideal_set(N, {0, 0, 1}, rat(-1, 19), sfl));
  const auto sfe = ContactModel::sfe(rat(1, 2), rat(1, 10), 4, 2);
  // (f_t/mu)^2 + (tau/mu_e)^2 <= f_n^2 with f_t = 3/10 (0.36), tau = 2t = 8/100 (0.64).
  EXPECT_TRUE(primitive_inside_ideal_set(N, {rat(3, 10), 0, 1}, rat(4, 100), sfe));
  EXPECT_FALSE(primitive_inside_ideal_set(N, {rat(3, 10), 0, 1}, rat(41, 1000), sfe));
  // And the independent check agrees on all of them.
  EXPECT_TRUE(independent_inside(N, {rat(1, 4), 0, 1}, rat(1, 40), sfl, true));
  EXPECT_FALSE(independent_inside(N, {rat(1, 4), 0, 1}, rat(1, 39), sfl, true));
  EXPECT_FALSE(independent_inside(N, {rat(3, 10), 0, 1}, rat(41, 1000), sfe, true));
}

// Frictionless (docs/design.md section 2.3): the one primitive is the force along the exact
// normal, of length h <= 1 (inner) or h >= 1 (outer), with torque (p - c) x f / rho and no
// torsion; so CH({0, f}) holds the ideal segment {t n_hat : 0 <= t <= 1} for outer, and lies in
// it for inner.
TEST(PrimitiveWrenches, FrictionlessPrimitiveIsTheNormalForce) {
  std::mt19937_64 rng(271828);
  for (Linearisation lin : {Linearisation::inner, Linearisation::outer}) {
    const ContactModel model = ContactModel::frictionless(lin);
    for (const V& N : test_normals()) {
      SCOPED_TRACE(to_string(lin) + " N=" + str(N));
      const V p = random_point(rng);
      TorqueFrame<Exact> frame{random_point(rng), rat(static_cast<long>(rng() % 50) + 1, 3)};
      GeneratorReport report;
      const WrenchSet<Exact> w = primitive_wrenches<Exact>({Contact<Exact>{p, N}}, model, frame, &report);
      ASSERT_EQ(w.size(), 1u);
      const Decoded d = decode(w.wrenches[0], p, N, frame);
      EXPECT_EQ(d.t, 0);
      const V par = cross(d.f, N);
      EXPECT_TRUE(sgn(par[0]) == 0 && sgn(par[1]) == 0 && sgn(par[2]) == 0) << "force not along the normal";
      const Exact fN = dot(d.f, N);
      ASSERT_GT(fN, 0);
      if (lin == Linearisation::inner) {
        EXPECT_LE(fN * fN, squared_norm(N)) << "f.n_hat > 1";
        EXPECT_TRUE(primitive_inside_ideal_set(N, d.f, d.t, model));
        EXPECT_TRUE(independent_inside(N, d.f, d.t, model, true));
      } else {
        EXPECT_GE(fN * fN, squared_norm(N)) << "f.n_hat < 1: the outer segment misses the unit force";
      }
      EXPECT_NEAR(normal_component(d.f, N), 1.0, 1e-15);
      EXPECT_EQ(report.mu_effective, 0);
    }
  }
  // The predicate refuses any tangential force or torsion.
  const V N{0, 0, 2};
  const ContactModel fl = ContactModel::frictionless();
  EXPECT_TRUE(primitive_inside_ideal_set(N, {0, 0, 1}, 0, fl));
  EXPECT_FALSE(primitive_inside_ideal_set(N, {rat(1, 1000000), 0, 1}, 0, fl));
  EXPECT_FALSE(primitive_inside_ideal_set(N, {0, 0, 1}, rat(1, 1000000), fl));
  EXPECT_FALSE(primitive_inside_ideal_set(N, {0, 0, rat(1000001, 1000000)}, 0, fl));
}

TEST(PrimitiveWrenches, SeveralContactsAreGroupedInOrder) {
  const auto model = ContactModel::sfl(rat(1, 2), rat(1, 10), 5);
  const std::vector<Contact<Exact>> contacts = {
      {{1, 0, 0}, {-1, 0, 0}}, {{-1, rat(1, 3), 0}, {1, 0, 0}}, {{0, 1, rat(1, 7)}, {0, -3, 1}}};
  const TorqueFrame<Exact> frame{{rat(1, 10), 0, 0}, rat(3, 2)};
  const WrenchSet<Exact> w = primitive_wrenches(contacts, model, frame);
  ASSERT_EQ(w.size(), 3u * 7u);
  EXPECT_EQ(w.num_contacts, 3);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const int c = w.contact_of[k];
    ASSERT_EQ(c, static_cast<int>(k / 7));
    const Decoded d = decode(w.wrenches[k], contacts[c].point, contacts[c].normal, frame);
    EXPECT_TRUE(independent_inside(contacts[c].normal, d.f, d.t, model, true));
  }
  // Identical to concatenating contact_primitives + append_contact_wrenches per contact.
  WrenchSet<Exact> manual;
  for (int c = 0; c < 3; ++c)
    append_contact_wrenches(contacts[c], contact_primitives<Exact>(contacts[c].normal, model), frame, c, manual);
  EXPECT_EQ(manual.wrenches, w.wrenches);
  EXPECT_EQ(manual.contact_of, w.contact_of);
}

TEST(PrimitiveWrenches, FloatPathMatchesExactClosely) {
  std::mt19937_64 rng(5);
  for (const auto& model : models(Linearisation::inner)) {
    for (int k = 0; k < 5; ++k) {
      const V p = random_point(rng), N = random_point(rng), c = random_point(rng);
      const WrenchSet<Exact> we = primitive_wrenches<Exact>({{p, N}}, model, {c, Exact(2)});
      const WrenchSet<Float> wf = primitive_wrenches<Float>({{vec3_from_exact<double>(p), vec3_from_exact<double>(N)}},
                                                            model, {vec3_from_exact<double>(c), 2.0});
      ASSERT_EQ(we.size(), wf.size());
      for (std::size_t j = 0; j < we.size(); ++j)
        for (int i = 0; i < 6; ++i) {
          const double e = to_double(we.wrenches[j][i]);
          ASSERT_NEAR(wf.wrenches[j][i], e, 1e-12 * (1 + std::fabs(e))) << describe(model);
        }
    }
  }
}

TEST(PrimitiveWrenches, Errors) {
  const auto model = ContactModel::hard(rat(1, 2), 4);
  EXPECT_THROW(contact_primitives<Exact>({0, 0, 0}, model), GeometryError);
  EXPECT_THROW(contact_primitives<Float>({0.0, 0.0, 0.0}, model), GeometryError);
  EXPECT_THROW(primitive_wrenches<Exact>({{{0, 0, 0}, {0, 0, 0}}}, model, {}), GeometryError);
  EXPECT_THROW(primitive_wrenches<Exact>({{{0, 0, 0}, {0, 0, 1}}}, model, {{0, 0, 0}, Exact(0)}), InputError);
  EXPECT_THROW(primitive_wrenches<Exact>({{{0, 0, 0}, {0, 0, 1}}}, model, {{0, 0, 0}, Exact(-1)}), InputError);
  EXPECT_THROW(primitive_wrenches<Float>({{{0, 0, 0}, {0, 0, 1}}}, model, {{0, 0, 0}, 0.0}), InputError);
}

// ------------------------------------------------------------------ outer

/// A facet y . a' <= b of the padded hull, restricted to the local coordinates.
struct LocalFacet {
  std::array<Exact, 4> a;  ///< (a_f1, a_f2, a_f3, a_t); a_t = 0 for hard fingers
  Exact b;
};

/// A + sqrt(Y) <= B sqrt(s), with Y >= 0, s > 0, decided exactly.
bool leq_with_roots(const Exact& A, const Exact& Y, const Exact& B, const Exact& s) {
  if (sgn(B) < 0) return false;
  if (sgn(A) <= 0 && Y <= A * A) return true;  // left side <= 0 <= right side
  // left side > 0: compare squares, A^2 + Y + 2 A sqrt(Y) <= B^2 s.
  const Exact D = B * B * s - A * A - Y;  // need 2 A sqrt(Y) <= D
  if (sgn(A) >= 0) return sgn(D) >= 0 && 4 * A * A * Y <= D * D;
  return sgn(D) >= 0 || 4 * A * A * Y >= D * D;
}

/// Exact: the model's ideal set (truncated at f.n <= 1) lies in {y : a.y <= b}.
bool ideal_set_inside(const LocalFacet& F, const V& N, const ContactModel& model) {
  const V af{F.a[0], F.a[1], F.a[2]};
  const Exact s = squared_norm(N);
  const Exact A = dot(af, N);
  const Exact X = squared_norm(af) * s - A * A;
  const Exact mu2 = model.mu() * model.mu();
  const Exact& at = F.a[3];
  const Exact& mt = model.mu_torsion();
  switch (model.type()) {
    case ContactType::hard: return leq_with_roots(A, mu2 * X, F.b, s);
    case ContactType::sfl: return leq_with_roots(A, mu2 * X, F.b, s) && leq_with_roots(A, at * at * mt * mt, F.b, s);
    case ContactType::sfe: return leq_with_roots(A, mu2 * X + mt * mt * at * at, F.b, s);
    case ContactType::frictionless: return leq_with_roots(A, Exact(0), F.b, s);  // max(0, a_f.n_hat) <= b
  }
  return false;
}

/// The local points (f, t) of one contact at p = c, rho = 1, read back from the WrenchSet.
std::vector<std::array<Exact, 4>> local_points(const V& N, const ContactModel& model) {
  const V origin{0, 0, 0};
  const TorqueFrame<Exact> frame{origin, Exact(1)};
  const WrenchSet<Exact> w = primitive_wrenches<Exact>({{origin, N}}, model, frame);
  std::vector<std::array<Exact, 4>> out;
  for (const auto& x : w.wrenches) {
    const Decoded d = decode(x, origin, N, frame);
    out.push_back({d.f[0], d.f[1], d.f[2], d.t});
  }
  return out;
}

/// The 6D points: origin, local points embedded, and +-e_k for the unused coordinates.
std::vector<Wrench<Exact>> padded(const std::vector<std::array<Exact, 4>>& pts, int dim) {
  auto zero = [] {
    Wrench<Exact> z;
    for (auto& x : z) x = 0;
    return z;
  };
  std::vector<Wrench<Exact>> w{zero()};
  for (const auto& p : pts) {
    Wrench<Exact> x = zero();
    for (int i = 0; i < dim; ++i) x[i] = p[i];
    w.push_back(x);
  }
  for (int k = dim; k < 6; ++k)
    for (int sgn_k : {1, -1}) {
      Wrench<Exact> x = zero();
      x[k] = sgn_k;
      w.push_back(x);
    }
  return w;
}

std::vector<LocalFacet> local_facets_library(const std::vector<Wrench<Exact>>& w) {
  const ConvexHull<Exact> hull = convex_hull<Exact>(w);
  EXPECT_EQ(hull.affine_rank, 6);
  std::vector<LocalFacet> out;
  for (const auto& f : hull.facets) out.push_back({{f.normal[0], f.normal[1], f.normal[2], f.normal[3]}, f.offset});
  return out;
}

std::vector<LocalFacet> local_facets_oracle(const std::vector<Wrench<Exact>>& w) {
  const oracle::Hull hull = oracle::brute_force_hull(w);
  EXPECT_EQ(hull.affine_rank, 6);
  std::vector<LocalFacet> out;
  for (const auto& f : hull.facets) out.push_back({{f.normal[0], f.normal[1], f.normal[2], f.normal[3]}, f.offset});
  return out;
}

int local_dim(const ContactModel& m) { return m.type() == ContactType::hard ? 3 : 4; }

/// Sampled ideal boundary points at f.n_hat = 1 in doubles, pulled inside by a relative 1e-9
/// (tangential/torsional part and normal part), as exact local points (f, t).
std::vector<std::array<Exact, 4>> sampled_ideal_points(const V& N, const ContactModel& model, int samples) {
  const double scale = std::max({std::fabs(to_double(N[0])), std::fabs(to_double(N[1])), std::fabs(to_double(N[2]))});
  // n_hat in double from N / scale (exact division first, so no overflow for huge N).
  const V Ns = Exact(Exact(1) / Exact(scale)) * N;
  double n[3] = {to_double(Ns[0]), to_double(Ns[1]), to_double(Ns[2])};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& x : n) x /= len;
  const double Nlen = scale * len;  // |N|
  // An orthonormal tangent basis in double.
  double a[3] = {0, 0, 0};
  int ax = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(n[i]) < std::fabs(n[ax])) ax = i;
  a[ax] = 1;
  double t1[3] = {n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]};
  double l1 = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
  for (double& x : t1) x /= l1;
  double t2[3] = {n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]};
  const double in = 1 - 1e-9;
  const double mu = to_double(model.mu()), mt = to_double(model.mu_torsion());
  std::vector<std::array<Exact, 4>> out;
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < samples; ++k) {
    const double th = 2 * pi * (k + u(rng)) / samples;  // stratified angles
    double ft = mu, tau = 0;                            // tangential magnitude, torsion tau_n
    if (model.type() == ContactType::sfl) {
      const double lam = u(rng);  // |f_t|/mu + |tau|/mu_l = 1
      ft = (1 - lam) * mu;
      tau = (k % 2 ? 1 : -1) * lam * mt;
      if (k % 7 == 0) ft = 0, tau = (k % 2 ? mt : -mt);  // the torsion apexes
    } else if (model.type() == ContactType::sfe) {
      const double psi = pi * (u(rng) - 0.5);  // latitude on the ellipsoid
      ft = mu * std::cos(psi);
      tau = mt * std::sin(psi);
    }
    std::array<Exact, 4> y;
    for (int i = 0; i < 3; ++i) {
      const double fi = in * (n[i] + in * ft * (std::cos(th) * t1[i] + std::sin(th) * t2[i]));
      y[i] = exact_from_double(fi);
    }
    y[3] = exact_from_double(in * in * tau / Nlen);  // torsion vector t N has magnitude |t| |N|
    out.push_back(y);
  }
  return out;
}

bool inside_facets(const std::array<Exact, 4>& y, const std::vector<LocalFacet>& facets, int dim) {
  for (const auto& F : facets) {
    Exact v = 0;
    for (int i = 0; i < dim; ++i) v += F.a[i] * y[i];
    if (v > F.b) return false;
  }
  return true;
}

std::vector<V> outer_normals() {
  std::vector<V> all = test_normals();
  // every third one keeps the run short while covering each kind (axis, generic, scaled)
  std::vector<V> out;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (i % 3 == 0 || i + 4 >= all.size()) out.push_back(all[i]);
  return out;
}

TEST(PrimitiveWrenchesOuter, HullContainsTruncatedIdealSetExactly) {
  for (const auto& model : models(Linearisation::outer)) {
    for (const V& N : outer_normals()) {
      SCOPED_TRACE(describe(model) + " N=" + str(N));
      const auto pts = local_points(N, model);
      // Outer heights: f.n_hat >= 1 (the truncation plane is covered).
      for (const auto& y : pts) {
        const Exact fN = y[0] * N[0] + y[1] * N[1] + y[2] * N[2];
        ASSERT_GT(fN, 0);
        ASSERT_GE(fN * fN, squared_norm(N));
      }
      const int dim = local_dim(model);
      const auto facets = local_facets_library(padded(pts, dim));
      for (const auto& F : facets) ASSERT_TRUE(ideal_set_inside(F, N, model)) << "facet b=" << to_string(F.b);
      // Sampled boundary points, pulled inside by 1e-9, lie in the hull.
      for (const auto& y : sampled_ideal_points(N, model, 200))
        ASSERT_TRUE(inside_facets(y, facets, dim)) << "sample (" << to_string(y[0]) << ", ...)";
    }
  }
}

TEST(PrimitiveWrenchesOuter, InnerPrimitivesFailTheSameChecks) {
  // Control: the checks above can fail. The inner hull misses part of the ideal set (its
  // facets between cone edges cut the cone) and misses sampled boundary points.
  for (const auto& model : models(Linearisation::inner)) {
    const V N{rat(1, 3), rat(-2, 7), rat(5, 11)};
    SCOPED_TRACE(describe(model));
    const auto pts = local_points(N, model);
    const int dim = local_dim(model);
    const auto facets = local_facets_library(padded(pts, dim));
    bool all_inside = true;
    for (const auto& F : facets) all_inside = all_inside && ideal_set_inside(F, N, model);
    EXPECT_FALSE(all_inside);
    int missed = 0;
    for (const auto& y : sampled_ideal_points(N, model, 200)) missed += !inside_facets(y, facets, dim);
    EXPECT_GT(missed, 0);
  }
}

TEST(PrimitiveWrenchesOuter, PaddedHullAgreesWithBruteForceOracle) {
  // The padding construction with the independent oracle (<= 16 points) instead of the library
  // hull: same verdicts, on small linearisations.
  const std::vector<ContactModel> small = {
      ContactModel::hard(rat(1, 2), 4, Linearisation::outer), ContactModel::hard(rat(1, 2), 4),
      ContactModel::sfl(rat(1, 2), rat(1, 10), 4, Linearisation::outer), ContactModel::sfl(rat(1, 2), rat(1, 10), 4),
      ContactModel::sfe(rat(1, 2), rat(1, 10), 3, 1, Linearisation::outer), ContactModel::sfe(rat(1, 2), rat(1, 10), 3, 1)};
  const V N{rat(1, 3), rat(-2, 7), rat(5, 11)};
  for (const auto& model : small) {
    SCOPED_TRACE(describe(model));
    const int dim = local_dim(model);
    const auto w = padded(local_points(N, model), dim);
    ASSERT_LE(w.size(), oracle::kMaxPoints);
    const auto lib = local_facets_library(w);
    const auto ora = local_facets_oracle(w);
    EXPECT_EQ(lib.size(), ora.size());
    bool lib_ok = true, ora_ok = true;
    for (const auto& F : lib) lib_ok = lib_ok && ideal_set_inside(F, N, model);
    for (const auto& F : ora) ora_ok = ora_ok && ideal_set_inside(F, N, model);
    EXPECT_EQ(lib_ok, ora_ok);
    EXPECT_EQ(ora_ok, model.linearisation() == Linearisation::outer);
  }
}

TEST(PrimitiveWrenchesOuter, EffectiveMuIsGrown) {
  for (const auto& model : models(Linearisation::outer)) {
    GeneratorReport report;
    primitive_wrenches<Exact>({{{0, 0, 0}, {rat(1, 3), rat(-2, 7), rat(5, 11)}}}, model, {}, &report);
    ASSERT_EQ(report.mu_scale.size(), 1u);
    EXPECT_EQ(report.mu_scale[0], model.outer_scale());
    EXPECT_EQ(report.mu_effective, model.mu() * model.outer_scale());
    EXPECT_GE(report.mu_effective, model.mu());
  }
}

// ------------------------------------------------------------------ inner <= outer quality

/// A fixed 4-contact grasp on the side faces of a cube of side 2 with slightly tilted normals.
std::vector<Contact<Exact>> four_contacts() {
  return {{{1, rat(1, 5), rat(1, 10)}, {-10, 1, rat(1, 2)}},
          {{-1, rat(-1, 10), rat(3, 10)}, {10, rat(1, 3), -1}},
          {{rat(3, 10), 1, rat(-1, 5)}, {1, -10, rat(1, 4)}},
          {{rat(-1, 5), -1, rat(1, 10)}, {rat(-1, 2), 10, 1}}};
}

TEST(PrimitiveWrenchesQuality, InnerQualityAtMostOuterQuality) {
  const std::vector<std::pair<ContactModel, ContactModel>> pairs = {
      {ContactModel::hard(rat(1, 2), 6), ContactModel::hard(rat(1, 2), 6, Linearisation::outer)},
      {ContactModel::sfl(rat(1, 2), rat(1, 5), 5), ContactModel::sfl(rat(1, 2), rat(1, 5), 5, Linearisation::outer)},
      {ContactModel::sfe(rat(1, 2), rat(1, 5), 4, 2), ContactModel::sfe(rat(1, 2), rat(1, 5), 4, 2, Linearisation::outer)}};
  const TorqueFrame<Exact> frame{{0, 0, 0}, Exact(1)};
  for (const auto& [inner, outer] : pairs) {
    SCOPED_TRACE(describe(inner));
    const auto ri = evaluate_closure(convex_hull(primitive_wrenches(four_contacts(), inner, frame).wrenches));
    const auto ro = evaluate_closure(convex_hull(primitive_wrenches(four_contacts(), outer, frame).wrenches));
    ASSERT_EQ(ri.status, ClosureStatus::interior);
    ASSERT_EQ(ro.status, ClosureStatus::interior);
    EXPECT_LT(ri.quality_squared, ro.quality_squared);
    EXPECT_GT(ri.quality_squared, 0);
  }
}

}  // namespace
}  // namespace certgrasp
