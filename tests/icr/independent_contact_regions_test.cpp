// Tests of include/certgrasp/icr/independent_contact_regions.hpp: the certification claim of
// docs/design.md section 4 checked directly. For each object and setting, random grasps with one point
// in each certified region (region boundary points included) and the adversarial grasp of the
// members farthest from the starts are evaluated with an INDEPENDENT exact hull (cddlib in GMP
// rationals, tests/oracle/cdd_hull.hpp) on the primitive wrenches of those points (same model,
// same centre and rho), and Q^2 >= Q_r^2 is asserted exactly. Under position uncertainty every
// contact is also displaced by a rational delta with |delta| <= dp (the ball surface included,
// |delta| = dp exactly) keeping its normal; under kappa / theta the check uses the certified
// minimal model, and under theta every primitive of every contact is also checked against
// actually tilted normals at the rim of the cone (docs/design.md section 7). Empty minimal regions
// report a reason. Trends (mean region sizes) are printed and recorded as test properties.

#include "certgrasp/icr/independent_contact_regions.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/quality/task_wrench_space.hpp"
#include "icr/icr_test_support.hpp"
#include "oracle/cdd_hull.hpp"

namespace certgrasp {
namespace {

using namespace icr_test;

const GraspObject& elephant() {
  ObjectOptions opt;
  opt.rho_auto = true;
  static const GraspObject o = load_object(real_mesh("elephant.off"), opt);
  return o;
}

const std::vector<int> kBoxStart{2140, 2212, 2408, 2646};  // force closure, hard, mu = 1/2

ContactModel hard4() { return ContactModel::hard(rat(1, 2), 4); }
ContactModel sfl4() { return ContactModel::sfl(rat(1, 2), rat(1, 5), 4); }
ContactModel sfe42() { return ContactModel::sfe(rat(1, 2), rat(1, 5), 4, 2); }

/// A deterministic force-closure start (hard m = 4, mu = 1/2), cached per object. Soft-finger
/// models with the same mu and m only add wrenches to the hard ones' hull directions, and the ICR
/// call itself rejects a start that is not force closure, so the same start is used for them.
const std::vector<int>& start_of(const GraspObject& object) {
  static std::map<const GraspObject*, std::vector<int>> cache;
  auto it = cache.find(&object);
  if (it == cache.end()) it = cache.emplace(&object, find_start_grasp(object, hard4())).first;
  return it->second;
}

struct CertStats {
  int grasps = 0;
  int boundary_contacts = 0;  // contacts placed at a region boundary point
  int perturbed = 0;
  int on_sphere = 0;          // perturbed grasps with every |delta| = dp exactly
  int strict = 0;             // grasps with Q^2 > Q_r^2 strictly
  int tilted = 0;             // (primitive, tilted normal) pairs checked under theta
};

/// Status and Q^2 of the grasp by cddlib, not by the library's hull engines.
ClosureResult<Exact> oracle_closure(const std::vector<Contact<Exact>>& contacts, const ContactModel& model,
                                    const TorqueFrame<Exact>& frame) {
  const WrenchSet<Exact> w = primitive_wrenches(contacts, model, frame);
  const oracle::CddHull h = oracle::cdd_convex_hull(w.wrenches);
  ClosureResult<Exact> r;
  r.rank = h.affine_rank;
  r.status = oracle::cdd_status(h);
  r.quality_squared = oracle::cdd_quality_squared(h);
  r.quality = std::sqrt(to_double(r.quality_squared));
  return r;
}

/// The point of `region` farthest (in double) from its first point, the start.
int farthest_member(const GraspObject& object, const std::vector<int>& region) {
  const auto& p = object.float_points().points;
  int best = region.front();
  double best_d = -1;
  for (int i : region) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (p[i][k] - p[region.front()][k]) * (p[i][k] - p[region.front()][k]);
    if (d > best_d) best_d = d, best = i;
  }
  return best;
}

/// Every primitive force of `model` at contact `c` lies in the true friction cone (friction
/// mu_true) truncated at f.n' <= 1 for normals n' tilted by (almost) theta from the nominal one,
/// towards and away from each primitive and sideways. n' is a rational vector (not unit); the
/// tests are squared: f.n' >= 0, (f.n')^2 <= |n'|^2, |f|^2 |n'|^2 - (f.n')^2 <= mu^2 (f.n')^2,
/// and n' is used only when (n'.N)^2 >= cos^2(theta) |n'|^2 |N|^2 is proven with a bound above
/// cos^2(theta). Returns the number of (primitive, normal) pairs checked.
int check_tilted_normals(const Contact<Exact>& c, const ContactModel& model, double theta_degrees,
                         const Exact& mu_true) {
  const double theta = theta_degrees * M_PI / 180;
  const Exact cos2 = exact_from_double(std::cos(theta) * std::cos(theta)) + rat(1, 1000000000000L);
  const Vec3<Exact>& N = c.normal;
  const Exact N2 = squared_norm(N);
  std::array<double, 3> n{to_double(N[0]), to_double(N[1]), to_double(N[2])};
  const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (auto& x : n) x /= nl;
  const ContactPrimitives<Exact> prims = contact_primitives<Exact>(N, model);
  int checked = 0;
  for (const auto& f : prims.forces) {
    std::array<double, 3> t, side;
    const double fn = to_double(f[0]) * n[0] + to_double(f[1]) * n[1] + to_double(f[2]) * n[2];
    for (int k = 0; k < 3; ++k) t[k] = to_double(f[k]) - fn * n[k];
    const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (tl == 0) continue;
    for (auto& x : t) x /= tl;
    side = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0]};
    for (const auto& e : {t, std::array<double, 3>{-t[0], -t[1], -t[2]}, side}) {
      const double phi = theta * (1 - 1e-7);
      Vec3<Exact> np;
      for (int k = 0; k < 3; ++k) np[k] = exact_from_double(std::cos(phi) * n[k] + std::sin(phi) * e[k]);
      const Exact d = dot(np, N), n2 = squared_norm(np);
      if (sgn(d) <= 0 || d * d < cos2 * n2 * N2) continue;  // not proven inside the cone
      for (const auto& g : prims.forces) {
        const Exact h = dot(g, np);
        EXPECT_GE(sgn(h), 0);
        EXPECT_LE(h * h, n2) << "f.n' > 1 for a normal tilted within theta";
        EXPECT_LE(squared_norm(g) * n2 - h * h, mu_true * mu_true * h * h) << "outside the tilted true cone";
        ++checked;
      }
    }
  }
  return checked;
}

/// The certification check: `count` random grasps from `regions` and the grasp of the members
/// farthest from the starts, under `model` (the model the regions certify: the minimal model
/// under kappa / theta), each with exact Q^2 >= qr2 by cddlib; with dp > 0 each grasp is also
/// displaced twice (all |delta| = dp exactly, then random |delta| <= dp); with theta > 0 every
/// contact's primitives are checked against tilted normals (true friction mu_true).
void certify(const GraspObject& object, const ContactModel& model, const std::vector<std::vector<int>>& regions,
             const Exact& qr2, const Exact& dp, int count, unsigned seed, CertStats& st, double theta_degrees = 0,
             const Exact& mu_true = 0) {
  ASSERT_FALSE(regions.empty());
  for (const auto& r : regions) ASSERT_FALSE(r.empty()) << "a certified region is empty";
  std::mt19937 rng(seed);
  auto grasps = draw_grasps(object, regions, count, rng);
  std::vector<int> far;
  for (const auto& r : regions) far.push_back(farthest_member(object, r));
  if (std::set<int>(far.begin(), far.end()).size() == far.size()) grasps.push_back(far);
  ASSERT_FALSE(grasps.empty());
  std::vector<std::set<int>> bnd;
  for (const auto& r : regions) {
    const auto b = boundary_points(object, r);
    bnd.emplace_back(b.begin(), b.end());
  }
  const TorqueFrame<Exact> frame = object.torque_frame<Exact>();
  auto describe = [](const std::vector<int>& g) {
    std::ostringstream s;
    for (std::size_t i = 0; i < g.size(); ++i) s << (i ? "," : "") << g[i];
    return s.str();
  };
  for (const auto& g : grasps) {
    for (std::size_t i = 0; i < g.size(); ++i) st.boundary_contacts += bnd[i].count(g[i]) ? 1 : 0;
    const std::vector<Contact<Exact>> contacts = object.contacts<Exact>(g);
    const ClosureResult<Exact> r = oracle_closure(contacts, model, frame);
    ++st.grasps;
    if (theta_degrees > 0)
      for (const auto& c : contacts) st.tilted += check_tilted_normals(c, model, theta_degrees, mu_true);
    ASSERT_TRUE(r.force_closure()) << "grasp " << describe(g) << " from the regions is not force closure ("
                                   << to_string(r.status) << ", rank " << r.rank << ")";
    EXPECT_GE(r.quality_squared, qr2) << "grasp " << describe(g) << ": Q = " << r.quality
                                      << " < Q_r = " << std::sqrt(to_double(qr2));
    if (r.quality_squared > qr2) ++st.strict;
    if (sgn(dp) == 0) continue;
    for (int variant = 0; variant < 2; ++variant) {
      std::vector<Contact<Exact>> moved = contacts;
      for (auto& c : moved) {
        const Vec3<Exact> d = ball_displacement(dp, variant == 0, rng);
        ASSERT_LE(squared_norm(d), dp * dp);
        if (variant == 0) {
          ASSERT_EQ(squared_norm(d), dp * dp);
        }
        c.point = c.point + d;  // the normal is kept
      }
      const ClosureResult<Exact> rp = oracle_closure(moved, model, frame);
      ++st.perturbed;
      if (variant == 0) ++st.on_sphere;
      ASSERT_TRUE(rp.force_closure()) << "grasp " << describe(g) << " displaced within dp = " << to_double(dp)
                                      << " (variant " << variant << ") is not force closure";
      EXPECT_GE(rp.quality_squared, qr2) << "grasp " << describe(g) << " displaced within dp (variant "
                                         << variant << "): Q = " << rp.quality
                                         << " < Q_r = " << std::sqrt(to_double(qr2));
    }
  }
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

IcrSettings settings_for(const ContactModel& m, const std::vector<int>& start, InclusionRule rule,
                         const Exact& alpha = rat(1, 2)) {
  IcrSettings s{.model = m, .contacts = start, .alpha = alpha, .rule = rule};
  return s;
}

/// One object and model, both rules (run_paper = false: primitive only, to save time), alpha =
/// 1/2, nominal (no uncertainty).
void both_rules_case(const std::string& name, const GraspObject& object, const ContactModel& model,
                     const std::vector<int>& start, int primitive_grasps, int paper_grasps, unsigned seed,
                     std::size_t n = 4, bool run_paper = true) {
  ASSERT_EQ(start.size(), n) << name << ": no deterministic force-closure start was found";
  std::vector<std::vector<int>> prim_regions;
  for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
    if (rule == InclusionRule::paper && !run_paper) continue;
    SCOPED_TRACE(name + ", rule " + to_string(rule));
    const IcrResult<Exact> r = independent_contact_regions<Exact>(object, settings_for(model, start, rule));
    EXPECT_FALSE(r.minimal.has_value());
    EXPECT_FALSE(r.maximal.has_value());
    EXPECT_TRUE(r.nominal.certified);
    ASSERT_EQ(r.nominal.regions.size(), start.size());
    for (std::size_t i = 0; i < start.size(); ++i) {
      ASSERT_FALSE(r.nominal.regions[i].empty());
      EXPECT_EQ(r.nominal.regions[i].front(), start[i]) << "regions start with the starting contact";
    }
    EXPECT_EQ(r.qr_squared, rat(1, 4) * r.qs_squared) << "Q_r = alpha Q_s exactly";
    EXPECT_EQ(r.qs_squared, exact_closure(object, model, start).quality_squared);
    if (rule == InclusionRule::paper && !prim_regions.empty()) {
      for (std::size_t i = 0; i < start.size(); ++i)
        EXPECT_TRUE(subset(r.nominal.regions[i], prim_regions[i])) << "paper region " << i << " not in primitive";
    }
    const int count = rule == InclusionRule::primitive ? primitive_grasps : paper_grasps;
    CertStats st;
    if (count > 0) certify(object, model, r.nominal.regions, r.qr_squared, Exact(0), count, seed, st);
    bool any_boundary = false;
    for (const auto& reg : r.nominal.regions) any_boundary |= !boundary_points(object, reg).empty();
    if (any_boundary && count > 0) {
      EXPECT_GT(st.boundary_contacts, 0) << "boundary points must be among the checked contacts";
    }
    report(name + " " + to_string(rule), sizes_string(r.nominal.regions) + ", " + std::to_string(st.grasps) +
                                             " grasps certified (" + std::to_string(st.strict) + " strictly)");
    if (rule == InclusionRule::primitive) prim_regions = r.nominal.regions;
  }
}

// ---- nominal regions: three models x objects x both rules ----------------------------------

TEST(IcrCertification, BoxHardBothRules) { both_rules_case("box hard", box(), hard4(), kBoxStart, 5, 2, 101); }
TEST(IcrCertification, BoxSflBothRules) { both_rules_case("box sfl", box(), sfl4(), kBoxStart, 4, 2, 102); }
TEST(IcrCertification, BoxSfeBothRules) { both_rules_case("box sfe", box(), sfe42(), kBoxStart, 3, 1, 103); }

TEST(IcrCertification, CylinderHardBothRules) {
  both_rules_case("cylinder hard", cylinder(), hard4(), start_of(cylinder()), 5, 2, 201);
}
TEST(IcrCertification, CylinderSflBothRules) {
  both_rules_case("cylinder sfl", cylinder(), sfl4(), start_of(cylinder()), 4, 2, 202);
}
TEST(IcrCertification, CylinderSfeBothRules) {
  both_rules_case("cylinder sfe", cylinder(), sfe42(), start_of(cylinder()), 2, 1, 203);
}
TEST(IcrCertification, EllipsoidHardBothRules) {
  both_rules_case("ellipsoid hard", ellipsoid(), hard4(), start_of(ellipsoid()), 4, 1, 301);
}

TEST(IcrCertification, FandiskHardBothRules) {
  both_rules_case("fandisk hard", fandisk(), hard4(), start_of(fandisk()), 4, 1, 401);
}
TEST(IcrCertification, FandiskSflBothRules) {
  both_rules_case("fandisk sfl", fandisk(), sfl4(), start_of(fandisk()), 3, 1, 402);
}
TEST(IcrCertification, ElephantSfePrimitiveRule) {
  // rho = auto on this object: the check uses the object's own frame, as the regions do. Only the
  // primitive rule, one random grasp and the farthest one (the oracle takes ~30 s per SFE hull on
  // this mesh's long rationals); the paper rule with SFE is covered on the box and the cylinder.
  both_rules_case("elephant sfe", elephant(), sfe42(), start_of(elephant()), 1, 0, 403, 4, false);
}

TEST(IcrCertification, EllipsoidVerticesHardPrimitiveRule) {
  // Vertices as contact points: area-weighted normals (estimates, but exact rationals), the same
  // claim relative to them.
  ObjectOptions opt;
  opt.points = PointKind::vertices;
  const GraspObject object = load_object(data_file("ellipsoid.off"), opt);
  EXPECT_FALSE(object.exact_normals());
  both_rules_case("ellipsoid vertices hard", object, hard4(), find_start_grasp(object, hard4()), 4, 0, 404, 4, false);
}

// ---- the lp rule (P4.7, P4.8): larger regions, the same certificate ----------------------------

/// Rule lp against rule primitive on one setting (dp > 0: position uncertainty, the certified
/// regions are the minimal ones): lp regions contain the primitive ones; `grasps` random grasps
/// from the lp regions (boundary points included) and the farthest members are certified by
/// cddlib, and so are `grasps` grasps drawn from the points only lp admits (each region
/// restricted to them where there are some), displaced within dp when dp > 0.
void lp_case(const std::string& name, const GraspObject& object, const ContactModel& model,
             const std::vector<int>& start, const Exact& alpha, int grasps, unsigned seed, const Exact& dp = 0) {
  ASSERT_EQ(start.size(), 4u) << name << ": no deterministic force-closure start was found";
  IcrSettings sp = settings_for(model, start, InclusionRule::primitive, alpha);
  sp.uncertainty.dp = dp;
  IcrSettings sl = sp;
  sl.rule = InclusionRule::lp;
  const IcrResult<Exact> prim = independent_contact_regions<Exact>(object, sp);
  const IcrResult<Exact> lp = independent_contact_regions<Exact>(object, sl);
  const RegionSet<Exact>& cp = prim.certified();
  const RegionSet<Exact>& cl = lp.certified();
  ASSERT_TRUE(cl.certified) << cl.not_certified_reason;
  ASSERT_EQ(cl.regions.size(), start.size());
  std::vector<std::vector<int>> only(start.size());
  std::size_t lp_only = 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    ASSERT_FALSE(cl.regions[i].empty()) << cl.empty_reasons[i];
    EXPECT_TRUE(subset(cp.regions[i], cl.regions[i])) << name << ": primitive region " << i << " not in lp";
    const std::set<int> in_prim(cp.regions[i].begin(), cp.regions[i].end());
    for (int p : cl.regions[i])
      if (!in_prim.count(p)) only[i].push_back(p);
    lp_only += only[i].size();
    if (only[i].empty()) only[i] = cl.regions[i];
  }
  CertStats st;
  certify(object, model, cl.regions, lp.qr_squared, dp, grasps, seed, st);
  certify(object, model, only, lp.qr_squared, dp, grasps, seed + 1, st);
  if (sgn(dp) > 0) {
    EXPECT_GT(st.on_sphere, 0);
  }
  report(name + " lp", "primitive " + sizes_string(cp.regions) + ", lp " + sizes_string(cl.regions) + ", " +
                           std::to_string(lp_only) + " points only lp admits, " + std::to_string(st.grasps) +
                           " grasps certified (" + std::to_string(st.perturbed) + " displaced)");
}

TEST(IcrCertification, LpRuleBoxHard) { lp_case("box hard", box(), hard4(), kBoxStart, rat(1, 2), 4, 111); }
TEST(IcrCertification, LpRuleBoxSfl) { lp_case("box sfl", box(), sfl4(), kBoxStart, rat(1, 3), 3, 112); }
TEST(IcrCertification, LpRuleCylinderSfe) {
  lp_case("cylinder sfe", cylinder(), sfe42(), start_of(cylinder()), rat(1, 2), 2, 113);
}
TEST(IcrCertification, LpRuleFandiskHard) {
  lp_case("fandisk hard", fandisk(), hard4(), start_of(fandisk()), rat(1, 2), 3, 114);
}
TEST(IcrCertification, LpRuleFandiskSfl) { lp_case("fandisk sfl", fandisk(), sfl4(), start_of(fandisk()), rat(1, 3), 2, 115); }
TEST(IcrCertification, LpRulePositionUncertaintyBoxHard) {
  lp_case("box hard dp=1/100", box(), hard4(), kBoxStart, rat(1, 3), 3, 116, rat(1, 100));
}
TEST(IcrCertification, LpRulePositionUncertaintyFandiskHard) {
  lp_case("fandisk hard dp=1/200", fandisk(), hard4(), start_of(fandisk()), rat(1, 3), 2, 117, rat(1, 200));
}

// ---- task wrench spaces (P4.9): T inside the hull of every grasp from the regions ----------------

/// Whether T lies in the hull of the grasp's wrenches, decided on cddlib's hull with code written
/// here: every vertex below every facet (polytope), or b - a.c >= 0 and (b - a.c)^2 >= a^T M a.
bool task_inside_oracle(const oracle::CddHull& h, const TaskWrenchSpace& t) {
  if (h.affine_rank != 6) return false;
  for (const auto& f : h.facets) {
    if (t.kind == TaskKind::polytope) {
      for (const auto& v : t.vertices)
        if (dot_exact(f.normal, v) > f.offset) return false;
    } else {
      const Exact d = f.offset - dot_exact(f.normal, t.centre);
      Exact q = 0;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) q += f.normal[i] * t.matrix[i][j] * f.normal[j];
      if (sgn(d) < 0 || d * d < q) return false;
    }
  }
  return true;
}

/// T scaled by s >= 0 (vertices, or centre s c and matrix s^2 M).
TaskWrenchSpace scaled_task(TaskWrenchSpace t, const Exact& s) {
  for (auto& v : t.vertices)
    for (auto& x : v) x *= s;
  for (auto& x : t.centre) x *= s;
  for (auto& r : t.matrix)
    for (auto& x : r) x *= s * s;
  return t;
}

/// Regions for T = `shape` scaled to half its largest scale in the start hull; random grasps,
/// boundary members and the farthest members, T inside each grasp's hull by cddlib.
void task_case(const std::string& name, const GraspObject& object, const ContactModel& model,
               const std::vector<int>& start, const TaskWrenchSpace& shape, InclusionRule rule, int grasps,
               unsigned seed) {
  ASSERT_EQ(start.size(), 4u);
  const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(start), model, object.torque_frame<Exact>());
  const TaskContainment c = task_containment(convex_hull(w.wrenches), shape);
  ASSERT_TRUE(c.scale_exists && !c.scale_unbounded) << name;
  const TaskWrenchSpace t = scaled_task(shape, c.scale / 2);
  ASSERT_TRUE(task_inside_oracle(oracle::cdd_convex_hull(w.wrenches), t)) << name << ": T not in the start hull";
  IcrSettings s{.model = model, .contacts = start, .rule = rule};
  s.task = t;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(object, s);
  ASSERT_TRUE(r.nominal.certified);
  std::mt19937 rng(seed);
  auto gs = draw_grasps(object, r.nominal.regions, grasps, rng);
  std::vector<int> far;
  for (const auto& reg : r.nominal.regions) far.push_back(farthest_member(object, reg));
  if (std::set<int>(far.begin(), far.end()).size() == far.size()) gs.push_back(far);
  const TorqueFrame<Exact> frame = object.torque_frame<Exact>();
  for (const auto& g : gs) {
    const WrenchSet<Exact> wg = primitive_wrenches(object.contacts<Exact>(g), model, frame);
    EXPECT_TRUE(task_inside_oracle(oracle::cdd_convex_hull(wg.wrenches), t)) << name << ": T leaves a grasp's hull";
  }
  report(name + " task " + to_string(t.kind) + " " + to_string(rule),
         sizes_string(r.nominal.regions) + ", " + std::to_string(gs.size()) + " grasps hold T");
}

TaskWrenchSpace task_polytope() {
  // An asymmetric polytope around a point off the origin: +-e_i and a longer push along e_3.
  TaskWrenchSpace t;
  for (int i = 0; i < 6; ++i)
    for (int sgn_i : {1, -1}) {
      Wrench<Exact> v;
      for (auto& x : v) x = 0;
      v[i] = sgn_i;
      v[0] += rat(1, 5);
      t.vertices.push_back(v);
    }
  Wrench<Exact> push;
  for (auto& x : push) x = 0;
  push[2] = 3;
  t.vertices.push_back(push);
  return t;
}

TaskWrenchSpace task_ellipsoid() {
  TaskWrenchSpace t;
  t.kind = TaskKind::ellipsoid;
  for (int i = 0; i < 6; ++i) {
    t.centre[i] = i == 1 ? rat(1, 4) : Exact(0);
    for (int j = 0; j < 6; ++j) t.matrix[i][j] = i == j ? (i < 3 ? Exact(1) : rat(1, 4)) : i + j == 5 ? rat(1, 10) : Exact(0);
  }
  t.validate();
  return t;
}

TEST(IcrCertification, TaskPolytopeBoxHardAndFandisk) {
  task_case("box hard", box(), hard4(), kBoxStart, task_polytope(), InclusionRule::primitive, 4, 131);
  task_case("fandisk hard", fandisk(), hard4(), start_of(fandisk()), task_polytope(), InclusionRule::primitive, 3, 132);
  task_case("box sfl lp", box(), sfl4(), kBoxStart, task_polytope(), InclusionRule::lp, 3, 133);
}

TEST(IcrCertification, TaskEllipsoidBoxSflAndFandisk) {
  task_case("box sfl", box(), sfl4(), kBoxStart, task_ellipsoid(), InclusionRule::primitive, 3, 141);
  task_case("fandisk hard", fandisk(), hard4(), start_of(fandisk()), task_ellipsoid(), InclusionRule::primitive, 3, 142);
}

TEST(IcrCertification, TaskInsideTheBallGivesLargerRegions) {
  // T = CH(+-r e_i) lies in the ball B(0, r), so h_T(a) = r max|a_i| <= r |a| and every zone of T
  // contains the zone of Q_r = r: the regions contain the Q_r regions.
  const ContactModel m = hard4();
  const Exact qs2 = exact_closure(box(), m, kBoxStart).quality_squared;
  const Exact r = sqrt_lower(qs2 / 4, 40);
  TaskWrenchSpace t;
  for (int i = 0; i < 6; ++i)
    for (int sg : {1, -1}) {
      Wrench<Exact> v;
      for (auto& x : v) x = 0;
      v[i] = sg * r;
      t.vertices.push_back(v);
    }
  IcrSettings sq{.model = m, .contacts = kBoxStart, .qr = r};
  IcrSettings st{.model = m, .contacts = kBoxStart};
  st.task = t;
  const auto ball = independent_contact_regions<Exact>(box(), sq);
  const auto task = independent_contact_regions<Exact>(box(), st);
  for (std::size_t i = 0; i < kBoxStart.size(); ++i)
    EXPECT_TRUE(subset(ball.nominal.regions[i], task.nominal.regions[i])) << "region " << i;
  report("box hard cross-polytope task vs ball", sizes_string(task.nominal.regions) + " vs " + sizes_string(ball.nominal.regions));
}

TEST(IcrSettingsErrors, TaskWrenchSpaceErrors) {
  IcrSettings s{.model = hard4(), .contacts = kBoxStart, .alpha = rat(1, 2)};
  s.task = task_polytope();
  EXPECT_THROW(independent_contact_regions<Exact>(box(), s), InputError) << "alpha and a task set together";
  s.alpha.reset();
  EXPECT_THROW(independent_contact_regions<Exact>(box(), s), InputError) << "a task set larger than the start hull";
}

// ---- paper regions larger than the start: six hard contacts with little friction ---------------

TEST(IcrCertification, SixContactsNonTrivialPaperRegions) {
  const ContactModel m = ContactModel::hard(rat(1, 5), 3);
  const std::vector<int> box_start = find_nontrivial_paper_grasp(box(), m, 6, rat(1, 2), 3);
  both_rules_case("box hard n=6 mu=1/5 m=3", box(), m, box_start, 4, 4, 451, 6);
  const std::vector<int> ell_start = find_nontrivial_paper_grasp(ellipsoid(), m, 6, rat(1, 2), 2);
  both_rules_case("ellipsoid hard n=6 mu=1/5 m=3", ellipsoid(), m, ell_start, 3, 3, 452, 6);
}

// ---- the checker itself can fail: regions grown for a small Q_r do not certify a large one -------

TEST(IcrCertification, CheckerRejectsRegionsOfALowerQuality) {
  const ContactModel m = hard4();
  const IcrResult<Exact> loose =
      independent_contact_regions<Exact>(box(), settings_for(m, kBoxStart, InclusionRule::primitive, rat(1, 10)));
  const IcrResult<Exact> tight =
      independent_contact_regions<Exact>(box(), settings_for(m, kBoxStart, InclusionRule::primitive, rat(9, 10)));
  std::mt19937 rng(77);
  int below = 0, total = 0;
  for (const auto& g : draw_grasps(box(), loose.nominal.regions, 4, rng)) {
    const ClosureResult<Exact> r = exact_closure(box(), m, g);
    ++total;
    if (!r.force_closure() || r.quality_squared < tight.qr_squared) ++below;
  }
  EXPECT_GT(total, 0);
  EXPECT_GT(below, 0) << "grasps from the alpha = 1/10 regions should not all reach 9/10 Q_s";
}

// ---- an absolute Q_r, a given centre and rho ------------------------------------------------

TEST(IcrCertification, AbsoluteQrWithGivenCenterAndRho) {
  ObjectOptions opt;
  opt.center = Vec3<Exact>{rat(1, 20), rat(-1, 40), rat(0)};
  opt.rho = rat(3, 4);
  const GraspObject object = load_object(data_file("box.off"), opt);
  const ContactModel m = hard4();
  const ClosureResult<Exact> s0 = exact_closure(object, m, kBoxStart);
  ASSERT_TRUE(s0.force_closure());
  const Exact qr = rat(1, 20);
  ASSERT_LT(qr * qr, s0.quality_squared);
  IcrSettings s{.model = m, .contacts = kBoxStart, .qr = qr, .rule = InclusionRule::primitive};
  const IcrResult<Exact> r = independent_contact_regions<Exact>(object, s);
  EXPECT_EQ(r.qr_squared, rat(1, 400));
  EXPECT_EQ(r.qs_squared, s0.quality_squared);
  CertStats st;
  certify(object, m, r.nominal.regions, r.qr_squared, Exact(0), 5, 501, st);
  report("box hard qr=1/20 centre (1/20,-1/40,0) rho 3/4", sizes_string(r.nominal.regions));

  // Q_r = Q_s exactly is allowed (alpha = 1): every certified grasp must then reach Q_s.
  const IcrResult<Exact> r1 =
      independent_contact_regions<Exact>(object, settings_for(m, kBoxStart, InclusionRule::primitive, Exact(1)));
  EXPECT_EQ(r1.qr_squared, r1.qs_squared);
  CertStats st1;
  certify(object, m, r1.nominal.regions, r1.qr_squared, Exact(0), 2, 502, st1);
}

// ---- uncertainty ---------------------------------------------------------------------------

TEST(IcrCertification, PositionUncertaintyBoxHard) {
  const ContactModel m = hard4();
  for (InclusionRule rule : {InclusionRule::primitive, InclusionRule::paper}) {
    IcrSettings s = settings_for(m, kBoxStart, rule, rat(1, 3));
    s.uncertainty.dp = rat(1, 100);
    const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
    ASSERT_TRUE(r.minimal.has_value());
    EXPECT_FALSE(r.mu_min.has_value()) << "dp alone does not change friction";
    EXPECT_EQ(r.minimal->dp, rat(1, 100));
    EXPECT_EQ(r.minimal->mu, m.mu());
    EXPECT_TRUE(r.minimal->certified);
    EXPECT_FALSE(r.nominal.certified);
    EXPECT_EQ(&r.certified(), &*r.minimal);
    if (rule == InclusionRule::paper && r.minimal->empty()) {
      // The paper rule keeps no start that fails its zone (docs/design.md: the region is empty and
      // the output says why).
      for (std::size_t i = 0; i < r.minimal->regions.size(); ++i)
        if (r.minimal->regions[i].empty()) {
          EXPECT_NE(r.minimal->empty_reasons[i].find("position"), std::string::npos);
        }
      report("box hard dp=1/100 paper", "minimal regions " + sizes_string(r.minimal->regions));
      continue;
    }
    CertStats st;
    certify(box(), m, r.minimal->regions, r.qr_squared, s.uncertainty.dp, rule == InclusionRule::primitive ? 4 : 1,
            601, st);
    EXPECT_GT(st.on_sphere, 0);
    report("box hard dp=1/100 " + to_string(rule),
           "nominal " + sizes_string(r.nominal.regions) + ", minimal " + sizes_string(r.minimal->regions) + ", " +
               std::to_string(st.perturbed) + " displaced grasps certified");
  }
}

TEST(IcrCertification, PositionUncertaintyFandiskHard) {
  const ContactModel m = hard4();
  IcrSettings s = settings_for(m, start_of(fandisk()), InclusionRule::primitive, rat(1, 3));
  s.uncertainty.dp = rat(1, 200);
  const IcrResult<Exact> r = independent_contact_regions<Exact>(fandisk(), s);
  ASSERT_TRUE(r.minimal.has_value());
  ASSERT_FALSE(r.minimal->empty()) << r.minimal->empty_reasons.front();
  CertStats st;
  certify(fandisk(), m, r.minimal->regions, r.qr_squared, s.uncertainty.dp, 2, 602, st);
  report("fandisk hard dp=1/200", "nominal " + sizes_string(r.nominal.regions) + ", minimal " +
                                     sizes_string(r.minimal->regions));
}

TEST(IcrCertification, FrictionUncertaintyKappaBoxSfl) {
  const ContactModel m = sfl4();
  IcrSettings s = settings_for(m, kBoxStart, InclusionRule::primitive);
  s.uncertainty.kappa = rat(5, 4);
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.mu_min.has_value());
  EXPECT_EQ(*r.mu_min, rat(2, 5)) << "kappa alone: mu_min = mu / kappa exactly";
  EXPECT_FALSE(r.mu_max.has_value());
  EXPECT_FALSE(r.maximal.has_value());
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_EQ(r.minimal->mu, rat(2, 5));
  ASSERT_FALSE(r.minimal->empty());
  // The claim under kappa: every grasp from the minimal regions is good with mu_min.
  CertStats st;
  certify(box(), m.with_mu(*r.mu_min), r.minimal->regions, r.qr_squared, Exact(0), 4, 701, st);
  report("box sfl kappa=5/4", "nominal " + sizes_string(r.nominal.regions) + ", minimal " +
                                  sizes_string(r.minimal->regions));
}

TEST(IcrCertification, NormalUncertaintyThetaEllipsoidHard) {
  const ContactModel m = hard4();
  IcrSettings s = settings_for(m, start_of(ellipsoid()), InclusionRule::primitive, rat(1, 3));
  s.uncertainty.theta_degrees = 3;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(ellipsoid(), s);
  ASSERT_TRUE(r.mu_min.has_value());
  ASSERT_TRUE(r.mu_max.has_value());
  // tan(atan(1/2) - 3 deg) = 0.436163..., tan(atan(1/2) + 3 deg) = 0.567273...
  EXPECT_LT(*r.mu_min, m.mu());
  EXPECT_NEAR(to_double(*r.mu_min), 0.436163, 1e-6);
  EXPECT_NEAR(to_double(*r.mu_max), 0.567273, 1e-6);
  ASSERT_TRUE(r.minimal.has_value());
  ASSERT_TRUE(r.maximal.has_value());
  EXPECT_FALSE(r.maximal->certified);
  EXPECT_EQ(r.minimal->mu, *r.mu_min);
  EXPECT_EQ(r.maximal->mu, *r.mu_max);
  ASSERT_FALSE(r.minimal->empty());
  CertStats st;
  EXPECT_LT(r.minimal->force_scale, 1);
  certify(ellipsoid(), *minimal_model(m, s.uncertainty), r.minimal->regions, r.qr_squared, Exact(0), 3, 801, st,
          3.0, m.mu());
  EXPECT_GT(st.tilted, 100);
  report("ellipsoid hard theta=3", "nominal " + sizes_string(r.nominal.regions) + ", minimal " +
                                       sizes_string(r.minimal->regions) + ", maximal " +
                                       sizes_string(r.maximal->regions));
}

// Soft fingers under theta: the minimal regions use the force primitives only (the torsion ones
// act about the nominal normal), and are certified for every tilted normal.
TEST(IcrCertification, NormalUncertaintySoftFingerUsesForcesOnly) {
  const ContactModel m = sfe42();
  IcrSettings s = settings_for(m, kBoxStart, InclusionRule::primitive, rat(1, 3));
  s.uncertainty.theta_degrees = 2;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->certified);
  EXPECT_TRUE(r.minimal->torsion_dropped);
  const ContactModel minimal = *minimal_model(m, s.uncertainty);
  EXPECT_EQ(minimal.type(), ContactType::hard);
  EXPECT_EQ(r.minimal->force_scale, minimal.force_scale());
  ASSERT_FALSE(r.minimal->empty()) << r.minimal->empty_reasons.front();
  CertStats st;
  certify(box(), minimal, r.minimal->regions, r.qr_squared, Exact(0), 3, 811, st, 2.0, m.mu());
  EXPECT_GT(st.tilted, 100);
}

TEST(IcrCertification, CombinedUncertaintyBoxHard) {
  const ContactModel m = hard4();
  IcrSettings s = settings_for(m, kBoxStart, InclusionRule::primitive, rat(1, 4));
  s.uncertainty.kappa = rat(11, 10);
  s.uncertainty.theta_degrees = 2;
  s.uncertainty.dp = rat(1, 100);
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.mu_min.has_value());
  // mu_min <= tan(atan(mu / kappa) - theta) = tan(atan(5/11) - 2 deg) = 0.413068...
  EXPECT_LT(*r.mu_min, rat(5, 11));
  EXPECT_NEAR(to_double(*r.mu_min), 0.413068, 1e-6);
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_EQ(r.minimal->dp, rat(1, 100));
  ASSERT_FALSE(r.minimal->empty()) << r.minimal->empty_reasons.front();
  CertStats st;
  certify(box(), *minimal_model(m, s.uncertainty), r.minimal->regions, r.qr_squared, s.uncertainty.dp, 3, 901, st,
          2.0, m.mu() / s.uncertainty.kappa);
  EXPECT_GT(st.tilted, 100);
  EXPECT_GT(st.on_sphere, 0);
  report("box hard kappa=11/10 theta=2 dp=1/100", "nominal " + sizes_string(r.nominal.regions) + ", minimal " +
                                                      sizes_string(r.minimal->regions));
}

// What the regions prove (docs/design.md section 6): only the inner linearisation in a certified mode
// certifies; outer regions (every family) and float regions say why they are not certified.
TEST(IcrCertification, OnlyInnerRegionsInACertifiedModeAreCertified) {
  IcrSettings s = settings_for(hard4(), kBoxStart, InclusionRule::primitive, rat(4, 5));
  const IcrResult<Exact> inner = independent_contact_regions<Exact>(box(), s);
  EXPECT_TRUE(inner.nominal.certified);
  EXPECT_TRUE(inner.nominal.not_certified_reason.empty());
  const IcrResult<Float> fl = independent_contact_regions<Float>(box(), s);
  EXPECT_FALSE(fl.nominal.certified);
  EXPECT_NE(fl.nominal.not_certified_reason.find("float"), std::string::npos);
  s.model = ContactModel::hard(rat(1, 2), 4, Linearisation::outer);
  s.uncertainty.kappa = rat(11, 10);
  s.uncertainty.theta_degrees = 1;
  const IcrResult<Exact> outer = independent_contact_regions<Exact>(box(), s);
  for (const RegionSet<Exact>* rs : {&outer.nominal, outer.minimal ? &*outer.minimal : nullptr,
                                     outer.maximal ? &*outer.maximal : nullptr}) {
    ASSERT_NE(rs, nullptr);
    EXPECT_FALSE(rs->certified) << rs->kind;
    EXPECT_FALSE(rs->not_certified_reason.empty()) << rs->kind;
  }
  EXPECT_NE(outer.minimal->not_certified_reason.find("outer"), std::string::npos);
  EXPECT_FALSE(outer.certified().certified);
}

// ---- empty minimal regions, with the reason ---------------------------------------------------

TEST(IcrCertification, EmptyMinimalWhenKappaBreaksTheStart) {
  IcrSettings s = settings_for(hard4(), kBoxStart, InclusionRule::primitive);
  s.uncertainty.kappa = 1000;  // mu_min = 1/2000
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.mu_min.has_value());
  EXPECT_EQ(*r.mu_min, rat(1, 2000));
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->empty());
  EXPECT_FALSE(r.minimal->zones.has_value());
  ASSERT_EQ(r.minimal->regions.size(), 4u);
  ASSERT_EQ(r.minimal->empty_reasons.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(r.minimal->regions[i].empty());
    const std::string& why = r.minimal->empty_reasons[i];
    EXPECT_TRUE(why.find("not force closure") != std::string::npos || why.find("< Q_r") != std::string::npos)
        << why;
    EXPECT_NE(why.find("mu"), std::string::npos) << why;
  }
  // The certified regions are the (empty) minimal ones; the nominal ones are still reported.
  EXPECT_TRUE(r.certified().empty());
  EXPECT_FALSE(r.nominal.empty());
  // Independent confirmation: the start with mu_min really is below Q_r (or not force closure).
  const ClosureResult<Exact> c = exact_closure(box(), hard4().with_mu(*r.mu_min), kBoxStart);
  EXPECT_TRUE(!c.force_closure() || c.quality_squared < r.qr_squared);
}

TEST(IcrCertification, EmptyMinimalWhenThetaLeavesNoFriction) {
  IcrSettings s = settings_for(hard4(), kBoxStart, InclusionRule::primitive);
  s.uncertainty.theta_degrees = 27;  // atan(1/2) = 26.565 deg
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  EXPECT_FALSE(r.mu_min.has_value());
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->empty());
  for (const auto& why : r.minimal->empty_reasons) EXPECT_NE(why.find("no friction"), std::string::npos) << why;
  for (const auto& reg : r.minimal->regions) EXPECT_TRUE(reg.empty());
  EXPECT_FALSE(r.nominal.empty());
}

TEST(IcrCertification, EmptyMinimalWhenDpExceedsTheMargin) {
  // A displacement as large as the box makes every start fail the robust test.
  IcrSettings s = settings_for(hard4(), kBoxStart, InclusionRule::primitive);
  s.uncertainty.dp = 1;
  const IcrResult<Exact> r = independent_contact_regions<Exact>(box(), s);
  ASSERT_TRUE(r.minimal.has_value());
  EXPECT_TRUE(r.minimal->empty());
  bool some = false;
  for (std::size_t i = 0; i < r.minimal->regions.size(); ++i)
    if (r.minimal->regions[i].empty()) {
      some = true;
      EXPECT_NE(r.minimal->empty_reasons[i].find("position uncertainty"), std::string::npos)
          << r.minimal->empty_reasons[i];
    }
  EXPECT_TRUE(some);
}

// ---- settings errors ------------------------------------------------------------------------

TEST(IcrSettingsErrors, RejectsBadQualityAndUncertainty) {
  const ContactModel m = hard4();
  auto run = [&](IcrSettings s) { return independent_contact_regions<Exact>(box(), s); };
  EXPECT_THROW(run(settings_for(m, kBoxStart, InclusionRule::primitive, Exact(0))), InputError);
  EXPECT_THROW(run(settings_for(m, kBoxStart, InclusionRule::primitive, rat(3, 2))), InputError);
  EXPECT_THROW(run(settings_for(m, kBoxStart, InclusionRule::primitive, rat(-1, 2))), InputError);
  {
    IcrSettings s{.model = m, .contacts = kBoxStart, .qr = Exact(10), .rule = InclusionRule::primitive};  // Q_r > Q_s
    EXPECT_THROW(run(s), InputError);
    s.qr = Exact(0);
    EXPECT_THROW(run(s), InputError);
    s.alpha = rat(1, 2);  // both given
    s.qr = rat(1, 100);
    EXPECT_THROW(run(s), InputError);
    s.alpha.reset();
    s.qr.reset();  // neither given
    EXPECT_THROW(run(s), InputError);
  }
  {
    IcrSettings s = settings_for(m, kBoxStart, InclusionRule::primitive);
    s.uncertainty.kappa = rat(1, 2);
    EXPECT_THROW(run(s), InputError);
    s.uncertainty.kappa = 1;
    s.uncertainty.theta_degrees = -1;
    EXPECT_THROW(run(s), InputError);
    s.uncertainty.theta_degrees = 0;
    s.uncertainty.dp = -1;
    EXPECT_THROW(run(s), InputError);
  }
  // Not force closure: contacts on the top and +x faces, every force has f . (1, 0, 1) < 0.
  std::vector<int> top;
  for (const auto& d : std::vector<std::array<double, 3>>{{0.3, 0.2, 1}, {-0.3, 0.2, 1}, {1, 0.2, 0.1}, {1, -0.3, -0.1}})
    top.push_back(extreme_point(box(), d));
  try {
    run(settings_for(m, top, InclusionRule::primitive));
    ADD_FAILURE() << "expected GeometryError";
  } catch (const GeometryError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("not force closure"), std::string::npos) << msg;
    const ClosureResult<Exact> c = exact_closure(box(), m, top);
    EXPECT_NE(msg.find(to_string(c.status)), std::string::npos) << msg;
    EXPECT_NE(msg.find("rank " + std::to_string(c.rank)), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace certgrasp
