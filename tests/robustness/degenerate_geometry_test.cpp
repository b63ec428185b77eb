// Degenerate wrench-space geometry (item 4): coplanar, collinear and coincident
// contacts, friction mu tiny (1e-30) and huge (1e30), m = 3 cone edges, torque scale rho tiny
// (1e-30) and huge (1e30). Every answer must be exact, with the status argued from first
// principles in the comment of each test, and cross-checked with the independent brute-force
// hull (tests/oracle/brute_force_hull.hpp) wherever there are at most 16 wrenches. Every
// computation runs in a std::async with a generous 120 s bound: a hang fails the test instead
// of stalling the suite.
//
// The grasps use explicit contacts (point, inward normal), no mesh, except the coincident-contact
// test that builds duplicate faces on a mesh, as a user would meet them.
//
// Two facts used below, for a wrench set W with affine rank 6:
//  (P) if 0 = sum_k l_k w_k with every l_k > 0, the origin is in the interior of CH(W)
//      (a small step in any direction of R^6 = span W keeps the weights positive);
//  (B) a ball of radius Q about the origin inside CH(W) gives Q <= max_k u.w_k for every unit
//      vector u, so Q^2 <= (max_k u.w_k)^2 for u a coordinate axis.
// The exact generator puts each contact's primitive forces at f_j = n + mu s (a_j u1 + b_j u2)
// with n = q N, u1, u2 exactly orthogonal to N, |u_i| <= 1, s <= 1 and (a_j, b_j) the rational
// circle points of the model (ContactModel::sphere_points). When the origin is strictly inside
// the polygon of the (a_j, b_j) (checked exactly below), positive weights with
// sum l_j (a_j, b_j) = 0 exist, so sum_j l_j f_j = (sum l_j) n: every contact's normal force is
// a positive combination of its cone edges. The same weights serve every contact.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "oracle/brute_force_hull.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

using V = Vec3<Exact>;

Exact rat(long p, long q = 1) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}
Exact num(const char* text) { return parse_rational(text); }

/// Runs f() in a std::async and fails the test when it takes longer than 120 s. On a timeout the
/// future is leaked on purpose (its destructor would wait for the hung computation).
template <class F>
auto bounded(const char* what, F f) -> decltype(f()) {
  using R = decltype(f());
  auto fut = std::make_unique<std::future<R>>(std::async(std::launch::async, std::move(f)));
  if (fut->wait_for(std::chrono::seconds(120)) != std::future_status::ready) {
    fut.release();  // leaked: never wait for a hang
    ADD_FAILURE() << what << ": no answer within 120 s (a hang)";
    throw std::runtime_error("timeout");
  }
  return fut->get();
}

struct Answer {
  WrenchSet<Exact> w;
  ConvexHull<Exact> hull;
  ClosureResult<Exact> r;
};

Answer evaluate(const std::vector<Contact<Exact>>& contacts, const ContactModel& model,
                const Exact& rho = 1, const V& center = {0, 0, 0}) {
  return bounded("quality", [=] {
    Answer a;
    a.w = primitive_wrenches(contacts, model, TorqueFrame<Exact>{center, rho});
    a.hull = convex_hull(a.w.wrenches);
    a.r = evaluate_closure(a.hull);
    return a;
  });
}

/// Q^2 from the oracle's facets, or 0 unless the origin is interior.
Exact oracle_q2(const oracle::Hull& h) {
  if (oracle::oracle_status(h) != oracle::Status::interior) return 0;
  bool first = true;
  Exact best;
  for (const auto& f : h.facets) {
    Exact n2 = 0;
    for (const auto& x : f.normal) n2 += x * x;
    Exact d = f.offset * f.offset / n2;
    if (first || d < best) best = d;
    first = false;
  }
  return best;
}

/// The library's answer agrees with the brute-force oracle (status, rank, facets, Q^2).
void expect_matches_oracle(const Answer& a) {
  ASSERT_LE(a.w.size(), oracle::kMaxPoints);
  const oracle::Hull h = bounded("oracle", [&] { return oracle::brute_force_hull(a.w.wrenches); });
  EXPECT_EQ(a.r.rank, h.affine_rank);
  EXPECT_EQ(to_string(a.r.status), oracle::to_string(oracle::oracle_status(h)));
  EXPECT_EQ(a.hull.facets.size(), h.facets.size());
  EXPECT_EQ(a.r.quality_squared, oracle_q2(h));
}

/// The origin is strictly inside the polygon of the model's circle points (angular order).
bool circle_points_surround_origin(const ContactModel& m) {
  const auto& p = m.sphere_points();
  for (std::size_t j = 0; j < p.size(); ++j) {
    const auto& a = p[j];
    const auto& b = p[(j + 1) % p.size()];
    if (sgn(a[0] * b[1] - a[1] * b[0]) <= 0) return false;
  }
  return true;
}

// Contacts on the cube [-1, 1]^3 (centre 0), inward normals of length 1.
Contact<Exact> contact(V p, V n) { return {p, n}; }
// Four face centres in the plane z = 0: (+-1, 0, 0), (0, +-1, 0).
std::vector<Contact<Exact>> equator() {
  return {contact({1, 0, 0}, {-1, 0, 0}), contact({-1, 0, 0}, {1, 0, 0}),
          contact({0, 1, 0}, {0, -1, 0}), contact({0, -1, 0}, {0, 1, 0})};
}

// Why the equator grasp is force closure for every mu > 0, rho > 0 and every model whose
// circle points surround the origin: with the weights l_j of the header, the sum over contacts
// i and edges j of l_j w_ij is (sum l) (sum_i n_i, sum_i p_i x n_i / rho) = 0, since the normals
// cancel in opposite pairs and p_i is parallel to n_i; every weight is positive, so (P) gives
// the interior as soon as the rank is 6. The rank is 6: the forces span R^3 (normals along x
// and y, friction along z), and the friction at the x contacts gives torques (0, *, *), at the
// y contacts (*, 0, *), independent of the forces.
void expect_equator_interior(const ContactModel& m, const Exact& rho = 1) {
  ASSERT_TRUE(circle_points_surround_origin(m));
  const Answer a = evaluate(equator(), m, rho);
  EXPECT_EQ(a.r.rank, 6);
  EXPECT_EQ(a.r.status, ClosureStatus::interior);
  EXPECT_GT(sgn(a.r.quality_squared), 0);
  EXPECT_GT(a.r.quality, 0.0);
  if (a.w.size() <= oracle::kMaxPoints) expect_matches_oracle(a);
}

// ---------------------------------------------------------------------------------------------

// All contacts coplanar, normals perpendicular to the plane (four contacts on the bottom face
// z = -1 of the cube, normals +z): every primitive force has f.n_hat = q |N| = 1 here (N = e_z,
// q = 1 exactly), so W lies in the hyperplane f_z = 1. Then rank <= 5 and the status is
// `degenerate`. It is exactly 5: (f_x, f_y) vary with the friction ring, the torque
// (p_y + f_y, -p_x - f_x, p_x f_y - p_y f_x) adds the contact position (p_x, p_y) and a term
// that is not affine in them.
TEST(DegenerateGeometry, CoplanarContactsOnOneFaceAreRankFive) {
  const std::vector<Contact<Exact>> c = {
      contact({rat(1, 2), rat(1, 2), -1}, {0, 0, 1}), contact({rat(-1, 2), rat(1, 2), -1}, {0, 0, 1}),
      contact({rat(-1, 2), rat(-1, 2), -1}, {0, 0, 1}), contact({rat(1, 2), rat(-1, 2), -1}, {0, 0, 1})};
  const Answer a = evaluate(c, ContactModel::hard(rat(1, 2), 4));
  for (const auto& w : a.w.wrenches) EXPECT_EQ(w[2], 1);
  EXPECT_EQ(a.r.status, ClosureStatus::degenerate);
  EXPECT_EQ(a.r.rank, 5);
  EXPECT_EQ(a.r.rank, oracle::oracle_affine_rank(a.w.wrenches));
  EXPECT_EQ(a.r.quality_squared, 0);
  EXPECT_EQ(a.hull.facets.size(), 0u);
}

// All contacts coplanar, normals in the plane (the equator grasp, z = 0): force closure, see
// expect_equator_interior. Coplanarity of the contact points alone does not lower the rank.
TEST(DegenerateGeometry, CoplanarContactsWithNormalsInThePlaneAreForceClosure) {
  expect_equator_interior(ContactModel::hard(rat(1, 2), 4));
  expect_equator_interior(ContactModel::hard(rat(1, 2), 8));
}

// Collinear contacts, hard fingers: every contact point lies on the x axis (c = 0), so every
// torque p x f has x component p_y f_z - p_z f_y = 0. W lies in the hyperplane tau_x = 0:
// rank 5, `degenerate` (a pair of hard fingers cannot resist a torque about the line through
// them). The antipodal pair and three collinear contacts with other normals both.
TEST(DegenerateGeometry, CollinearHardContactsAreRankFive) {
  const ContactModel hard = ContactModel::hard(rat(1, 2), 4);
  const Answer pair = evaluate({contact({1, 0, 0}, {-1, 0, 0}), contact({-1, 0, 0}, {1, 0, 0})}, hard);
  EXPECT_EQ(pair.r.status, ClosureStatus::degenerate);
  EXPECT_EQ(pair.r.rank, 5);
  EXPECT_EQ(pair.r.rank, oracle::oracle_affine_rank(pair.w.wrenches));
  for (const auto& w : pair.w.wrenches) EXPECT_EQ(w[3], 0);

  const Answer three = evaluate({contact({1, 0, 0}, {-1, 0, 0}), contact({-1, 0, 0}, {1, 0, 0}),
                                 contact({rat(1, 3), 0, 0}, {0, 1, 1})},
                                hard);
  EXPECT_EQ(three.r.status, ClosureStatus::degenerate);
  EXPECT_EQ(three.r.rank, 5);
  for (const auto& w : three.w.wrenches) EXPECT_EQ(w[3], 0);
}

// The same antipodal pair with soft fingers (SFL): the two torsion primitives (n, (p x n +-
// mu_l n)/rho) add torques +-mu_l about the x axis at each contact, so rank 6; the weights of
// the header (cone edges) plus equal weights on the two torsion primitives sum each contact to
// a positive multiple of (n, 0), and the two contacts cancel: interior by (P). The classic
// result that two antipodal soft fingers with friction hold an object.
TEST(DegenerateGeometry, CollinearSoftFingersAreForceClosure) {
  const ContactModel sfl = ContactModel::sfl(rat(1, 2), rat(1, 10), 4);
  ASSERT_TRUE(circle_points_surround_origin(ContactModel::hard(rat(1, 2), 4)));
  const Answer a = evaluate({contact({1, 0, 0}, {-1, 0, 0}), contact({-1, 0, 0}, {1, 0, 0})}, sfl);
  EXPECT_EQ(a.r.rank, 6);
  EXPECT_EQ(a.r.status, ClosureStatus::interior);
  expect_matches_oracle(a);
}

// Coincident contacts: the same point and normal twice gives every primitive wrench twice.
// CH of a multiset is CH of the set: same status, facets and Q^2 as with the contact once, and
// each copy lies on exactly the facets of the original.
TEST(DegenerateGeometry, CoincidentContactsChangeNothing) {
  const ContactModel hard = ContactModel::hard(rat(1, 2), 4);
  std::vector<Contact<Exact>> once = equator();
  std::vector<Contact<Exact>> twice = once;
  twice.push_back(once[0]);
  const Answer a = evaluate(once, hard), b = evaluate(twice, hard);
  EXPECT_EQ(b.r.status, a.r.status);
  EXPECT_EQ(b.r.rank, a.r.rank);
  EXPECT_EQ(b.r.quality_squared, a.r.quality_squared);
  ASSERT_EQ(b.hull.facets.size(), a.hull.facets.size());
  const int per = hard.primitives_per_contact();
  const int copy0 = static_cast<int>(once.size()) * per;  // first wrench of the copy
  for (const auto& f : b.hull.facets)
    for (int j = 0; j < per; ++j) {
      const bool orig = std::find(f.on_facet.begin(), f.on_facet.end(), j) != f.on_facet.end();
      const bool copy = std::find(f.on_facet.begin(), f.on_facet.end(), copy0 + j) != f.on_facet.end();
      EXPECT_EQ(orig, copy);
    }
}

// Coincident contacts met through a mesh: a cube with face 0 duplicated (same three vertices)
// has non-manifold edges, so it needs an explicit centre; then contacts {0, dup, ...} are two
// distinct indices at the same place and give the same answer as {0, ...}.
TEST(DegenerateGeometry, DuplicateFacesAsCoincidentContacts) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({(i & 4) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 1) ? 1.0 : -1.0});
  m.faces = {{0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}, {0, 4, 5}, {0, 5, 1},
             {2, 3, 7}, {2, 7, 6}, {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}};
  m.faces.push_back(m.faces[8]);  // face 12 duplicates face 8 (x = -1)
  EXPECT_THROW(GraspObject::from_mesh(m), GeometryError);
  ObjectOptions o;
  o.center = V{0, 0, 0};
  const GraspObject g = GraspObject::from_mesh(m, o);
  const ContactModel hard = ContactModel::hard(rat(1, 2), 8);
  const Answer a = evaluate(g.contacts<Exact>({8, 10, 0, 2, 4, 6}), hard);
  const Answer b = evaluate(g.contacts<Exact>({8, 10, 0, 2, 4, 6, 12}), hard);
  EXPECT_EQ(a.r.status, ClosureStatus::interior);
  EXPECT_EQ(b.r.status, a.r.status);
  EXPECT_EQ(b.r.quality_squared, a.r.quality_squared);
  EXPECT_EQ(b.hull.facets.size(), a.hull.facets.size());
  // The same index twice is refused (an input error), not silently merged.
  EXPECT_THROW(g.contacts<Exact>({8, 8, 10}), InputError);
}

// mu tiny (1e-30, exact 10^-30) and huge (1e30) on the equator grasp: force closure for every
// mu > 0 (expect_equator_interior). Bounds from first principles:
//  - (B) with u = e_tau_z: tau_z = (p x f)_z with p parallel to n and |f - n| <= mu, so
//    |tau_z| <= mu |p| = mu and Q^2 <= mu^2 (rho = 1);
//  - monotone in mu: each contact's cone edges for mu' <= mu lie in the hull of those for mu
//    and n (f' = (1 - t) n + t f with t = mu'/mu, the same scale s), and n is in the hull of
//    the edges (header), so CH(W(mu')) is inside CH(W(mu)) and Q(1e-30) <= Q(1/2) <= Q(1e30).
// Exact: 1e-30 and 1e30 are exact rationals, Q^2 is exact; the double quality must not
// underflow to 0 or overflow.
TEST(DegenerateGeometry, TinyAndHugeFriction) {
  const Exact tiny = num("1e-30"), huge = num("1e30");
  for (int m : {4, 8}) {
    SCOPED_TRACE("m = " + std::to_string(m));
    expect_equator_interior(ContactModel::hard(tiny, m));
    expect_equator_interior(ContactModel::hard(huge, m));
    const Answer t = evaluate(equator(), ContactModel::hard(tiny, m));
    const Answer h = evaluate(equator(), ContactModel::hard(huge, m));
    const Answer mid = evaluate(equator(), ContactModel::hard(rat(1, 2), m));
    EXPECT_LE(t.r.quality_squared, tiny * tiny);
    EXPECT_GT(t.r.quality, 0.0);
    EXPECT_LT(t.r.quality, 1.01e-30);
    EXPECT_LE(t.r.quality_squared, mid.r.quality_squared);
    EXPECT_LE(mid.r.quality_squared, h.r.quality_squared);
    EXPECT_TRUE(std::isfinite(h.r.quality));
  }
  // Outer linearisation with huge mu: Q_inner <= Q_outer (docs/design.md section 6).
  const Answer in = evaluate(equator(), ContactModel::hard(huge, 4, Linearisation::inner));
  const Answer out = evaluate(equator(), ContactModel::hard(huge, 4, Linearisation::outer));
  EXPECT_EQ(out.r.status, ClosureStatus::interior);
  EXPECT_LE(in.r.quality_squared, out.r.quality_squared);
}

// m = 3 (the smallest cone): the circle points at 0, 120, 240 degrees surround the origin, so the
// equator grasp is force closure (expect_equator_interior); the six face centres too (same
// argument, three opposite pairs). m = 2 is refused.
TEST(DegenerateGeometry, ThreeConeEdges) {
  const ContactModel m3 = ContactModel::hard(rat(1, 2), 3);
  EXPECT_EQ(m3.primitives_per_contact(), 3);
  expect_equator_interior(m3);
  expect_equator_interior(ContactModel::hard(num("1e-30"), 3));
  std::vector<Contact<Exact>> six = equator();
  six.push_back(contact({0, 0, 1}, {0, 0, -1}));
  six.push_back(contact({0, 0, -1}, {0, 0, 1}));
  const Answer a = evaluate(six, m3);
  EXPECT_EQ(a.r.rank, 6);
  EXPECT_EQ(a.r.status, ClosureStatus::interior);
  EXPECT_THROW(ContactModel::hard(rat(1, 2), 2), InputError);
}

// rho tiny (1e-30) and huge (1e30): w -> (f, tau / rho) is a linear bijection of R^6, so rank and
// status do not depend on rho (force closure on the equator grasp). Monotone: for rho' <= rho the
// hull for rho' is D (hull for rho) with D = diag(1, 1, 1, k, k, k), k = rho/rho' >= 1, and
// D maps a ball of radius Q onto a set containing it, so Q(1e-30) >= Q(1) >= Q(1e30).
// Bounds (B): u = e_f_z gives |f_z| <= mu, Q^2 <= mu^2 for every rho; u = e_tau_z gives
// Q^2 <= (mu / rho)^2.
TEST(DegenerateGeometry, TinyAndHugeTorqueScale) {
  const ContactModel hard = ContactModel::hard(rat(1, 2), 4);
  const Exact tiny = num("1e-30"), huge = num("1e30"), mu = rat(1, 2);
  expect_equator_interior(hard, tiny);
  expect_equator_interior(hard, huge);
  const Answer t = evaluate(equator(), hard, tiny), one = evaluate(equator(), hard, 1),
               h = evaluate(equator(), hard, huge);
  EXPECT_GE(t.r.quality_squared, one.r.quality_squared);
  EXPECT_GE(one.r.quality_squared, h.r.quality_squared);
  EXPECT_LE(t.r.quality_squared, mu * mu);
  EXPECT_LE(h.r.quality_squared, mu * mu / (huge * huge));
  EXPECT_GT(h.r.quality, 0.0);
  EXPECT_LT(h.r.quality, 1e-30);
  // Hard pair on a line with rho tiny / huge: still degenerate rank 5 (tau_x = 0 whatever rho).
  for (const Exact& rho : {tiny, huge}) {
    const Answer p = evaluate({contact({1, 0, 0}, {-1, 0, 0}), contact({-1, 0, 0}, {1, 0, 0})}, hard, rho);
    EXPECT_EQ(p.r.status, ClosureStatus::degenerate);
    EXPECT_EQ(p.r.rank, 5);
  }
}

// Everything at once: mu tiny, rho huge, m = 3 -- still exact, still force closure, Q^2 > 0
// (about 1e-120), no underflow in the exact answer (the double quality is about 1e-60).
TEST(DegenerateGeometry, TinyFrictionHugeTorqueScaleThreeEdges) {
  const Answer a = evaluate(equator(), ContactModel::hard(num("1e-30"), 3), num("1e30"));
  EXPECT_EQ(a.r.status, ClosureStatus::interior);
  EXPECT_GT(sgn(a.r.quality_squared), 0);
  EXPECT_GT(a.r.quality, 0.0);
  expect_matches_oracle(a);
}

// Q as the nearest double outside the double range (was open finding O4: SIGFPE above Q^2 ~
// 1.8e308 from Exact(inf) in GMP, a hang below Q ~ 1e-162 stepping one ulp at a time from 0).
// sqrt_nearest now scales q by an even power of two into [1, 4), rounds there and scales back
// (subnormal results on the grid of 2^-1074, +inf from 2^1024 - 2^970 on). Independent check:
// the definition of correct rounding, q between the squares of the midpoints to the neighbours.
void expect_nearest_sqrt(const Exact& q) {
  const double r = sqrt_nearest(q);
  ASSERT_FALSE(std::isnan(r));
  if (std::isinf(r)) {
    const Exact max(std::numeric_limits<double>::max());
    const Exact half_ulp = Exact(std::ldexp(1.0, 970));
    EXPECT_GE(q, (max + half_ulp) * (max + half_ulp)) << "inf for a root below DBL_MAX + half an ulp";
    return;
  }
  const Exact er(r);
  const Exact below = (Exact(std::nextafter(r, 0.0)) + er) / 2;
  const Exact above = (Exact(std::nextafter(r, INFINITY)) + er) / 2;
  EXPECT_LE(below * below, q) << format_double(r);
  EXPECT_LE(q, above * above) << format_double(r);
}

TEST(DegenerateGeometry, SqrtNearestOverTheWholeRange) {
  for (int e = -1080; e <= 1030; e += 7) {
    for (double m : {1.0, 1.5, 1.9999999999999998, 1.2345678901234567}) {
      const double d = std::ldexp(m, e);
      if (d == 0 || std::isinf(d)) continue;
      SCOPED_TRACE(format_double(d));
      EXPECT_EQ(sqrt_nearest(Exact(d) * Exact(d)), d);  // exact squares give their root back
      expect_nearest_sqrt(Exact(d));
      expect_nearest_sqrt(Exact(d) * Exact(d) + Exact(std::ldexp(1.0, -1100)));
    }
  }
  const double max = std::numeric_limits<double>::max(), tiny = std::numeric_limits<double>::denorm_min();
  const Exact boundary = Exact(max) + Exact(std::ldexp(1.0, 970));  // DBL_MAX + half an ulp
  EXPECT_EQ(sqrt_nearest(Exact(max) * Exact(max)), max);
  EXPECT_EQ(sqrt_nearest(boundary * boundary - 1), max);
  EXPECT_EQ(sqrt_nearest(boundary * boundary), INFINITY);  // a tie rounds to even: 2^1024
  EXPECT_EQ(sqrt_nearest(Exact(10) * Exact(max) * Exact(max)), INFINITY);
  EXPECT_EQ(sqrt_nearest(Exact(tiny) * Exact(tiny)), tiny);
  EXPECT_EQ(sqrt_nearest(Exact(tiny) * Exact(tiny) / 5), 0.0);          // below half the subnormal step
  EXPECT_EQ(sqrt_nearest(Exact(tiny) * Exact(tiny) / 4), 0.0);          // a tie: to even (0)
  EXPECT_EQ(sqrt_nearest(Exact(tiny) * Exact(tiny) * 9 / 4), 2 * tiny);  // 1.5 steps: to even (2)
  Exact huge_den(mpz_class(1), mpz_class(1));
  mpq_div_2exp(huge_den.get_mpq_t(), huge_den.get_mpq_t(), 100000);
  EXPECT_EQ(sqrt_nearest(huge_den), 0.0);
  Exact huge(1);
  mpq_mul_2exp(huge.get_mpq_t(), huge.get_mpq_t(), 100000);
  EXPECT_EQ(sqrt_nearest(huge), INFINITY);
}

// Through the CLI in a subprocess with a time limit (a regression kills only the child): the
// cross-polytope scaled by s has Q^2 = s^2 / 6 exactly. 1e200: Q^2 above DBL_MAX, Q = 4.08e199;
// 1e-200: Q = 4.08e-201 (Q^2 below the subnormals); 1e400: Q above DBL_MAX, printed as inf and
// in JSON as null (JSON has no infinity; quality_squared is exact). `--arith exact`: this is the
// test of sqrt_nearest; the filtered engine's own handling of wrenches beyond the double range
// is the hull's business (tests/hull).
TEST(DegenerateGeometry, QualityBeyondTheDoubleRange) {
  for (const char* scale : {"1e200", "1e-200", "1e400"}) {
    SCOPED_TRACE(scale);
    const test_support::TempDirectory scratch("certgrasp-cross-polytope");
    const std::string file = scratch.file("wrenches.txt"), out = scratch.file("quality.json");
    {
      std::ofstream o(file);
      for (int i = 0; i < 6; ++i)
        for (const char* sign : {"", "-"}) {
          for (int k = 0; k < 6; ++k) o << (k ? " " : "") << (k == i ? std::string(sign) + scale : "0");
          o << "\n";
        }
    }
    const std::string cmd = std::string("timeout 60 '") + CERTGRASP_CLI + "' quality --arith exact --wrenches " + file +
                            " --json >" + out + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "exit " << (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status))
        << " (136: SIGFPE, 124: the 60 s limit)";
    std::ifstream in(out);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "stdout is not JSON";
    EXPECT_EQ(j["status"], "interior");
    const Exact s = num(scale), q2 = s * s / 6;
    EXPECT_EQ(j["quality_squared"], to_string(q2));
    if (std::string(scale) == "1e400") {
      EXPECT_TRUE(j["quality"].is_null()) << j["quality"];
    } else {
      EXPECT_EQ(j["quality"].get<double>(), sqrt_nearest(q2));
      expect_nearest_sqrt(q2);
    }
  }
}

}  // namespace
}  // namespace certgrasp
