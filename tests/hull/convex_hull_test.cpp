// Tests of include/certgrasp/hull/convex_hull.hpp: both engines (Exact: CGAL + exact planes;
// Float: qhull) against the brute-force oracle (tests/oracle/brute_force_hull.hpp) and closed
// forms. The same bodies run in both modes where that makes sense; float is held to a tolerance
// and only on well-conditioned inputs.

#include "certgrasp/hull/convex_hull.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "certgrasp/errors.hpp"
#include "oracle/brute_force_hull.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using namespace test_support;  // Points, rat, zero6, cross_polytope, as<T>, ... (wrench_fixtures.hpp)

Exact pow2(unsigned e) {
  Exact r(1);
  mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), e);
  return r;
}

// ----------------------------------------------------------------------------------------------
// Point sets (all built exactly; converted to T where a test runs in float).

Points shifted(Points pts, const Wrench<Exact>& t) {
  for (auto& p : pts)
    for (int i = 0; i < 6; ++i) p[i] += t[i];
  return pts;
}

/// Dyadic coordinates p/q, |p| <= 16, q in {1, 2, 4, 8}: exactly representable in double.
Points random_dyadic(std::mt19937& g, int n) {
  Points pts;
  for (int k = 0; k < n; ++k) {
    Wrench<Exact> w;
    for (auto& x : w) {
      x = rat(pick(g, -16, 16), 1 << pick(g, 0, 3));
      x.canonicalize();
    }
    pts.push_back(w);
  }
  return pts;
}

/// Small integer points plus, exactly, duplicates, points inside facets (convex combinations of
/// a facet's points found by the oracle), midpoints and rational p/q perturbations.
Points random_degenerate(std::mt19937& g) {
  Points pts;
  const int base = pick(g, 8, 10);
  for (int k = 0; k < base; ++k) {
    Wrench<Exact> w;
    for (auto& x : w) x = pick(g, -3, 3);
    pts.push_back(w);
  }
  const auto hull = oracle::brute_force_hull(pts);
  const int target = pick(g, 12, 14);
  int kind = 0;
  while (static_cast<int>(pts.size()) < target) {
    Wrench<Exact> w = zero6();
    switch (kind++ % 3) {
      case 0:  // a duplicate
        w = pts[pick(g, 0, static_cast<int>(pts.size()) - 1)];
        break;
      case 1:  // inside a facet: weights 1/2, 1/4, ... on its points (exactly on the hyperplane)
        if (!hull.facets.empty()) {
          const auto& f = hull.facets[pick(g, 0, static_cast<int>(hull.facets.size()) - 1)];
          Exact weight = 1, left = 1;
          for (std::size_t j = 0; j < f.on_facet.size(); ++j) {
            weight = j + 1 < f.on_facet.size() ? Exact(left / 2) : left;
            left -= weight;
            for (int i = 0; i < 6; ++i) w[i] += weight * pts[f.on_facet[j]][i];
          }
          break;
        }
        [[fallthrough]];
      default: {  // a midpoint of two points, shifted by a small p/q in one coordinate
        const auto& a = pts[pick(g, 0, base - 1)];
        const auto& b = pts[pick(g, 0, base - 1)];
        for (int i = 0; i < 6; ++i) w[i] = (a[i] + b[i]) / 2;
        w[pick(g, 0, 5)] += rat(pick(g, -2, 2), pick(g, 1, 5));
      }
    }
    for (auto& x : w) x.canonicalize();
    pts.push_back(w);
  }
  return pts;
}

/// n points b + sum_j c_j v_j in an affine subspace of dimension dim (rational p/q coefficients
/// with q up to 7, so a double engine sees rounded, not exactly flat, points).
Points random_subspace(std::mt19937& g, int n, int dim) {
  Wrench<Exact> b;
  for (auto& x : b) x = rat(pick(g, -5, 5), pick(g, 1, 3));
  std::vector<Wrench<Exact>> dirs(dim);
  for (auto& v : dirs)
    for (auto& x : v) x = pick(g, -4, 4);
  Points pts;
  for (int k = 0; k < n; ++k) {
    Wrench<Exact> w = b;
    for (const auto& v : dirs) {
      Exact c(pick(g, -9, 9), pick(g, 1, 7));
      c.canonicalize();
      for (int i = 0; i < 6; ++i) w[i] += c * v[i];
    }
    for (auto& x : w) x.canonicalize();
    pts.push_back(w);
  }
  return pts;
}

// ----------------------------------------------------------------------------------------------
// Comparisons.

std::vector<std::string> descriptions(const ConvexHull<Exact>& h) {
  std::vector<std::string> out;
  for (const auto& f : h.facets) {
    oracle::Facet of{f.normal, f.offset, f.on_facet};
    std::sort(of.on_facet.begin(), of.on_facet.end());
    out.push_back(oracle::describe(of));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> descriptions(const oracle::Hull& h) {
  std::vector<std::string> out;
  for (const auto& f : h.facets) out.push_back(oracle::describe(f));
  std::sort(out.begin(), out.end());
  return out;
}

/// Exact engine: the same canonical hyperplanes and the same incidence sets as the oracle.
void expect_equal(const ConvexHull<Exact>& h, const oracle::Hull& o) {
  EXPECT_EQ(h.affine_rank, o.affine_rank);
  EXPECT_EQ(descriptions(h), descriptions(o));
}

struct UnitPlane {
  std::array<double, 6> normal;
  double offset;
};

UnitPlane unit_plane(const std::array<Exact, 6>& a, const Exact& b) {
  Exact n2 = 0;
  for (const auto& x : a) n2 += x * x;
  const double norm = std::sqrt(to_double(n2));
  UnitPlane u;
  for (int i = 0; i < 6; ++i) u.normal[i] = to_double(a[i]) / norm;
  u.offset = to_double(b) / norm;
  return u;
}

double distance(const UnitPlane& u, const HullFacet<double>& f) {
  double d = std::abs(u.offset - f.offset);
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(u.normal[i] - f.normal[i]));
  return d;
}

/// Float engine on a well-conditioned input: a one-to-one match of unit hyperplanes within tol,
/// each float facet's vertices among the oracle's incidence set (all of it when vertices_all).
void expect_near(const ConvexHull<double>& h, const oracle::Hull& o, double tol, bool vertices_all) {
  EXPECT_EQ(h.affine_rank, o.affine_rank);
  ASSERT_EQ(h.facets.size(), o.facets.size());
  std::vector<UnitPlane> planes;
  for (const auto& f : o.facets) planes.push_back(unit_plane(f.normal, f.offset));
  std::vector<int> used(o.facets.size(), 0);
  for (const auto& f : h.facets) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < planes.size(); ++j) {
      const double d = distance(planes[j], f);
      if (d < best_d) best_d = d, best = j;
    }
    ASSERT_LE(best_d, tol) << "a float facet matches no oracle facet";
    ++used[best];
    std::vector<int> on = f.on_facet;
    std::sort(on.begin(), on.end());
    const auto& want = o.facets[best].on_facet;
    EXPECT_TRUE(std::includes(want.begin(), want.end(), on.begin(), on.end()))
        << "float vertices not on " << oracle::describe(o.facets[best]);
    if (vertices_all) {
      EXPECT_EQ(on, want);
    }
  }
  for (std::size_t j = 0; j < used.size(); ++j)
    EXPECT_EQ(used[j], 1) << oracle::describe(o.facets[j]);
}

template <class T>
void expect_matches_oracle(const ConvexHull<T>& h, const oracle::Hull& o, bool vertices_all) {
  if constexpr (is_exact_v<T>) {
    (void)vertices_all;
    expect_equal(h, o);
  } else {
    expect_near(h, o, 1e-9, vertices_all);
  }
}

/// Mode-independent soundness: every point on the inner side of every facet, the incidence sets
/// right (exact: complete and exact; float: within 1e-9), exact facets canonical and distinct.
template <class T>
void expect_sound(const ConvexHull<T>& h, const std::vector<Wrench<T>>& pts) {
  EXPECT_EQ(h.num_points, pts.size());
  if (h.affine_rank < 6) {
    EXPECT_TRUE(h.facets.empty());
  }
  std::set<std::string> keys;
  for (const auto& f : h.facets) {
    std::vector<char> on(pts.size(), 0);
    for (int p : f.on_facet) {
      ASSERT_GE(p, 0);
      ASSERT_LT(p, static_cast<int>(pts.size()));
      on[p] = 1;
    }
    for (std::size_t p = 0; p < pts.size(); ++p) {
      T v = -f.offset;
      for (int i = 0; i < 6; ++i) v += f.normal[i] * pts[p][i];
      if constexpr (is_exact_v<T>) {
        EXPECT_LE(v, 0) << "point " << p << " above a facet";
        EXPECT_EQ(v == 0, on[p] != 0) << "incidence of point " << p;
      } else {
        EXPECT_LE(v, 1e-9) << "point " << p << " above a facet";
        if (on[p]) {
          EXPECT_LE(std::abs(v), 1e-9) << "vertex " << p << " off its facet";
        }
      }
    }
    if constexpr (is_exact_v<T>) {
      mpz_class g = 0;
      for (const auto& a : f.normal) {
        EXPECT_EQ(a.get_den(), 1) << "non-integer normal";
        mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), a.get_num_mpz_t());
      }
      EXPECT_EQ(f.offset.get_den(), 1) << "non-integer offset";
      mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), f.offset.get_num_mpz_t());
      EXPECT_EQ(g, 1) << "normal and offset not coprime";
      EXPECT_TRUE(keys.insert(oracle::key(f.normal, f.offset)).second) << "duplicate facet";
    } else {
      double n2 = 0;
      for (double a : f.normal) n2 += a * a;
      EXPECT_NEAR(n2, 1.0, 1e-12) << "float normal not unit";
    }
  }
}

Exact abs_of(const Exact& x) { return abs(x); }
double abs_of(double x) { return std::abs(x); }

template <class T>
bool near_equal(const T& a, const T& b) {
  if constexpr (is_exact_v<T>) {
    return a == b;
  } else {
    return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(std::abs(a), std::abs(b)));
  }
}

// ----------------------------------------------------------------------------------------------

template <class T>
class ConvexHullTest : public ::testing::Test {};

struct ModeName {
  template <class T>
  static std::string GetName(int) {
    return is_exact_v<T> ? "Exact" : "Float";
  }
};

using Modes = ::testing::Types<Exact, Float>;
TYPED_TEST_SUITE(ConvexHullTest, Modes, ModeName);

TYPED_TEST(ConvexHullTest, EmptyOnePointDuplicatesAndTwoPoints) {
  using T = TypeParam;
  const std::vector<Wrench<T>> none;
  EXPECT_EQ(affine_rank<T>(none), -1);
  auto h = convex_hull<T>(none);
  EXPECT_EQ(h.affine_rank, -1);
  EXPECT_EQ(h.num_points, 0u);
  EXPECT_TRUE(h.facets.empty());

  Points one = {simplex()[6]};
  EXPECT_EQ(affine_rank<T>(as<T>(one)), 0);
  Points same(9, one[0]);
  h = convex_hull<T>(as<T>(same));
  EXPECT_EQ(h.affine_rank, 0);
  EXPECT_EQ(h.num_points, 9u);
  EXPECT_TRUE(h.facets.empty());

  Points two = same;
  two.push_back(cross_polytope()[3]);
  EXPECT_EQ(affine_rank<T>(as<T>(two)), 1);
  EXPECT_EQ(convex_hull<T>(as<T>(two)).affine_rank, 1);
}

TYPED_TEST(ConvexHullTest, CrossPolytopeHas64SignVectorFacets) {
  using T = TypeParam;
  const Points pts = cross_polytope();
  const auto h = convex_hull<T>(as<T>(pts));
  ASSERT_EQ(h.affine_rank, 6);
  ASSERT_EQ(h.facets.size(), 64u);
  expect_sound(h, as<T>(pts));
  std::set<int> sign_patterns;
  for (const auto& f : h.facets) {
    // normal = c (s_1, ..., s_6), offset = c: |normal_i| all equal to the offset.
    int pattern = 0;
    std::vector<int> expected_on;
    for (int i = 0; i < 6; ++i) {
      ASSERT_NE(sign_of(f.normal[i]), 0);
      EXPECT_TRUE(near_equal<T>(abs_of(f.normal[i]), f.offset));
      if (sign_of(f.normal[i]) > 0) {
        pattern |= 1 << i;
        expected_on.push_back(2 * i);
      } else {
        expected_on.push_back(2 * i + 1);
      }
    }
    if constexpr (is_exact_v<T>) {
      EXPECT_EQ(f.offset, 1);
    } else {
      EXPECT_NEAR(f.offset, 1 / std::sqrt(6.0), 1e-12);
    }
    std::vector<int> on = f.on_facet;
    std::sort(on.begin(), on.end());
    EXPECT_EQ(on, expected_on);
    sign_patterns.insert(pattern);
  }
  EXPECT_EQ(sign_patterns.size(), 64u);
  expect_matches_oracle(h, oracle::brute_force_hull(pts), true);
}

TYPED_TEST(ConvexHullTest, HypercubeHas12FacetsOf32Vertices) {
  using T = TypeParam;
  const Points pts = hypercube();
  const auto h = convex_hull<T>(as<T>(pts));
  ASSERT_EQ(h.affine_rank, 6);
  ASSERT_EQ(h.facets.size(), 12u);
  expect_sound(h, as<T>(pts));
  std::set<int> seen;
  for (const auto& f : h.facets) {
    int axis = -1;
    for (int i = 0; i < 6; ++i) {
      if (is_exact_v<T> ? sign_of(f.normal[i]) != 0 : std::abs(to_double(f.normal[i])) > 1e-12) {
        EXPECT_EQ(axis, -1) << "normal not along an axis";
        axis = i;
      }
    }
    ASSERT_GE(axis, 0);
    const int s = sign_of(f.normal[axis]);
    EXPECT_TRUE(near_equal<T>(abs_of(f.normal[axis]), f.offset));
    if constexpr (is_exact_v<T>) {
      EXPECT_EQ(f.offset, 1);
    } else {
      EXPECT_NEAR(f.offset, 1.0, 1e-12);
    }
    std::vector<int> expected_on;
    for (int m = 0; m < 64; ++m)
      if (((m >> axis & 1) ? 1 : -1) == s) expected_on.push_back(m);
    std::vector<int> on = f.on_facet;
    std::sort(on.begin(), on.end());
    EXPECT_EQ(on, expected_on);
    seen.insert(2 * axis + (s > 0));
  }
  EXPECT_EQ(seen.size(), 12u);
}

TYPED_TEST(ConvexHullTest, SimplexHasSevenFacets) {
  using T = TypeParam;
  const Points pts = simplex();
  const auto h = convex_hull<T>(as<T>(pts));
  ASSERT_EQ(h.facets.size(), 7u);
  expect_sound(h, as<T>(pts));
  const auto o = oracle::brute_force_hull(pts);
  // Closed form: sum(x) <= 1 opposite -(1,..,1); sum(x) - 7 x_i <= 1 opposite e_i.
  ASSERT_EQ(o.facets.size(), 7u);
  std::set<std::string> want = {oracle::key({1, 1, 1, 1, 1, 1}, 1)};
  for (int i = 0; i < 6; ++i) {
    std::array<Exact, 6> a;
    for (auto& x : a) x = 1;
    a[i] = -6;
    want.insert(oracle::key(a, 1));
  }
  std::set<std::string> got;
  for (const auto& f : o.facets) got.insert(oracle::key(f.normal, f.offset));
  EXPECT_EQ(got, want);
  expect_matches_oracle(h, o, true);
}

TYPED_TEST(ConvexHullTest, RandomGeneralPositionSetsMatchOracle) {
  using T = TypeParam;
  int checked = 0;
  for (std::uint32_t seed = 1; checked < 12 && seed < 100; ++seed) {
    std::mt19937 g(seed);
    const Points pts = random_dyadic(g, 8 + static_cast<int>(seed % 7));  // 8..14 points
    const auto o = oracle::brute_force_hull(pts);
    if (!oracle::in_general_position(pts, o)) continue;
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(pts.size()) + " points");
    const auto h = convex_hull<T>(as<T>(pts));
    expect_sound(h, as<T>(pts));
    expect_matches_oracle(h, o, true);
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

TYPED_TEST(ConvexHullTest, RandomSetsWithDuplicatesAndPointsOnFacets) {
  using T = TypeParam;
  int with_duplicates = 0, with_fat_facets = 0;
  for (std::uint32_t seed = 101; seed <= 112; ++seed) {
    std::mt19937 g(seed);
    const Points pts = random_degenerate(g);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(pts.size()) + " points");
    const auto o = oracle::brute_force_hull(pts);
    const auto h = convex_hull<T>(as<T>(pts));
    EXPECT_EQ(h.affine_rank, o.affine_rank);
    expect_sound(h, as<T>(pts));
    // Exact: identical facet sets. Float: soundness only (these inputs are deliberately
    // degenerate; qhull's merged facets need not match).
    if constexpr (is_exact_v<T>) expect_equal(h, o);
    with_duplicates += std::set<Wrench<Exact>>(pts.begin(), pts.end()).size() < pts.size();
    with_fat_facets += std::any_of(o.facets.begin(), o.facets.end(),
                                   [](const oracle::Facet& f) { return f.on_facet.size() > 6; });
  }
  // The generator must really produce the cases this test is about.
  EXPECT_GE(with_duplicates, 10);
  EXPECT_GE(with_fat_facets, 10);
}

TYPED_TEST(ConvexHullTest, RankDeficientSetsHaveTheirRankAndNoFacets) {
  using T = TypeParam;
  std::mt19937 g(7);
  struct Case {
    int n, dim;
  };
  for (Case c : {Case{14, 5}, Case{40, 5}, Case{12, 3}, Case{30, 3}, Case{9, 1}, Case{20, 4}}) {
    const Points pts = random_subspace(g, c.n, c.dim);
    SCOPED_TRACE(std::to_string(c.n) + " points in a " + std::to_string(c.dim) + "D subspace");
    const int rank = oracle::oracle_affine_rank(pts);
    ASSERT_EQ(rank, c.dim);  // the generator's directions are independent for this seed
    EXPECT_EQ(affine_rank<T>(as<T>(pts)), rank);
    const auto h = convex_hull<T>(as<T>(pts));
    EXPECT_EQ(h.affine_rank, rank);
    EXPECT_TRUE(h.facets.empty());
    EXPECT_EQ(h.num_points, pts.size());
    if (pts.size() <= oracle::kMaxPoints) {
      EXPECT_TRUE(oracle::brute_force_hull(pts).facets.empty());
    }
  }
  // The coordinate hyperplane x_6 = 0: exactly flat in both modes.
  Points flat = hypercube();
  for (auto& p : flat) p[5] = 0;
  EXPECT_EQ(affine_rank<T>(as<T>(flat)), 5);
  EXPECT_EQ(convex_hull<T>(as<T>(flat)).affine_rank, 5);
}

TYPED_TEST(ConvexHullTest, OriginExactlyOnFourFacets) {
  using T = TypeParam;
  // Cross-polytope shifted by t = -(1/4)(1,1,1,1,0,0) (dyadic: exact in double too). A facet
  // s . x <= 1 moves to s . x <= 1 + s . t, which is 0 exactly for s = (1,1,1,1,+-1,+-1).
  Wrench<Exact> t = zero6();
  for (int i = 0; i < 4; ++i) t[i] = rat(-1, 4);
  const Points pts = shifted(cross_polytope(), t);
  const auto h = convex_hull<T>(as<T>(pts));
  ASSERT_EQ(h.facets.size(), 64u);
  expect_sound(h, as<T>(pts));
  std::set<std::string> zero_facets;
  for (const auto& f : h.facets) {
    const bool at_origin = is_exact_v<T> ? sign_of(f.offset) == 0
                                         : std::abs(to_double(f.offset)) <= 1e-12;
    if (!at_origin) {
      EXPECT_GT(to_double(f.offset), 0.1);
      continue;
    }
    std::array<Exact, 6> s;
    for (int i = 0; i < 6; ++i) s[i] = sign_of(f.normal[i]);
    zero_facets.insert(oracle::key(s, 0));
  }
  const std::set<std::string> want = {
      oracle::key({1, 1, 1, 1, 1, 1}, 0), oracle::key({1, 1, 1, 1, 1, -1}, 0),
      oracle::key({1, 1, 1, 1, -1, 1}, 0), oracle::key({1, 1, 1, 1, -1, -1}, 0)};
  EXPECT_EQ(zero_facets, want);
  expect_matches_oracle(h, oracle::brute_force_hull(pts), true);
}

// ----------------------------------------------------------------------------------------------
// Exact against float on an input too large for the oracle.

TEST(ConvexHull, FloatAgreesWithExactOnLargerGenericInput) {
  std::mt19937 g(2024);
  const Points pts = random_dyadic(g, 40);
  const auto he = convex_hull<Exact>(pts);
  ASSERT_EQ(he.affine_rank, 6);
  expect_sound(he, pts);
  bool simplicial = std::all_of(he.facets.begin(), he.facets.end(),
                                [](const HullFacet<Exact>& f) { return f.on_facet.size() == 6; });
  ASSERT_TRUE(simplicial) << "seed gives a non-generic input; pick another";
  oracle::Hull as_oracle{he.affine_rank, {}};
  for (const auto& f : he.facets) {
    oracle::Facet of{f.normal, f.offset, f.on_facet};
    std::sort(of.on_facet.begin(), of.on_facet.end());
    as_oracle.facets.push_back(of);
  }
  const auto hf = convex_hull<Float>(as<Float>(pts));
  expect_sound(hf, as<Float>(pts));
  expect_near(hf, as_oracle, 1e-9, true);
}

// ----------------------------------------------------------------------------------------------
// Where float is wrong: exactly coplanar input rounded to double (hull-engines.md).

/// 8 points exactly on the hyperplane sum(x) = 1 with thirds, fifths and sevenths as coordinates
/// (not representable in double), and the 6 points -e_i below it.
Points coplanar_thirds_fifths_sevenths() {
  Points pts;
  auto cyc = [&](std::vector<Exact> v, int shift) {
    Wrench<Exact> w = zero6();
    for (std::size_t i = 0; i < v.size(); ++i) w[(i + shift) % 6] = v[i];
    pts.push_back(w);
  };
  cyc({rat(1, 3), rat(1, 3), rat(1, 3)}, 0);
  cyc({rat(1, 3), rat(1, 3), rat(1, 3)}, 3);
  cyc({rat(1, 5), rat(1, 5), rat(1, 5), rat(1, 5), rat(1, 5)}, 1);
  cyc({rat(1, 5), rat(1, 5), rat(1, 5), rat(1, 5), rat(1, 5)}, 4);
  cyc({rat(1, 7), rat(2, 7), rat(4, 7)}, 2);
  cyc({rat(1, 7), rat(2, 7), rat(4, 7)}, 5);
  cyc({rat(3, 7), rat(1, 7), rat(3, 7)}, 1);
  cyc({rat(1, 3), rat(1, 5), rat(1, 7), rat(34, 105)}, 0);
  for (int i = 0; i < 6; ++i) {
    Wrench<Exact> w = zero6();
    w[i] = -1;
    pts.push_back(w);
  }
  return pts;
}

TEST(ConvexHull, CoplanarInputRoundedToDoubleLosesTheFacet) {
  const Points pts = coplanar_thirds_fifths_sevenths();
  ASSERT_EQ(pts.size(), 14u);
  const std::array<Exact, 6> ones = {1, 1, 1, 1, 1, 1};

  // Exact input: one facet sum(x) <= 1 carries all 8 points.
  const auto o = oracle::brute_force_hull(pts);
  const auto he = convex_hull<Exact>(pts);
  expect_equal(he, o);
  const auto big = std::find_if(o.facets.begin(), o.facets.end(), [&](const oracle::Facet& f) {
    return oracle::key(f.normal, f.offset) == oracle::key(ones, 1);
  });
  ASSERT_NE(big, o.facets.end());
  EXPECT_EQ(big->on_facet, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));

  // The same points rounded to double: no longer coplanar, the facet breaks into simplices.
  const Points r = rounded(pts);
  const auto ro = oracle::brute_force_hull(r);
  const auto hr = convex_hull<Exact>(r);
  expect_equal(hr, ro);
  EXPECT_GT(ro.facets.size(), o.facets.size());
  for (const auto& f : ro.facets) EXPECT_NE(oracle::key(f.normal, f.offset), oracle::key(ones, 1));

  // Float: record what qhull made of it (merged or not); not asserted.
  const auto hf = convex_hull<Float>(as<Float>(pts));
  ::testing::Test::RecordProperty("exact_facets", static_cast<int>(o.facets.size()));
  ::testing::Test::RecordProperty("exact_facets_of_rounded_input",
                                  static_cast<int>(ro.facets.size()));
  ::testing::Test::RecordProperty("qhull_facets", static_cast<int>(hf.facets.size()));
  expect_sound(hf, as<Float>(pts));
}

// ----------------------------------------------------------------------------------------------
// Float engine specifics.

TEST(FloatHull, NonFiniteCoordinatesThrowHullError) {
  auto pts = as<Float>(simplex());
  pts[3][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(convex_hull<Float>(pts), HullError);
  EXPECT_THROW(affine_rank<Float>(pts), HullError);
  pts[3][2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(convex_hull<Float>(pts), HullError);
}

TEST(FloatHull, RankToleranceIsRelative) {
  // A slab of relative thickness 1e-14: rank 5 in float (tolerance 1e-12), 6 exactly.
  std::mt19937 g(5);
  Points pts = random_dyadic(g, 20);
  for (std::size_t k = 0; k < pts.size(); ++k) pts[k][5] = Exact(k % 2 ? 1 : -1) / pow2(47);
  EXPECT_EQ(affine_rank<Float>(as<Float>(pts)), 5);
  EXPECT_TRUE(convex_hull<Float>(as<Float>(pts)).facets.empty());
  EXPECT_EQ(affine_rank<Exact>(pts), 6);
  // The same shape scaled by 2^40 is still rank 5 in float: the tolerance is relative.
  for (auto& p : pts)
    for (auto& x : p) x *= pow2(40);
  EXPECT_EQ(affine_rank<Float>(as<Float>(pts)), 5);
  // A relative thickness of about 1e-7 is well above the tolerance.
  for (std::size_t k = 0; k < pts.size(); ++k) pts[k][5] *= pow2(27);
  EXPECT_EQ(affine_rank<Float>(as<Float>(pts)), 6);
}

TEST(FloatHull, ConcurrentCallsGiveTheSerialResults) {
  std::vector<std::vector<Wrench<Float>>> inputs;
  for (std::uint32_t seed = 300; seed < 308; ++seed) {
    std::mt19937 g(seed);
    inputs.push_back(as<Float>(random_dyadic(g, 24)));
  }
  inputs.push_back(as<Float>(hypercube()));
  std::mt19937 g(9);
  inputs.push_back(as<Float>(random_subspace(g, 20, 5)));
  std::vector<ConvexHull<Float>> serial;
  for (const auto& in : inputs) serial.push_back(convex_hull<Float>(in));

  constexpr int kThreads = 4, kRounds = 5;
  std::vector<std::vector<ConvexHull<Float>>> results(kThreads);
  std::vector<std::thread> threads;
  std::vector<std::string> errors(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      try {
        for (int r = 0; r < kRounds; ++r)
          for (std::size_t k = 0; k < inputs.size(); ++k) {
            const std::size_t i = (k + static_cast<std::size_t>(t)) % inputs.size();
            auto h = convex_hull<Float>(inputs[i]);
            if (r == kRounds - 1) {
              if (results[t].empty()) results[t].resize(inputs.size());
              results[t][i] = std::move(h);
            }
          }
      } catch (const std::exception& e) {
        errors[t] = e.what();
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(errors[t], "");
    ASSERT_EQ(results[t].size(), inputs.size());
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const auto& a = serial[i];
      const auto& b = results[t][i];
      EXPECT_EQ(a.affine_rank, b.affine_rank);
      ASSERT_EQ(a.facets.size(), b.facets.size());
      for (std::size_t f = 0; f < a.facets.size(); ++f) {
        EXPECT_EQ(a.facets[f].normal, b.facets[f].normal);
        EXPECT_EQ(a.facets[f].offset, b.facets[f].offset);
        EXPECT_EQ(a.facets[f].on_facet, b.facets[f].on_facet);
      }
    }
  }
}


// ----------------------------------------------------------------------------------------------
// Filtered engine: the same hull as the exact engine, facet for facet, on every kind of input,
// whether the double hull was certified or the exact engine had to rebuild it.

void expect_identical(const ConvexHull<Exact>& filtered, const ConvexHull<Exact>& exact) {
  EXPECT_EQ(filtered.num_points, exact.num_points);
  EXPECT_EQ(filtered.affine_rank, exact.affine_rank);
  ASSERT_EQ(filtered.facets.size(), exact.facets.size());
  for (std::size_t k = 0; k < exact.facets.size(); ++k) {
    SCOPED_TRACE("facet " + std::to_string(k));
    for (int i = 0; i < 6; ++i) EXPECT_EQ(filtered.facets[k].normal[i], exact.facets[k].normal[i]);
    EXPECT_EQ(filtered.facets[k].offset, exact.facets[k].offset);
    EXPECT_EQ(filtered.facets[k].on_facet, exact.facets[k].on_facet);
  }
}

/// Runs both engines; returns the filter's counts.
FilterStats expect_filtered_equals_exact(const Points& pts) {
  FilterStats stats;
  const ConvexHull<Exact> f = filtered_convex_hull(pts, &stats);
  expect_identical(f, convex_hull<Exact>(pts));
  EXPECT_EQ(stats.hulls, 1u);
  return stats;
}

TEST(FilteredHull, ClosedFormPolytopesAreCertifiedFromDouble) {
  for (const Points& pts : {cross_polytope(), hypercube(), simplex()}) {
    const FilterStats s = expect_filtered_equals_exact(pts);
    EXPECT_EQ(s.hull_fallbacks, 0u) << s.hull_fallback_reason;
  }
}

TEST(FilteredHull, RandomGeneralPositionSets) {
  std::size_t fallbacks = 0;
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    std::mt19937 g(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    fallbacks += expect_filtered_equals_exact(random_dyadic(g, pick(g, 7, 30))).hull_fallbacks;
  }
  ::testing::Test::RecordProperty("hull_fallbacks", static_cast<int>(fallbacks));
}

TEST(FilteredHull, GeneralRationalSetsAreCertifiedFromDouble) {
  // qhull's hull of a general-position set is right, so the certificate must accept it, and its
  // facets are simplicial: each is proved in interval form (P5.9), with no side decided in
  // integers. (The integer form's side filter on these sets: BoundaryCertificate tests.)
  std::size_t fallbacks = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 g(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FilterStats s = expect_filtered_equals_exact(random_odd_denominators(g, pick(g, 7, 16)));
    EXPECT_GT(s.interval_facets, 0u);
    fallbacks += s.hull_fallbacks;
  }
  EXPECT_EQ(fallbacks, 0u);
}

TEST(FilteredHull, RandomSetsWithDuplicatesAndPointsOnFacets) {
  for (std::uint32_t seed = 100; seed < 160; ++seed) {
    std::mt19937 g(seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_filtered_equals_exact(random_degenerate(g));
  }
}

TEST(FilteredHull, RankDeficientSetsFallBackWithTheirRank) {
  for (int dim = 0; dim <= 5; ++dim) {
    std::mt19937 g(40 + dim);
    SCOPED_TRACE("dim " + std::to_string(dim));
    const FilterStats s = expect_filtered_equals_exact(random_subspace(g, 16, dim));
    EXPECT_EQ(s.hull_fallbacks, 1u);
  }
}

TEST(FilteredHull, CoplanarPointsThatDoubleCannotRepresent) {
  const FilterStats s = expect_filtered_equals_exact(coplanar_thirds_fifths_sevenths());
  EXPECT_GT(s.exact_fallbacks, 0u);
}

// Points whose doubles lie exactly on a hyperplane although the exact points do not: double
// sees coplanar points (or the wrong side), the answer must still be the exact one.
TEST(FilteredHull, SignsThatDoubleGetsWrong) {
  for (unsigned e : {60u, 80u, 200u}) {
    SCOPED_TRACE("2^-" + std::to_string(e));
    Points pts = cross_polytope();
    // On the facet x1 + ... + x6 = 1 of the cross-polytope, pushed out or in by 2^-e.
    for (int k = 0; k < 6; ++k) {
      Wrench<Exact> w = zero6();
      for (int i = 0; i < 6; ++i) w[i] = Exact(i == k ? 1 : 1, 6);
      w[k] += (k % 2 ? Exact(1) : Exact(-1)) / pow2(e);
      for (auto& x : w) x.canonicalize();
      pts.push_back(w);
    }
    const FilterStats s = expect_filtered_equals_exact(pts);
    EXPECT_GT(s.exact_fallbacks + s.hull_fallbacks, 0u);
  }
}

TEST(FilteredHull, OriginOnTheBoundaryAndShiftedPolytopes) {
  Wrench<Exact> t = zero6();
  t[0] = 1;  // the cross-polytope shifted by e_1: the origin lies on a 5-face, on 32 facets
  expect_filtered_equals_exact(shifted(cross_polytope(), t));
  t[0] = rat(1, 3);
  t[4] = rat(-2, 7);
  expect_filtered_equals_exact(shifted(hypercube(), t));
}

TEST(FilteredHull, WrenchesNearAndBeyondTheDoubleRange) {
  for (int e10 : {-300, 300, 400}) {
    SCOPED_TRACE("10^" + std::to_string(e10));
    Exact scale = 1;
    for (int k = 0; k < std::abs(e10); ++k) scale *= 10;
    if (e10 < 0) scale = 1 / scale;
    Points pts = hypercube();
    for (auto& p : pts)
      for (auto& x : p) x *= scale;
    Wrench<Exact> t = zero6();
    t[2] = scale / 3;
    expect_filtered_equals_exact(shifted(pts, t));
  }
}

// A thousand small sets with coordinates in {-1, 0, 1}: exact coplanarities, duplicates, rank
// deficiency and the origin on facets everywhere, the filter's hardest ground.
TEST(FilteredHull, AThousandSmallCoincidentSets) {
  std::mt19937 g(2026);
  FilterStats total;
  for (int k = 0; k < 1000; ++k) {
    Points pts;
    const int n = pick(g, 7, 11);
    for (int j = 0; j < n; ++j) {
      Wrench<Exact> w;
      for (auto& x : w) x = pick(g, -1, 1);
      pts.push_back(w);
    }
    SCOPED_TRACE("set " + std::to_string(k));
    total += expect_filtered_equals_exact(pts);
    if (::testing::Test::HasFailure()) break;
  }
  ::testing::Test::RecordProperty("hull_fallbacks", static_cast<int>(total.hull_fallbacks));
  EXPECT_GT(total.hull_fallbacks, 0u);      // rank-deficient sets among them
  EXPECT_LT(total.hull_fallbacks, 1000u);   // and certified ones
}

}  // namespace
}  // namespace certgrasp
