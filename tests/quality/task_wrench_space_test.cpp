// Tests of include/certgrasp/quality/task_wrench_space.hpp: the file format and its typed errors;
// containment T ⊆ CH(W) and the largest scale against closed forms (cross-polytope hull, box and
// ball tasks) and against cddlib's exact hull (tests/oracle): every vertex of T inside every cdd
// facet, the scale recomputed here from the cdd facets and the vertices; ellipsoids against
// rational points sampled on their boundary and an exact squared support test written here.

#include "certgrasp/quality/task_wrench_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "oracle/cdd_hull.hpp"
#include "support/wrench_fixtures.hpp"

namespace certgrasp {
namespace {

using test_support::pick;
using test_support::rat;

Exact dot6x(const Wrench<Exact>& a, const Wrench<Exact>& b) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

std::string rows_text(const std::vector<Wrench<Exact>>& rows) {
  std::string s;
  for (const auto& r : rows) {
    for (int i = 0; i < 6; ++i) s += (i ? " " : "") + to_string(r[i]);
    s += "\n";
  }
  return s;
}

TaskWrenchSpace ellipsoid(const Wrench<Exact>& c, const std::array<Wrench<Exact>, 6>& m) {
  std::vector<Wrench<Exact>> rows{c};
  rows.insert(rows.end(), m.begin(), m.end());
  return parse_task_wrenches("# a task ellipsoid\nellipsoid\n" + rows_text(rows), "test");
}

std::array<Wrench<Exact>, 6> scaled_identity(const Exact& s) {
  std::array<Wrench<Exact>, 6> m{};
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) m[i][j] = 0;
    m[i][i] = s;
  }
  return m;
}

TEST(TaskWrenchSpace, ParsesPolytopesAndEllipsoids) {
  const TaskWrenchSpace p = parse_task_wrenches("# two vertices\n1 0 0 0 0 0\n0 1/2 0 0 0 -0.25\n", "p");
  EXPECT_EQ(p.kind, TaskKind::polytope);
  ASSERT_EQ(p.vertices.size(), 2u);
  EXPECT_EQ(p.vertices[1][5], rat(-1, 4));
  const TaskWrenchSpace e = ellipsoid(test_support::zero6(), scaled_identity(rat(1, 9)));
  EXPECT_EQ(e.kind, TaskKind::ellipsoid);
  EXPECT_EQ(e.matrix[3][3], rat(1, 9));
  EXPECT_EQ(to_string(TaskKind::ellipsoid), "ellipsoid");
}

TEST(TaskWrenchSpace, BadFilesGiveTypedErrors) {
  EXPECT_THROW(parse_task_wrenches("", "empty"), FileError);
  EXPECT_THROW(parse_task_wrenches("1 2 3\n", "short"), FileError);
  EXPECT_THROW(parse_task_wrenches("1 2 3 4 5 x\n", "number"), FileError);
  EXPECT_THROW(parse_task_wrenches("ellipsoid\n0 0 0 0 0 0\n1 0 0 0 0 0\n", "rows"), FileError);
  auto m = scaled_identity(Exact(1));
  m[0][1] = rat(1, 2);  // not symmetric
  try {
    ellipsoid(test_support::zero6(), m);
    ADD_FAILURE() << "a non-symmetric matrix was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("symmetric"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("M[2][1]"), std::string::npos) << e.what();
  }
  m = scaled_identity(Exact(1));
  m[4][4] = 0;  // positive semidefinite only
  try {
    ellipsoid(test_support::zero6(), m);
    ADD_FAILURE() << "a singular matrix was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("leading minor 5"), std::string::npos) << e.what();
  }
  m = scaled_identity(Exact(1));
  m[0][1] = m[1][0] = 2;  // symmetric, indefinite (minor 2 = 1 - 4 < 0)
  EXPECT_THROW(ellipsoid(test_support::zero6(), m), InputError);
  EXPECT_THROW(read_task_wrench_file("/nonexistent/task.txt"), FileError);
}

TEST(TaskWrenchSpace, ClosedFormsOnTheCrossPolytope) {
  // CH(±e_i) has the 64 facets s.x <= 1, s in {±1}^6. A box [-r, r]^6 has h(s) = 6r: contained
  // iff r <= 1/6, largest scale 1/(6r). A ball of radius r (M = r^2 I) has h(s) = r sqrt(6):
  // contained iff 6 r^2 <= 1, largest scale 1/(r sqrt(6)), irrational.
  const ConvexHull<Exact> hull = convex_hull(test_support::cross_polytope());
  ASSERT_EQ(hull.facets.size(), 64u);
  for (const Exact& r : {rat(1, 7), rat(1, 6), rat(1, 5)}) {
    std::vector<Wrench<Exact>> box;
    for (int m = 0; m < 64; ++m) {
      Wrench<Exact> v;
      for (int i = 0; i < 6; ++i) v[i] = (m >> i & 1) ? r : Exact(-r);
      box.push_back(v);
    }
    const TaskContainment c = task_containment(hull, parse_task_wrenches(rows_text(box), "box"));
    EXPECT_EQ(c.contained, r <= rat(1, 6)) << to_string(r);
    EXPECT_TRUE(c.scale_exists && c.scale_exact);
    EXPECT_EQ(c.scale, 1 / (6 * r));
    const TaskContainment b = task_containment(hull, ellipsoid(test_support::zero6(), scaled_identity(r * r)));
    EXPECT_EQ(b.contained, 6 * r * r <= 1) << to_string(r);
    ASSERT_TRUE(b.scale_exists);
    EXPECT_FALSE(b.scale_exact);
    // t_low <= 1/(r sqrt 6), i.e. 6 r^2 t_low^2 <= 1, and tight to 2^-50.
    EXPECT_LE(6 * r * r * b.scale * b.scale, 1);
    const Exact up = b.scale * (1 + Exact(1, mpz_class(1) << 50));
    EXPECT_GT(6 * r * r * up * up, 1);
  }
  // A task off the origin: the segment from (1/2, 0, ..) to (1, 0, ..): contained (h = 1 on the
  // facets with s_1 = 1), largest scale 1; shifted further, (2, 0, ..) is outside at every t >= 1/2.
  const TaskWrenchSpace seg = parse_task_wrenches("1/2 0 0 0 0 0\n1 0 0 0 0 0\n", "segment");
  const TaskContainment s = task_containment(hull, seg);
  EXPECT_TRUE(s.contained);
  EXPECT_EQ(s.scale, 1);
  const TaskContainment far = task_containment(hull, parse_task_wrenches("2 0 0 0 0 0\n", "far"));
  EXPECT_FALSE(far.contained);
  EXPECT_GE(far.violated_facet, 0);
  EXPECT_EQ(far.scale, rat(1, 2));
}

TEST(TaskWrenchSpace, PolytopesAgreeWithCddlib) {
  std::mt19937 g(7001);
  int contained = 0, not_contained = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // +-e_i scaled by random factors in [1/2, 1], and two random points: the origin inside.
    std::vector<Wrench<Exact>> w;
    for (int i = 0; i < 6; ++i)
      for (int sg : {1, -1}) {
        Wrench<Exact> p = test_support::zero6();
        p[i] = sg * rat(pick(g, 10, 20), 20);
        w.push_back(p);
      }
    for (const auto& p : test_support::random_odd_denominators(g, 2)) w.push_back(p);
    const oracle::CddHull ref = oracle::cdd_convex_hull(w);
    if (ref.affine_rank != 6) continue;
    const ConvexHull<Exact> hull = convex_hull(w);
    std::vector<Wrench<Exact>> task;
    const int nv = pick(g, 1, 5);
    for (int v = 0; v < nv; ++v) {
      Wrench<Exact> x;
      for (auto& c : x) c = rat(pick(g, -9, 9), pick(g, 25, 120));
      task.push_back(x);
    }
    const TaskContainment c = task_containment(hull, parse_task_wrenches(rows_text(task), "t"));
    bool inside = true;
    for (const auto& f : ref.facets)
      for (const auto& v : task) inside = inside && dot6x(f.normal, v) <= f.offset;
    EXPECT_EQ(c.contained, inside) << "trial " << trial;
    (inside ? contained : not_contained)++;
    // The scale from the cdd facets: the largest t >= 0 with t a.v <= b for all (facet, vertex).
    Exact lo = 0, hi = 0;
    bool has_hi = false, ok = true;
    for (const auto& f : ref.facets)
      for (const auto& v : task) {
        const Exact av = dot6x(f.normal, v);
        if (sgn(av) > 0) {
          if (!has_hi || f.offset / av < hi) hi = f.offset / av;
          has_hi = true;
        } else if (sgn(av) < 0) {
          if (f.offset / av > lo) lo = f.offset / av;
        } else if (sgn(f.offset) < 0) {
          ok = false;
        }
      }
    const bool exists = ok && (!has_hi || (sgn(hi) >= 0 && lo <= hi));
    ASSERT_EQ(c.scale_exists, exists) << "trial " << trial;
    if (exists && has_hi) {
      EXPECT_EQ(c.scale, hi) << "trial " << trial;
    }
  }
  EXPECT_GT(contained, 0);
  EXPECT_GT(not_contained, 0);
}

/// The rational point of the unit sphere in R^6 with stereographic coordinates y (inverse projection).
Wrench<Exact> sphere_point(const std::array<Exact, 5>& y) {
  Exact n2 = 0;
  for (const auto& v : y) n2 += v * v;
  Wrench<Exact> z;
  for (int i = 0; i < 5; ++i) z[i] = 2 * y[i] / (n2 + 1);
  z[5] = (n2 - 1) / (n2 + 1);
  return z;
}

Wrench<Exact> sphere_point(std::mt19937& g) {
  std::array<Exact, 5> y;
  for (auto& v : y) v = rat(pick(g, -30, 30), pick(g, 1, 12));
  return sphere_point(y);
}

/// An exact rational unit vector near the unit direction of d (stereographic coordinates
/// rounded to double, then mapped back exactly).
Wrench<Exact> sphere_point_near(const Wrench<Exact>& d) {
  double n = 0;
  for (const auto& x : d) n += to_double(x) * to_double(x);
  n = std::sqrt(n);
  const double z5 = to_double(d[5]) / n;
  std::array<Exact, 5> y;
  for (int i = 0; i < 5; ++i) y[i] = exact_from_double(to_double(d[i]) / n / (1 - z5));
  return sphere_point(y);
}

TEST(TaskWrenchSpace, EllipsoidAgainstSamplingAndAnExactSupportTest) {
  // T = {c + L z : |z| <= 1}, M = L L^T with L rational lower triangular. Boundary points c + L z
  // for rational unit z are exact points of T: when T is reported inside, every sample lies in
  // every facet; when not, the exact support test written here (b - a.c >= 0 and
  // (b - a.c)^2 >= a^T M a, with a^T M a = |L^T a|^2) fails on the reported facet, and dense
  // sampling finds a point beyond some facet when the margin is not tiny.
  const ConvexHull<Exact> hull = convex_hull(test_support::cross_polytope());
  std::mt19937 g(515);
  int inside = 0, outside = 0, sampled_out = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::array<Wrench<Exact>, 6> L{};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) L[i][j] = j < i ? rat(pick(g, -3, 3), pick(g, 20, 40)) : j == i ? rat(pick(g, 1, 9), 40) : Exact(0);
    std::array<Wrench<Exact>, 6> M{};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        M[i][j] = 0;
        for (int k = 0; k < 6; ++k) M[i][j] += L[i][k] * L[j][k];
      }
    Wrench<Exact> c;
    for (auto& x : c) x = rat(pick(g, -4, 4), 40);
    const TaskContainment r = task_containment(hull, ellipsoid(c, M));
    auto support_inside = [&](const HullFacet<Exact>& f) {
      Wrench<Exact> lta;  // L^T a
      for (int j = 0; j < 6; ++j) {
        lta[j] = 0;
        for (int i = 0; i < 6; ++i) lta[j] += L[i][j] * f.normal[i];
      }
      const Exact d = f.offset - dot6x(f.normal, c);
      return sgn(d) >= 0 && d * d >= dot6x(lta, lta);
    };
    bool exact_inside = true;
    for (const auto& f : hull.facets) exact_inside = exact_inside && support_inside(f);
    EXPECT_EQ(r.contained, exact_inside) << "trial " << trial;
    bool sample_out = false;
    for (int s = 0; s < 300; ++s) {
      const Wrench<Exact> z = sphere_point(g);
      Wrench<Exact> x = c;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j <= i; ++j) x[i] += L[i][j] * z[j];
      for (const auto& f : hull.facets) sample_out = sample_out || dot6x(f.normal, x) > f.offset;
    }
    if (r.contained) {
      EXPECT_FALSE(sample_out) << "a point of T outside CH(W) although T was reported inside";
      ++inside;
    } else {
      // The sample nearest the maximiser c + L z*, z* = L^T a / |L^T a|, of the violated facet.
      const HullFacet<Exact>& f = hull.facets[r.violated_facet];
      Wrench<Exact> lta;
      for (int j = 0; j < 6; ++j) {
        lta[j] = 0;
        for (int i = 0; i < 6; ++i) lta[j] += L[i][j] * f.normal[i];
      }
      const Wrench<Exact> z = sphere_point_near(lta);
      Wrench<Exact> x = c;
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j <= i; ++j) x[i] += L[i][j] * z[j];
      const double margin = to_double(dot6x(f.normal, c)) + std::sqrt(to_double(dot6x(lta, lta))) - to_double(f.offset);
      if (margin > 1e-9) {
        EXPECT_GT(dot6x(f.normal, x), f.offset) << "a point of T near the maximiser lies beyond the facet";
        sample_out = true;
      }
      EXPECT_FALSE(support_inside(hull.facets[r.violated_facet]));
      ++outside;
      sampled_out += sample_out;
    }
    // The scale bound: t_low T inside, checked with the exact support test on t_low c, t_low^2 M.
    ASSERT_TRUE(r.scale_exists);
    for (const auto& f : hull.facets) {
      Wrench<Exact> lta;
      for (int j = 0; j < 6; ++j) {
        lta[j] = 0;
        for (int i = 0; i < 6; ++i) lta[j] += L[i][j] * f.normal[i];
      }
      const Exact d = f.offset - r.scale * dot6x(f.normal, c);
      EXPECT_TRUE(sgn(d) >= 0 && d * d >= r.scale * r.scale * dot6x(lta, lta)) << "t_low T leaves CH(W)";
    }
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
  EXPECT_GT(sampled_out, 0) << "sampling finds points beyond a facet for some ellipsoids reported outside";
}

}  // namespace
}  // namespace certgrasp
