// Both certified hull engines of include/certgrasp/hull/convex_hull.hpp (convex_hull<Exact>, CGAL;
// filtered_convex_hull, qhull + exact certificate) and evaluate_closure against cddlib's exact
// double description method (tests/oracle/cdd_hull.hpp): affine rank, the facet set (normals
// and offsets), the wrenches on every facet, the closure status and Q^2. Inputs: random
// small-integer and rational sets in 6D with degenerate ones (repeated points, many points on a
// hyperplane, sets on lower flats, the origin on the boundary) and the primitive wrenches of
// grasps on the meshes in data/ with every contact model and both linearisations. Every expected
// value comes from cddlib.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/filter_stats.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "oracle/brute_force_hull.hpp"
#include "oracle/cdd_hull.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using test_support::Points;
using test_support::rat;
using test_support::zero6;
using oracle::CddHull;

int pick(std::mt19937& g, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g); }

Exact dot(const Wrench<Exact>& a, const Wrench<Exact>& b) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

std::string text(const Wrench<Exact>& w) {
  std::string s = "(";
  for (int i = 0; i < 6; ++i) s += (i ? "," : "") + w[i].get_str();
  return s + ")";
}

std::string facet_key(const Wrench<Exact>& normal, const Exact& offset) { return text(normal) + "<=" + offset.get_str(); }

std::string points_text(const Points& pts) {
  std::string s;
  for (std::size_t p = 0; p < pts.size(); ++p) s += "  " + std::to_string(p) + ": " + text(pts[p]) + "\n";
  return s;
}

/// (normal, offset) scaled by a positive rational to coprime integers, written here.
void normalise(Wrench<Exact>& normal, Exact& offset) {
  mpz_class den = 1, g = 0;
  for (auto& a : normal) mpz_lcm(den.get_mpz_t(), den.get_mpz_t(), a.get_den_mpz_t());
  mpz_lcm(den.get_mpz_t(), den.get_mpz_t(), offset.get_den_mpz_t());
  for (auto& a : normal) {
    a *= den;
    mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), a.get_num_mpz_t());
  }
  offset *= den;
  mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), offset.get_num_mpz_t());
  if (g == 0) return;
  for (auto& a : normal) a /= g;
  offset /= g;
}

/// Incidence of every cdd facet: the indices p with normal . p == offset, increasing.
std::map<std::string, std::vector<int>> cdd_incidence(const CddHull& ref, const Points& pts) {
  std::map<std::string, std::vector<int>> on;
  for (const auto& f : ref.facets) {
    auto& list = on[facet_key(f.normal, f.offset)];
    for (std::size_t p = 0; p < pts.size(); ++p)
      if (dot(f.normal, pts[p]) == f.offset) list.push_back(static_cast<int>(p));
  }
  return on;
}

/// Every difference between an engine's hull and closure result and cddlib's, one per line.
std::string differences(const ConvexHull<Exact>& hull, const ClosureResult<Exact>& closure, const Points& pts,
                        const CddHull& ref) {
  std::ostringstream d;
  if (hull.num_points != pts.size()) d << "num_points " << hull.num_points << " != " << pts.size() << "\n";
  if (hull.affine_rank != ref.affine_rank) d << "affine rank " << hull.affine_rank << ", cdd " << ref.affine_rank << "\n";

  // Facets as sets after normalisation, with the incidence recomputed from cdd's facets.
  const auto on = cdd_incidence(ref, pts);
  std::map<std::string, std::vector<int>> engine;
  for (const auto& f : hull.facets) {
    Wrench<Exact> a = f.normal;
    Exact b = f.offset;
    normalise(a, b);
    std::vector<int> inc = f.on_facet;
    std::sort(inc.begin(), inc.end());
    const std::string k = facet_key(a, b);
    if (engine.count(k)) d << "facet listed twice: " << k << "\n";
    engine[k] = inc;
  }
  for (const auto& [k, inc] : on) {
    const auto it = engine.find(k);
    if (it == engine.end()) {
      d << "missing facet " << k << "\n";
    } else if (it->second != inc) {
      d << "on_facet of " << k << ":";
      for (int p : it->second) d << " " << p;
      d << "; cdd:";
      for (int p : inc) d << " " << p;
      d << "\n";
    }
  }
  for (const auto& [k, inc] : engine)
    if (!on.count(k)) d << "extra facet " << k << "\n";

  // The library's own form: canonical already, in sort_facets order, like cdd's list.
  if (hull.facets.size() == ref.facets.size()) {
    for (std::size_t i = 0; i < ref.facets.size(); ++i) {
      if (hull.facets[i].normal != ref.facets[i].normal || hull.facets[i].offset != ref.facets[i].offset) {
        d << "facet " << i << " is " << facet_key(hull.facets[i].normal, hull.facets[i].offset) << ", cdd's is "
          << facet_key(ref.facets[i].normal, ref.facets[i].offset) << " (canonical form or order)\n";
        break;
      }
    }
  } else {
    d << hull.facets.size() << " facets, cdd " << ref.facets.size() << "\n";
  }

  const ClosureStatus want = oracle::cdd_status(ref);
  if (closure.status != want) d << "status " << to_string(closure.status) << ", cdd " << to_string(want) << "\n";
  if (closure.rank != ref.affine_rank) d << "closure rank " << closure.rank << ", cdd " << ref.affine_rank << "\n";
  const Exact q2 = oracle::cdd_quality_squared(ref);
  if (closure.quality_squared != q2) d << "Q^2 " << closure.quality_squared.get_str() << ", cdd " << q2.get_str() << "\n";
  if (closure.num_facets != ref.facets.size())
    d << "closure num_facets " << closure.num_facets << ", cdd " << ref.facets.size() << "\n";
  return d.str();
}

/// What one comparison run covered, by cdd's status.
struct Tally {
  int cases = 0;
  std::map<ClosureStatus, int> status;
  std::size_t facets = 0, max_points = 0;
  FilterStats filter;
};

/// Both engines against cddlib on one input.
void compare_engines(const std::string& name, const Points& pts, Tally& tally) {
  SCOPED_TRACE(name);
  const CddHull ref = oracle::cdd_convex_hull(pts);

  const ConvexHull<Exact> exact = convex_hull<Exact>(pts);
  const std::string de = differences(exact, evaluate_closure(exact), pts, ref);
  EXPECT_TRUE(de.empty()) << "exact engine differs from cddlib on " << name << ":\n" << de << "input:\n"
                          << points_text(pts);

  FilterStats stats;
  const ConvexHull<Exact> filtered = filtered_convex_hull(pts, &stats);
  const std::string df = differences(filtered, evaluate_closure(filtered, Arithmetic::filtered, &stats), pts, ref);
  EXPECT_TRUE(df.empty()) << "filtered engine differs from cddlib on " << name << ":\n" << df << "input:\n"
                          << points_text(pts)
                          << (stats.hull_fallback_reason.empty() ? "" : "filter fallback: " + stats.hull_fallback_reason);

  ++tally.cases;
  ++tally.status[oracle::cdd_status(ref)];
  tally.facets += ref.facets.size();
  tally.max_points = std::max(tally.max_points, pts.size());
  tally.filter += stats;
}

void record(const Tally& t) {
  ::testing::Test::RecordProperty("cases", t.cases);
  ::testing::Test::RecordProperty("facets", static_cast<int>(t.facets));
  ::testing::Test::RecordProperty("hull_fallbacks", static_cast<int>(t.filter.hull_fallbacks));
  for (const auto& [s, n] : t.status) ::testing::Test::RecordProperty(to_string(s), n);
}

// ----------------------------------------------------------------------------------------------
// Random point sets.

Exact small_rational(std::mt19937& g, int range, int max_den) {
  const int q = pick(g, 1, max_den);
  return rat(pick(g, -range * q, range * q), q);
}

Wrench<Exact> random_point(std::mt19937& g, int range, int max_den) {
  Wrench<Exact> w;
  for (auto& x : w) x = small_rational(g, range, max_den);
  return w;
}

/// A point on a . x = b where a[k] = 1: x_k solves the equation.
Wrench<Exact> point_on(std::mt19937& g, const Wrench<Exact>& a, const Exact& b, int k, int range, int max_den) {
  Wrench<Exact> w = random_point(g, range, max_den);
  w[k] = 0;
  w[k] = b - dot(a, w);
  return w;
}

/// A small-integer hyperplane a . x = b with a[k] = 1.
Wrench<Exact> random_plane(std::mt19937& g, int& k) {
  Wrench<Exact> a;
  for (auto& x : a) x = pick(g, -2, 2);
  k = pick(g, 0, 5);
  a[k] = 1;
  return a;
}

/// One random input of about n points (at least 11 for kind 6) of kind `kind` (0..8).
Points random_set(std::mt19937& g, int kind, int n) {
  const int range = pick(g, 1, 4);
  const int den = kind % 2 == 0 ? 1 : pick(g, 2, 6);
  Points pts;
  switch (kind) {
    case 0:
    case 1: {  // generic small integers / rationals, shifted so that all statuses occur
      const Wrench<Exact> shift = random_point(g, 1, 2);
      for (int i = 0; i < n; ++i) {
        Wrench<Exact> p = random_point(g, range, den);
        for (int c = 0; c < 6; ++c) p[c] += shift[c];
        pts.push_back(p);
      }
      break;
    }
    case 2:
    case 3: {  // repeated points
      const int distinct = pick(g, 7, std::max(7, n / 2));
      for (int i = 0; i < distinct; ++i) pts.push_back(random_point(g, range, den));
      while (static_cast<int>(pts.size()) < n) pts.push_back(pts[static_cast<std::size_t>(pick(g, 0, distinct - 1))]);
      std::shuffle(pts.begin(), pts.end(), g);
      break;
    }
    case 4: {  // many points on one hyperplane, a few off it (one or both sides)
      int k = 0;
      const Wrench<Exact> a = random_plane(g, k);
      const Exact b = pick(g, -2, 2);
      const int off = pick(g, 1, 3);
      for (int i = 0; i < n - off; ++i) pts.push_back(point_on(g, a, b, k, range, den));
      const bool both = pick(g, 0, 1) == 1;
      for (int i = 0; i < off; ++i) {
        Wrench<Exact> p = point_on(g, a, b, k, range, den);
        p[k] += (both && i % 2 == 1) ? -pick(g, 1, 3) : pick(g, 1, 3);
        pts.push_back(p);
      }
      std::shuffle(pts.begin(), pts.end(), g);
      break;
    }
    case 5: {  // all points on a 5-flat, or on a lower flat (rank 1..4)
      const int dim = pick(g, 0, 2) == 0 ? pick(g, 1, 4) : 5;
      const Wrench<Exact> base = random_point(g, 2, 1);
      std::vector<Wrench<Exact>> dirs;
      for (int j = 0; j < dim; ++j) dirs.push_back(random_point(g, 2, 1));
      for (int i = 0; i < n; ++i) {
        Wrench<Exact> p = base;
        for (const auto& v : dirs) {
          const Exact t = small_rational(g, range, den + 1);
          for (int c = 0; c < 6; ++c) p[c] += t * v[c];
        }
        pts.push_back(p);
      }
      break;
    }
    case 6: {  // the origin on a facet: +-v_j (j < 5) on a . x = 0 around the origin, the rest below
      int k = 0;
      const Wrench<Exact> a = random_plane(g, k);
      for (int j = 0; j < 5; ++j) {
        const Wrench<Exact> v = point_on(g, a, 0, k, range, den);
        Wrench<Exact> m;
        for (int c = 0; c < 6; ++c) m[c] = -v[c];
        pts.push_back(v);
        pts.push_back(m);
      }
      while (static_cast<int>(pts.size()) < std::max(n, 11)) {
        Wrench<Exact> p = point_on(g, a, 0, k, range, den);
        if (pick(g, 0, 2) != 0) p[k] -= pick(g, 1, 3);
        pts.push_back(p);
      }
      std::shuffle(pts.begin(), pts.end(), g);
      break;
    }
    case 7: {  // the origin is an input point, the others in an open half-space or anywhere
      const bool half = pick(g, 0, 1) == 1;
      pts.push_back(zero6());
      for (int i = 1; i < n; ++i) {
        Wrench<Exact> p = random_point(g, range, den);
        if (half && sgn(p[0]) <= 0) p[0] = -p[0] + 1;
        pts.push_back(p);
      }
      std::shuffle(pts.begin(), pts.end(), g);
      break;
    }
    default: {  // origin-symmetric pairs and a few extra points: mostly interior
      for (int i = 0; 2 * i + 1 < n; ++i) {
        const Wrench<Exact> p = random_point(g, range, den);
        Wrench<Exact> m;
        for (int c = 0; c < 6; ++c) m[c] = -p[c] + (pick(g, 0, 3) == 0 ? small_rational(g, 1, 3) : Exact(0));
        pts.push_back(p);
        pts.push_back(m);
      }
      if (static_cast<int>(pts.size()) < n) pts.push_back(random_point(g, range, den));
      break;
    }
  }
  return pts;
}

// ----------------------------------------------------------------------------------------------
// The oracle itself: closed forms and the brute-force oracle (tests/oracle/brute_force_hull.hpp).

TEST(CddOracle, MatchesClosedForms) {
  // Cross-polytope {+-e_i}: the 64 facets s . x <= 1, s in {-1, 1}^6.
  Points cross;
  for (int i = 0; i < 6; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> w = zero6();
      w[i] = s;
      cross.push_back(w);
    }
  const CddHull c = oracle::cdd_convex_hull(cross);
  EXPECT_EQ(c.affine_rank, 6);
  ASSERT_EQ(c.facets.size(), 64u);
  for (const auto& f : c.facets) {
    EXPECT_EQ(f.offset, 1);
    for (const auto& a : f.normal) EXPECT_EQ(Exact(abs(a)), 1);
  }
  EXPECT_EQ(oracle::cdd_status(c), ClosureStatus::interior);
  EXPECT_EQ(oracle::cdd_quality_squared(c), rat(1, 6));

  // Hypercube [-1, 1]^6 scaled by 1/2 and shifted by e_1 / 2: the origin on the facet -x_1 <= 0.
  Points cube;
  for (int m = 0; m < 64; ++m) {
    Wrench<Exact> w;
    for (int i = 0; i < 6; ++i) w[i] = (m >> i & 1) ? rat(1, 2) : rat(-1, 2);
    w[0] += rat(1, 2);
    cube.push_back(w);
  }
  const CddHull h = oracle::cdd_convex_hull(cube);
  EXPECT_EQ(h.affine_rank, 6);
  ASSERT_EQ(h.facets.size(), 12u);
  EXPECT_EQ(h.facets.front().normal, (Wrench<Exact>{-1, 0, 0, 0, 0, 0}));  // sorted: smallest normal first
  EXPECT_EQ(h.facets.front().offset, 0);
  EXPECT_EQ(oracle::cdd_status(h), ClosureStatus::boundary);
  EXPECT_EQ(oracle::cdd_quality_squared(h), 0);

  // The same cube shifted by 2 e_1: the origin outside.
  for (auto& p : cube) p[0] += 2;
  EXPECT_EQ(oracle::cdd_status(oracle::cdd_convex_hull(cube)), ClosureStatus::outside);

  // Flat inputs: rank and no facets.
  Points flat = cross;
  for (auto& p : flat) p[5] = 3;
  const CddHull f = oracle::cdd_convex_hull(flat);
  EXPECT_EQ(f.affine_rank, 5);
  EXPECT_TRUE(f.facets.empty());
  EXPECT_EQ(oracle::cdd_status(f), ClosureStatus::degenerate);
  EXPECT_EQ(oracle::cdd_quality_squared(f), 0);
  const CddHull one = oracle::cdd_convex_hull(Points(9, cross[3]));
  EXPECT_EQ(one.affine_rank, 0);
  EXPECT_TRUE(one.facets.empty());
  EXPECT_EQ(oracle::cdd_convex_hull({}).affine_rank, -1);
}

TEST(CddOracle, AgreesWithBruteForceOracle) {
  int full = 0;
  for (std::uint32_t seed = 1; seed <= 45; ++seed) {
    std::mt19937 g(seed);
    Points pts = random_set(g, static_cast<int>(seed % 9), pick(g, 7, 12));
    if (pts.size() > 12) pts.resize(12);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CddHull c = oracle::cdd_convex_hull(pts);
    const oracle::Hull b = oracle::brute_force_hull(pts);
    ASSERT_EQ(c.affine_rank, b.affine_rank);
    std::set<std::string> cf, bf;
    for (const auto& f : c.facets) cf.insert(facet_key(f.normal, f.offset));
    for (const auto& f : b.facets) bf.insert(facet_key(f.normal, f.offset));
    EXPECT_EQ(cf, bf);
    EXPECT_EQ(oracle::cdd_quality_squared(c), oracle::oracle_quality_squared(b));
    full += c.affine_rank == 6;
  }
  EXPECT_GE(full, 20);
}

TEST(CddOracle, ThreadSafe) {
  std::vector<Points> inputs;
  for (std::uint32_t seed = 100; seed < 116; ++seed) {
    std::mt19937 g(seed);
    inputs.push_back(random_set(g, static_cast<int>(seed % 9), pick(g, 7, 24)));
  }
  std::vector<CddHull> sequential;
  for (const auto& p : inputs) sequential.push_back(oracle::cdd_convex_hull(p));
  std::vector<CddHull> a(inputs.size()), b(inputs.size());
  std::thread t1([&] {
    for (std::size_t i = 0; i < inputs.size(); ++i) a[i] = oracle::cdd_convex_hull(inputs[i]);
  });
  std::thread t2([&] {
    for (std::size_t i = inputs.size(); i-- > 0;) b[i] = oracle::cdd_convex_hull(inputs[i]);
  });
  t1.join();
  t2.join();
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    ASSERT_EQ(a[i].facets.size(), sequential[i].facets.size());
    ASSERT_EQ(b[i].facets.size(), sequential[i].facets.size());
    for (std::size_t k = 0; k < sequential[i].facets.size(); ++k) {
      EXPECT_EQ(a[i].facets[k].normal, sequential[i].facets[k].normal);
      EXPECT_EQ(b[i].facets[k].offset, sequential[i].facets[k].offset);
    }
  }
}

// ----------------------------------------------------------------------------------------------
// The engines against cddlib.

TEST(CddOracle, EnginesMatchOnRandomSets) {
  Tally t;
  constexpr std::uint32_t kCases = 320;
  for (std::uint32_t seed = 1; seed <= kCases; ++seed) {
    std::mt19937 g(seed * 2654435761u);
    const int kind = static_cast<int>(seed % 9);
    // 7..40 points, skewed towards small sets (cddlib's cost grows fast with the facet count);
    // every 16th set has 40.
    const double u = std::uniform_real_distribution<double>(0.0, 1.0)(g);
    const int n = seed % 16 == 0 ? 40 : 7 + static_cast<int>(33 * u * u);
    compare_engines("random set, seed " + std::to_string(seed) + ", kind " + std::to_string(kind),
                    random_set(g, kind, n), t);
  }
  record(t);
  EXPECT_EQ(t.cases, static_cast<int>(kCases));
  EXPECT_EQ(t.max_points, 40u);
  // Every status occurs often (cdd's statuses).
  EXPECT_GE(t.status[ClosureStatus::interior], 40);
  EXPECT_GE(t.status[ClosureStatus::boundary], 40);
  EXPECT_GE(t.status[ClosureStatus::outside], 40);
  EXPECT_GE(t.status[ClosureStatus::degenerate], 30);
}

// ----------------------------------------------------------------------------------------------
// Grasps.

GraspObject mesh_object(const std::string& path) { return GraspObject::from_mesh(read_mesh(path)); }

/// How costly a model's grasps are for cddlib (its exact double description slows down quickly
/// with the number of primitives and the size of the rationals).
enum class Cost { cheap, medium, heavy };

struct GraspModel {
  ContactModel model;
  Cost cost;
};

/// Hard fingers with m = 4..8 cone edges, SFL with m = 3, 4, SFE with one and two latitudes per
/// hemisphere; each in the inner and the outer linearisation.
std::vector<GraspModel> grasp_models() {
  std::vector<GraspModel> models;
  for (Linearisation lin : {Linearisation::inner, Linearisation::outer}) {
    for (int m = 4; m <= 8; ++m)
      models.push_back({ContactModel::hard(rat(m + 1, 10), m, lin), m <= 5 ? Cost::cheap : Cost::medium});
    models.push_back({ContactModel::sfl(rat(3, 10), rat(1, 10), 3, lin), Cost::cheap});
    models.push_back({ContactModel::sfl(rat(1, 2), rat(1, 5), 4, lin), Cost::medium});
    models.push_back({ContactModel::sfe(rat(1, 2), rat(1, 5), 3, 1, lin), Cost::cheap});
    models.push_back({ContactModel::sfe(rat(2, 5), rat(1, 4), 4, 1, lin), Cost::cheap});
    models.push_back({ContactModel::sfe(rat(2, 5), rat(1, 4), 3, 2, lin), Cost::heavy});
  }
  return models;
}

std::string model_name(const ContactModel& m) {
  std::string s = to_string(m.type()) + " mu " + m.mu().get_str();
  if (m.type() != ContactType::hard) s += " mu_t " + m.mu_torsion().get_str();
  s += " m " + std::to_string(m.edges());
  if (m.type() == ContactType::sfe) s += " K " + std::to_string(m.latitudes());
  return s + " " + to_string(m.linearisation());
}

/// The valid point (non-zero normal) with the largest p . d, in double (a heuristic pick).
int extreme_point(const GraspObject& object, const std::array<double, 3>& d) {
  const auto& pts = object.float_points();
  int best = -1;
  double best_v = -1e300;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (is_zero(object.contact<Exact>(static_cast<int>(i)).normal)) continue;
    const double v = pts.points[i][0] * d[0] + pts.points[i][1] * d[1] + pts.points[i][2] * d[2];
    if (v > best_v) {
      best_v = v;
      best = static_cast<int>(i);
    }
  }
  return best;
}

/// n distinct contact points: even grasps uniformly at random, odd ones extreme in the
/// directions of a randomly rotated triangle (n = 3) or tetrahedron (n = 4), which often close.
std::vector<int> random_grasp(const GraspObject& object, int n, bool spread, std::mt19937& g) {
  std::vector<int> idx;
  if (spread) {
    std::normal_distribution<double> nd(0.0, 1.0);
    double q[4];
    double len = 0;
    for (double& x : q) len += (x = nd(g)) * x;
    for (double& x : q) x /= std::sqrt(len);
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    const std::vector<std::array<double, 3>> base =
        n == 4 ? std::vector<std::array<double, 3>>{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}
               : std::vector<std::array<double, 3>>{{1, 0, 0}, {-0.5, 0.8660254037844386, 0}, {-0.5, -0.8660254037844386, 0}};
    for (const auto& b : base) {
      std::array<double, 3> d{};
      for (int i = 0; i < 3; ++i) d[i] = r[i][0] * b[0] + r[i][1] * b[1] + r[i][2] * b[2];
      const int p = extreme_point(object, d);
      if (std::find(idx.begin(), idx.end(), p) == idx.end()) idx.push_back(p);
    }
  }
  const int last = static_cast<int>(object.num_points()) - 1;
  while (static_cast<int>(idx.size()) < n) {
    const int p = pick(g, 0, last);
    if (is_zero(object.contact<Exact>(static_cast<int>(p)).normal)) continue;
    if (std::find(idx.begin(), idx.end(), p) == idx.end()) idx.push_back(p);
  }
  return idx;
}

/// Grasps of `object`: for every model of cost at most `triples`, one grasp of three contacts;
/// for every model of cost at most `quadruples`, also one of four. Contacts are drawn at random
/// or spread (alternately, per model).
void compare_grasps(const std::string& mesh, const GraspObject& object, Cost triples, std::optional<Cost> quadruples,
                    std::uint32_t seed, Tally& t) {
  std::mt19937 g(seed);
  int mi = 0;
  for (const GraspModel& gm : grasp_models()) {
    for (int n : {3, 4}) {
      const std::optional<Cost> limit = n == 3 ? std::optional<Cost>(triples) : quadruples;
      if (!limit || gm.cost > *limit) continue;
      const std::vector<int> idx = random_grasp(object, n, (mi + n) % 2 == 1, g);
      std::string name = mesh + ", " + model_name(gm.model) + ", contacts";
      for (int p : idx) name += " " + std::to_string(p);
      const WrenchSet<Exact> w = primitive_wrenches(object.contacts<Exact>(idx), gm.model, object.torque_frame<Exact>());
      compare_engines(name, w.wrenches, t);
    }
    ++mi;
  }
}

TEST(CddOracle, EnginesMatchOnMeshGrasps) {
  const std::string dir = std::string(CERTGRASP_SOURCE_DIR) + "/data/";
  Tally t;
  // Axis-aligned faces (box, cube) give small rationals: every model, three and four contacts.
  compare_grasps("box.off", mesh_object(dir + "box.off"), Cost::heavy, Cost::medium, 11, t);
  compare_grasps("cube.off", mesh_object(dir + "cube.off"), Cost::heavy, Cost::medium, 12, t);
  // Curved meshes on a 2^-20 grid give large rationals: fewer and smaller grasps.
  compare_grasps("cylinder.off", mesh_object(dir + "cylinder.off"), Cost::medium, std::nullopt, 13, t);
  compare_grasps("ellipsoid.off", mesh_object(dir + "ellipsoid.off"), Cost::cheap, std::nullopt, 14, t);
  record(t);
  EXPECT_EQ(t.cases, 38 + 38 + 18 + 10);
  EXPECT_GE(t.status[ClosureStatus::interior], 15);
  EXPECT_GE(t.status[ClosureStatus::outside] + t.status[ClosureStatus::boundary], 15);
}

// A real mesh made by others (CGAL's demo data, fetched by scripts/fetch_test_data.sh).
TEST(CddOracle, EnginesMatchOnFandiskGrasps) {
  const std::string dir = CERTGRASP_TEST_DATA_DIR;
  const std::string path = dir + "/fandisk.off";
  if (!std::filesystem::exists(path)) {
    const std::string cmd = std::string("sh '") + CERTGRASP_SOURCE_DIR + "/scripts/fetch_test_data.sh' '" + dir +
                            "' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(path))
      GTEST_SKIP() << "fandisk.off is not available (scripts/fetch_test_data.sh could not fetch it)";
  }
  Tally t;
  compare_grasps("fandisk.off", mesh_object(path), Cost::cheap, std::nullopt, 29, t);
  record(t);
  EXPECT_EQ(t.cases, 10);
}

}  // namespace
}  // namespace certgrasp
