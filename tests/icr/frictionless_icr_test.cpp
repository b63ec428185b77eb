// ICRs with frictionless contacts (docs/design.md sections 2.3, 4 and P7.5), checked the way the
// other models' regions are: grasps with one point per certified region (boundary points and the
// members farthest from the starts included) have Q^2 >= Q_r^2 by the brute-force oracle
// (tests/oracle/brute_force_hull.hpp, seven wrenches).
//
// Under normal uncertainty theta the contact pushes along its TRUE unit normal n', unknown within
// theta. The check then builds, for every sampled grasp, the wrenches (n', (p + delta - c) x n' / rho)
// for exact rational unit vectors n' (points of the unit sphere by inverse stereographic
// projection) proven within theta of N, at the rim of the cone: random directions, and for each
// contact the direction that lowers a . w most for its tightest zone facet (adversarial). Each
// region member is also tested against every facet of its zone on those normals with the test's
// own half-space code (the guarantee P7.5 gives member by member), and the grasps' Q^2 by the
// oracle. With dp > 0 the points are displaced within dp as well.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/quality/task_wrench_space.hpp"
#include "icr/icr_test_support.hpp"
#include "oracle/brute_force_hull.hpp"

namespace certgrasp {
namespace {

using namespace icr_test;
using V = Vec3<Exact>;
using D3 = std::array<double, 3>;

/// A force-closure frictionless start on the box: the faces nearest to seven surface points
/// (force closure on the ideal box by a hand search; the oracle confirms it on the mesh).
std::vector<int> box_start() {
  const std::vector<D3> targets = {{1.0, -0.25, -0.125}, {-1.0, -0.375, 0.125}, {-0.75, 0.5, -0.125},
                                   {-0.5, -0.5, -0.0625}, {-0.5, -0.375, 0.25}, {0.25, 0.375, -0.25},
                                   {0.5, 0.5, 0.0625}};
  std::vector<int> out;
  for (const auto& t : targets) out.push_back(nearest_point(box(), t));
  return out;
}

D3 to_d3(const V& v) { return {to_double(v[0]), to_double(v[1]), to_double(v[2])}; }
D3 unit(const D3& v) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}

/// An exact rational point of the unit sphere near the unit double vector d (inverse
/// stereographic projection from the pole opposite to d's largest coordinate).
V sphere_point_near(const D3& d) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(d[i]) > std::fabs(d[k])) k = i;
  const double s = d[k] > 0 ? 1 : -1;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const Exact u = exact_from_double(d[i] / (1 + s * d[k])), v = exact_from_double(d[j] / (1 + s * d[k]));
  const Exact q = 1 + u * u + v * v;
  V p;
  p[i] = 2 * u / q;
  p[j] = 2 * v / q;
  p[k] = Exact(s) * (1 - u * u - v * v) / q;
  return p;
}

/// Whether the unit vector n lies within theta of N, proven with an upper bound of cos^2(theta).
bool within_cone(const V& n, const V& N, double theta_degrees) {
  const double c = std::cos(theta_degrees * M_PI / 180);
  const Exact cos2_up = exact_from_double(c * c) + rat(1, 1000000000000L);
  const Exact d = dot(n, N);
  return sgn(d) > 0 && d * d >= cos2_up * squared_norm(N);
}

/// The unit normal tilted by (just under) theta from N towards the unit direction e (made
/// orthogonal to N here), as an exact unit vector proven inside the cone; nullopt if not proven.
std::optional<V> tilted(const V& N, const D3& e_in, double theta_degrees) {
  const D3 n = unit(to_d3(N));
  const double en = e_in[0] * n[0] + e_in[1] * n[1] + e_in[2] * n[2];
  D3 e{e_in[0] - en * n[0], e_in[1] - en * n[1], e_in[2] - en * n[2]};
  const double el = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (el < 1e-9) return std::nullopt;
  for (auto& x : e) x /= el;
  const double phi = theta_degrees * M_PI / 180 * (1 - 1e-6);
  const V p = sphere_point_near(unit({std::cos(phi) * n[0] + std::sin(phi) * e[0],
                                      std::cos(phi) * n[1] + std::sin(phi) * e[1],
                                      std::cos(phi) * n[2] + std::sin(phi) * e[2]}));
  if (!within_cone(p, N, theta_degrees)) return std::nullopt;
  return p;
}

/// The wrench of the unit force n at p (torques about c, scaled by 1/rho), written here.
Wrench<Exact> unit_force_wrench(const V& p, const V& n, const TorqueFrame<Exact>& frame) {
  const V r = p - frame.center;
  const V t{r[1] * n[2] - r[2] * n[1], r[2] * n[0] - r[0] * n[2], r[0] * n[1] - r[1] * n[0]};
  return {n[0], n[1], n[2], t[0] / frame.rho, t[1] / frame.rho, t[2] / frame.rho};
}

/// For contact point p with normal N and its zone facets, the direction (orthogonal to N) that
/// lowers a . w(n') fastest for the facet with the smallest nominal margin: -g_perp, g = a_f + a_tau x r.
D3 adversarial_direction(const V& p, const V& N, const ZoneData& z, const Exact& qr2, const TorqueFrame<Exact>& frame) {
  const D3 n = unit(to_d3(N));
  const Exact inv_rho = Exact(1) / frame.rho;
  const D3 r = to_d3(inv_rho * (p - frame.center));
  double worst = 1e300;
  D3 best{0, 0, 0};
  for (const auto& a : z.normals) {
    const D3 af{to_double(a[0]), to_double(a[1]), to_double(a[2])};
    const D3 at{to_double(a[3]), to_double(a[4]), to_double(a[5])};
    const D3 g{af[0] + at[1] * r[2] - at[2] * r[1], af[1] + at[2] * r[0] - at[0] * r[2],
               af[2] + at[0] * r[1] - at[1] * r[0]};
    double al = 0;
    for (const auto& x : a) al += to_double(x) * to_double(x);
    al = std::sqrt(al);
    const double gn = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
    const double margin = (gn - std::sqrt(to_double(qr2)) * al) / al;
    if (margin < worst) {
      worst = margin;
      best = {-(g[0] - gn * n[0]), -(g[1] - gn * n[1]), -(g[2] - gn * n[2])};
    }
  }
  return best;
}

struct Counts {
  int members = 0, member_normals = 0, grasps = 0, grasp_variants = 0, strict = 0;
};

/// The zones of the frictionless start, built independently of search_zones().
std::vector<ZoneData> start_zones(const GraspObject& object, const std::vector<int>& start) {
  const WrenchSet<Exact> w =
      primitive_wrenches(object.contacts<Exact>(start), ContactModel::frictionless(), object.torque_frame<Exact>());
  const ConvexHull<Exact> hull = convex_hull(w.wrenches);
  std::vector<ZoneData> out;
  for (std::size_t c = 0; c < start.size(); ++c) out.push_back(independent_zones(hull, w, static_cast<int>(c)));
  return out;
}

/// Normals for one contact: `k` random rim directions and the adversarial one.
std::vector<V> rim_normals(const V& p, const V& N, const ZoneData& z, const Exact& qr2, const TorqueFrame<Exact>& frame,
                           double theta, int k, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<V> out;
  if (auto t = tilted(N, adversarial_direction(p, N, z, qr2, frame), theta)) out.push_back(*t);
  for (int i = 0; i < k; ++i)
    if (auto t = tilted(N, {g(rng), g(rng), g(rng)}, theta)) out.push_back(*t);
  return out;
}

/// The certification check of regions grown under theta (and dp) with frictionless contacts.
void certify_every_normal(const GraspObject& object, const std::vector<int>& start,
                          const std::vector<std::vector<int>>& regions, const Exact& qr2, double theta,
                          const Exact& dp, int grasps, unsigned seed, Counts& n) {
  std::mt19937 rng(seed);
  const TorqueFrame<Exact> frame = object.torque_frame<Exact>();
  const std::vector<ZoneData> zones = start_zones(object, start);
  // Member by member: every facet of the zone holds the member's wrench for rim normals.
  for (std::size_t i = 0; i < regions.size(); ++i) {
    for (int m : regions[i]) {
      const Contact<Exact> c = object.contact<Exact>(m);
      for (const V& np : rim_normals(c.point, c.normal, zones[i], qr2, frame, theta, 2, rng)) {
        const Wrench<Exact> w = unit_force_wrench(c.point, np, frame);
        for (std::size_t k = 0; k < zones[i].normals.size(); ++k)
          EXPECT_TRUE(sgn(dp) == 0 ? halfspace_exact(zones[i].normals[k], qr2, w)
                                   : robust_halfspace_exact(zones[i].normals[k], qr2, dp / frame.rho, w))
              << "member " << m << " of region " << i << " leaves the zone of facet " << k
              << " for a normal tilted within theta";
        ++n.member_normals;
      }
      ++n.members;
    }
  }
  // Whole grasps: Q^2 >= Q_r^2 by the oracle for tilted normals (and displaced points).
  for (const auto& reg : regions)
    if (reg.empty()) return;
  auto drawn = draw_grasps(object, regions, grasps, rng);
  for (const auto& g : drawn) {
    ++n.grasps;
    const std::vector<Contact<Exact>> contacts = object.contacts<Exact>(g);
    for (int variant = 0; variant < 4; ++variant) {
      std::vector<Wrench<Exact>> w;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const auto normals = rim_normals(contacts[i].point, contacts[i].normal, zones[i], qr2, frame, theta, 1, rng);
        ASSERT_FALSE(normals.empty());
        // variant 0: every contact adversarial; otherwise a random mix.
        const V& np = variant == 0 ? normals.front() : normals[rng() % normals.size()];
        V p = contacts[i].point;
        if (sgn(dp) > 0) p = p + ball_displacement(dp, variant % 2 == 0, rng);
        w.push_back(unit_force_wrench(p, np, frame));
      }
      const Exact q2 = oracle::oracle_quality_squared(w);
      EXPECT_GE(q2, qr2) << "a grasp from the regions has Q < Q_r for tilted normals (variant " << variant << ")";
      n.strict += q2 > qr2 ? 1 : 0;
      ++n.grasp_variants;
    }
  }
}

std::string sizes(const std::vector<std::vector<int>>& regions) {
  std::ostringstream s;
  for (std::size_t i = 0; i < regions.size(); ++i) s << (i ? " " : "") << regions[i].size();
  return s.str();
}

TEST(FrictionlessIcr, NominalRegionsAreCertifiedAndBothRulesAgree) {
  const std::vector<int> start = box_start();
  ASSERT_EQ(oracle::oracle_status(primitive_wrenches(box().contacts<Exact>(start), ContactModel::frictionless(),
                                                     box().torque_frame<Exact>())
                                      .wrenches),
            oracle::Status::interior);
  IcrSettings s{.model = ContactModel::frictionless(), .contacts = start, .alpha = rat(1, 5)};
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  EXPECT_TRUE(r.nominal.certified);
  ASSERT_FALSE(r.nominal.empty());
  std::size_t total = 0;
  for (const auto& reg : r.nominal.regions) total += reg.size();
  EXPECT_GT(total, start.size()) << "regions larger than the start are needed for the check to bite";
  // One primitive per contact: the primitive zone is the paper zone, so the rules coincide.
  s.rule = InclusionRule::paper;
  EXPECT_EQ(independent_contact_regions<Exact>(box(), s).nominal.regions, r.nominal.regions);
  std::mt19937 rng(71);
  const auto grasps = draw_grasps(box(), r.nominal.regions, 12, rng);
  ASSERT_GE(grasps.size(), 6u);
  for (const auto& g : grasps) {
    const WrenchSet<Exact> w =
        primitive_wrenches(box().contacts<Exact>(g), ContactModel::frictionless(), box().torque_frame<Exact>());
    EXPECT_GE(oracle::oracle_quality_squared(w.wrenches), r.qr_squared);
  }
  std::cout << "[ TREND    ] frictionless box alpha 1/5 nominal: " << sizes(r.nominal.regions) << std::endl;
}

TEST(FrictionlessIcr, NormalUncertaintyRegionsHoldForEveryNormalInTheCone) {
  const std::vector<int> start = box_start();
  IcrSettings s{.model = ContactModel::frictionless(), .contacts = start, .alpha = rat(1, 5)};
  s.uncertainty.theta_degrees = rat(1, 2);
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->certified) << r.minimal->not_certified_reason;
  EXPECT_FALSE(r.maximal.has_value());
  ASSERT_FALSE(r.minimal->empty()) << r.minimal->empty_reasons.front();
  std::size_t total = 0;
  for (const auto& reg : r.minimal->regions) total += reg.size();
  EXPECT_GT(total, start.size());
  Counts n;
  certify_every_normal(box(), start, r.minimal->regions, r.qr_squared, 0.5, Exact(0), 10, 91, n);
  EXPECT_GT(n.member_normals, 3 * static_cast<int>(total) - 1);
  EXPECT_GE(n.grasps, 5);
  std::cout << "[ TREND    ] frictionless box theta 0.5: nominal " << sizes(r.nominal.regions) << ", minimal "
            << sizes(r.minimal->regions) << "; " << n.member_normals << " member normals, " << n.grasp_variants
            << " tilted grasps (" << n.strict << " strictly above Q_r)" << std::endl;
  // A larger cone only removes points.
  s.uncertainty.theta_degrees = 1;
  const IcrResult<Exact> wider = independent_contact_regions<Exact>(box(), s);
  for (std::size_t i = 0; i < start.size(); ++i) EXPECT_TRUE(subset(wider.minimal->regions[i], r.minimal->regions[i]));
}

// A wider cone: the starts that fail the test for every normal leave their regions empty (the
// start's own wrench proves nothing when its normal is uncertain), with the reason.
TEST(FrictionlessIcr, StartsThatFailUnderTheConeLeaveTheirRegionsEmpty) {
  const std::vector<int> start = box_start();
  IcrSettings s{.model = ContactModel::frictionless(), .contacts = start, .alpha = rat(1, 5)};
  s.uncertainty.theta_degrees = 3;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.minimal.has_value());
  int empty = 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (!r.minimal->regions[i].empty()) continue;
    ++empty;
    EXPECT_NE(r.minimal->empty_reasons[i].find("fails the zone test for every normal within theta"),
              std::string::npos) << r.minimal->empty_reasons[i];
  }
  EXPECT_GT(empty, 0);
  EXPECT_LT(empty, static_cast<int>(start.size()));
  Counts n;
  certify_every_normal(box(), start, r.minimal->regions, r.qr_squared, 3.0, Exact(0), 0, 94, n);
  EXPECT_GT(n.members, 0);
}

TEST(FrictionlessIcr, NormalAndPositionUncertaintyTogether) {
  const std::vector<int> start = box_start();
  IcrSettings s{.model = ContactModel::frictionless(), .contacts = start, .alpha = rat(1, 5)};
  s.uncertainty.theta_degrees = rat(1, 2);
  s.uncertainty.dp = rat(1, 400);
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->certified);
  ASSERT_FALSE(r.minimal->empty()) << r.minimal->empty_reasons.front();
  Counts n;
  certify_every_normal(box(), start, r.minimal->regions, r.qr_squared, 0.5, s.uncertainty.dp, 8, 92, n);
  EXPECT_GE(n.grasps, 4);
}

// Little friction and a cone wider than atan(mu): no friction is certified, and the minimal
// regions are the frictionless ones (every contact can push along its true normal), certified.
TEST(FrictionlessIcr, HardFingersBeyondTheirFrictionConeGetFrictionlessRegions) {
  const std::vector<int> start = box_start();
  const ContactModel hard = ContactModel::hard(rat(1, 100), 4);  // atan(1/100) = 0.573 degrees
  IcrSettings s{.model = hard, .contacts = start, .qr = rat(1, 200)};
  s.uncertainty.theta_degrees = 1;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  EXPECT_FALSE(r.mu_min.has_value());
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->certified);
  EXPECT_EQ(r.minimal->mu, 0);
  ASSERT_FALSE(r.minimal->empty()) << r.minimal->empty_reasons.front();
  Counts n;
  certify_every_normal(box(), start, r.minimal->regions, r.qr_squared, 1.0, Exact(0), 6, 93, n);
  EXPECT_GE(n.grasps, 3);
  // The frictionless start must itself reach Q_r: Q_r = Q_s of the hard grasp is above it.
  IcrSettings a{.model = hard, .contacts = start, .alpha = 1};
  a.uncertainty.theta_degrees = 1;
  const IcrResult<Exact> ra = independent_contact_regions<Exact>(box(), a);
  ASSERT_TRUE(ra.minimal.has_value());
  EXPECT_TRUE(ra.minimal->empty());
  EXPECT_NE(ra.minimal->empty_reasons.front().find("< Q_r"), std::string::npos) << ra.minimal->empty_reasons.front();
}

TEST(FrictionlessIcr, FloatRegionsUnderNormalUncertaintyAreNotCertified) {
  IcrSettings s{.model = ContactModel::frictionless(), .contacts = box_start(), .alpha = rat(1, 5)};
  s.uncertainty.theta_degrees = rat(1, 2);
  s.arithmetic = Arithmetic::floating;
  const IcrResult<Float> f = independent_contact_regions<Float>(box(), s);
  ASSERT_TRUE(f.minimal.has_value());
  EXPECT_FALSE(f.minimal->certified);
  EXPECT_FALSE(f.minimal->not_certified_reason.empty());
}

// A task wrench space has no zone test for every normal within theta: refused with a typed error
// under normal uncertainty, while the same task without it grows nominal regions.
TEST(FrictionlessIcr, TaskWrenchSpaceUnderNormalUncertaintyIsRefused) {
  const std::vector<int> start = box_start();
  IcrSettings s{.model = ContactModel::frictionless(), .contacts = start};
  std::string text;
  for (int k = 0; k < 6; ++k)
    for (int sign : {1, -1}) {
      for (int i = 0; i < 6; ++i) text += (i ? " " : "") + std::string(i == k ? (sign > 0 ? "1/1000000" : "-1/1000000") : "0");
      text += "\n";
    }
  s.task = parse_task_wrenches(text, "cross-polytope");
  const IcrResult<Exact> nominal = independent_contact_regions<Exact>(box(), s);
  EXPECT_FALSE(nominal.nominal.empty()) << nominal.nominal.empty_reasons.front();
  s.uncertainty.theta_degrees = rat(1, 2);
  try {
    independent_contact_regions<Exact>(box(), s);
    FAIL() << "a task wrench space with the every-normal zone test was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "task wrenches");
  }
}

}  // namespace
}  // namespace certgrasp

