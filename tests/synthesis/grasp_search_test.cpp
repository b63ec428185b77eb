// Tests of include/certgrasp/synthesis/grasp_search.hpp: grasp synthesis by hill climbing.
// References computed here independently: brute force over all grasps of small meshes (float
// quality for all, exact Q^2 for the best few), and an exact check of every single neighbour
// move of a returned grasp.

#include "certgrasp/synthesis/grasp_search.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "support/temp_dir.hpp"

namespace certgrasp {
namespace {

using Clock = std::chrono::steady_clock;

std::string data(const std::string& name) { return std::string(CERTGRASP_SOURCE_DIR) + "/data/" + name; }

// ---- coarse meshes, written as OFF with round-tripping doubles

struct Tri {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
};

/// Orients every face outward (counter-clockwise seen from outside): valid for a convex mesh
/// with the origin inside.
void orient_convex(Tri& m) {
  for (auto& f : m.f) {
    const auto &a = m.v[f[0]], &b = m.v[f[1]], &c = m.v[f[2]];
    const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const std::array<double, 3> w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const std::array<double, 3> n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                                  u[0] * w[1] - u[1] * w[0]};
    const double d = n[0] * (a[0] + b[0] + c[0]) + n[1] * (a[1] + b[1] + c[1]) + n[2] * (a[2] + b[2] + c[2]);
    if (d < 0) std::swap(f[1], f[2]);
  }
}

Tri icosphere(int level) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  Tri m;
  m.v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
         {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  m.f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
         {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
         {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto normalise = [](std::array<double, 3> x) {
    const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    return std::array<double, 3>{x[0] / r, x[1] / r, x[2] / r};
  };
  for (auto& x : m.v) x = normalise(x);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto &x = m.v[a], &y = m.v[b];
      m.v.push_back(normalise({(x[0] + y[0]) / 2, (x[1] + y[1]) / 2, (x[2] + y[2]) / 2}));
      mid[key] = static_cast<int>(m.v.size()) - 1;
      return static_cast<int>(m.v.size()) - 1;
    };
    std::vector<std::array<int, 3>> faces;
    for (const auto& f : m.f) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      faces.push_back({f[0], a, c});
      faces.push_back({f[1], b, a});
      faces.push_back({f[2], c, b});
      faces.push_back({a, b, c});
    }
    m.f = std::move(faces);
  }
  orient_convex(m);
  return m;
}

/// Closed cylinder of radius 1/2 and height 2 about z with `segments` sides and cap fans.
Tri cylinder(int segments) {
  Tri m;
  const double pi = std::acos(-1.0);
  for (int z : {-1, 1})
    for (int k = 0; k < segments; ++k)
      m.v.push_back({0.5 * std::cos(2 * pi * k / segments), 0.5 * std::sin(2 * pi * k / segments),
                     static_cast<double>(z)});
  m.v.push_back({0, 0, -1});
  m.v.push_back({0, 0, 1});
  const int bottom = 2 * segments, top = 2 * segments + 1;
  for (int k = 0; k < segments; ++k) {
    const int k1 = (k + 1) % segments;
    m.f.push_back({k, k1, segments + k1});
    m.f.push_back({k, segments + k1, segments + k});
    m.f.push_back({bottom, k1, k});
    m.f.push_back({top, segments + k, segments + k1});
  }
  orient_convex(m);
  return m;
}

GraspObject object_of(const std::string& path) { return GraspObject::from_mesh(read_mesh(path)); }

/// The object of `m`, read back from an OFF file written in a scratch directory (removed here).
GraspObject object_of(const Tri& m, const std::string& name) {
  const test_support::TempDirectory scratch("certgrasp-synthesis");
  const std::string path = scratch.file(name);
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "OFF\n%zu %zu 0\n", m.v.size(), m.f.size());
  for (const auto& x : m.v) std::fprintf(f, "%.17g %.17g %.17g\n", x[0], x[1], x[2]);
  for (const auto& t : m.f) std::fprintf(f, "3 %d %d %d\n", t[0], t[1], t[2]);
  std::fclose(f);
  return object_of(path);
}

// ---- independent quality references

double float_quality(const GraspObject& obj, const ContactModel& model, const std::vector<int>& g) {
  try {
    auto w = primitive_wrenches(obj.contacts<Float>(g), model, obj.torque_frame<Float>());
    auto r = evaluate_closure(convex_hull(w.wrenches));
    return r.force_closure() ? r.quality : 0.0;
  } catch (const HullError&) {
    return 0.0;
  }
}

ClosureResult<Exact> exact_closure(const GraspObject& obj, const ContactModel& model,
                                   const std::vector<int>& g) {
  auto w = primitive_wrenches(obj.contacts<Exact>(g), model, obj.torque_frame<Exact>());
  return evaluate_closure(convex_hull(w.wrenches));
}

Exact exact_q2(const GraspObject& obj, const ContactModel& model, const std::vector<int>& g) {
  auto r = exact_closure(obj, model, g);
  return r.force_closure() ? r.quality_squared : Exact(0);
}

std::vector<int> neighbours(const GraspObject& obj, int p) {
  const auto& pts = obj.float_points();
  return {pts.neighbours.begin() + pts.neighbour_offsets[p],
          pts.neighbours.begin() + pts.neighbour_offsets[p + 1]};
}

/// Number of single neighbour moves of `g` whose exact Q^2 exceeds g's (0 = exact local
/// optimum), and how many moves were checked.
std::pair<int, int> better_neighbour_moves(const GraspObject& obj, const ContactModel& model,
                                           const std::vector<int>& g) {
  const Exact q2 = exact_q2(obj, model, g);
  int better = 0, checked = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    for (int nb : neighbours(obj, g[i])) {
      if (std::find(g.begin(), g.end(), nb) != g.end()) continue;
      std::vector<int> h = g;
      h[i] = nb;
      ++checked;
      if (exact_q2(obj, model, h) > q2) ++better;
    }
  }
  return {better, checked};
}

void for_each_combination(int n, int k, const std::function<void(const std::vector<int>&)>& f) {
  std::vector<int> c(k);
  for (int i = 0; i < k; ++i) c[i] = i;
  for (;;) {
    f(c);
    int i = k - 1;
    while (i >= 0 && c[i] == n - k + i) --i;
    if (i < 0) return;
    ++c[i];
    for (int j = i + 1; j < k; ++j) c[j] = c[j - 1] + 1;
  }
}

struct BruteForce {
  Exact best_q2 = 0;
  std::vector<std::vector<int>> best;  ///< all grasps reaching best_q2 among those checked
  std::size_t force_closure = 0;
};

/// Float quality of every grasp, then exact Q^2 of those within 1e-6 of the float maximum (and
/// at least the top 5): the exact maximum over all grasps.
BruteForce brute_force(const GraspObject& obj, const ContactModel& model, int fingers) {
  std::vector<std::pair<double, std::vector<int>>> all;
  for_each_combination(static_cast<int>(obj.num_points()), fingers,
                       [&](const std::vector<int>& c) { all.push_back({float_quality(obj, model, c), c}); });
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  BruteForce bf;
  for (const auto& a : all) bf.force_closure += a.first > 0;
  const double top = all.front().first;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (k >= 5 && all[k].first < top * (1 - 1e-6)) break;
    const Exact q2 = exact_q2(obj, model, all[k].second);
    if (q2 > bf.best_q2) bf.best_q2 = q2, bf.best.clear();
    if (q2 == bf.best_q2) bf.best.push_back(all[k].second);
  }
  return bf;
}

ContactModel hard(long p, long q, int m) { return ContactModel::hard(Exact(p, q), m); }

/// Every returned grasp is force closure exactly, its reported Q^2 is the independently
/// computed one, and no neighbour move improves it exactly.
void expect_certified_local_optima(const GraspObject& obj, const ContactModel& model,
                                   const SynthesisResult& r, int fingers) {
  ASSERT_FALSE(r.grasps.empty()) << r.message;
  for (const auto& g : r.grasps) {
    ASSERT_EQ(static_cast<int>(g.contacts.size()), fingers);
    EXPECT_TRUE(std::is_sorted(g.contacts.begin(), g.contacts.end()));
    EXPECT_EQ(std::set<int>(g.contacts.begin(), g.contacts.end()).size(), g.contacts.size());
    const auto ex = exact_closure(obj, model, g.contacts);
    EXPECT_TRUE(ex.force_closure());
    EXPECT_EQ(g.exact.status, ClosureStatus::interior);
    EXPECT_EQ(g.exact.quality_squared, ex.quality_squared);
    EXPECT_NEAR(g.float_quality, ex.quality, 1e-9 * ex.quality);
    EXPECT_TRUE(g.local_optimum_verified);
    const auto [better, checked] = better_neighbour_moves(obj, model, g.contacts);
    EXPECT_EQ(better, 0) << "a neighbour move improves the returned grasp exactly";
    EXPECT_EQ(static_cast<std::size_t>(checked), g.neighbour_moves_checked);
  }
}

// ---- validation

TEST(Synthesis, RejectsInvalidSettings) {
  const GraspObject cube = object_of(data("cube.off"));
  const ContactModel model = hard(1, 2, 4);
  auto with = [&](auto change) {
    SynthesisSettings s{.model = model, .fingers = 3};
    change(s);
    return s;
  };
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.fingers = 1; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.fingers = 13; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.restarts = 0; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.max_iterations = -1; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.best = 0; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.min_spacing = -1; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.time_budget_seconds = -1; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.time_budget_seconds = std::nan(""); })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.initial = {0, 1}; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.initial = {0, 1, 1}; })), InputError);
  EXPECT_THROW(synthesize(cube, with([](auto& s) { s.initial = {0, 1, 12}; })), InputError);
  // All 12 points is allowed (one grasp exists).
  SynthesisSettings all{.model = model, .fingers = 12};
  all.restarts = 2;
  const auto r = synthesize(cube, all);
  ASSERT_EQ(r.grasps.size(), 1u) << r.message;
  EXPECT_EQ(r.grasps[0].contacts.size(), 12u);
  EXPECT_TRUE(r.grasps[0].local_optimum_verified);  // no move possible
  EXPECT_EQ(r.grasps[0].neighbour_moves_checked, 0u);
}

// ---- brute force on small meshes

TEST(Synthesis, CubeThreeFingersReachesBruteForceOptimum) {
  const GraspObject cube = object_of(data("cube.off"));
  const ContactModel model = hard(1, 2, 4);
  const BruteForce bf = brute_force(cube, model, 3);
  ASSERT_GT(bf.force_closure, 0u);
  ASSERT_GT(bf.best_q2, 0);
  SynthesisSettings s{.model = model, .fingers = 3};
  s.restarts = 16;
  const SynthesisResult r = synthesize(cube, s);
  expect_certified_local_optima(cube, model, r, 3);
  EXPECT_EQ(r.grasps[0].exact.quality_squared, bf.best_q2)
      << "synthesized Q^2 " << to_string(r.grasps[0].exact.quality_squared) << " vs brute force "
      << to_string(bf.best_q2);
  // Single climbs: each ends at an exact local optimum (most starts are not force closure:
  // the climb must lead them there).
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SynthesisSettings one{.model = model, .fingers = 3};
    one.restarts = 1;
    one.seed = seed;
    const SynthesisResult r1 = synthesize(cube, one);
    if (r1.grasps.empty()) continue;
    ++found;
    expect_certified_local_optima(cube, model, r1, 3);
    EXPECT_LE(r1.grasps[0].exact.quality_squared, bf.best_q2);
  }
  EXPECT_GE(found, 5);
}

TEST(Synthesis, CubeFourFingersReachesBruteForceOptimum) {
  const GraspObject cube = object_of(data("cube.off"));
  const ContactModel model = hard(1, 2, 4);
  const BruteForce bf = brute_force(cube, model, 4);
  ASSERT_GT(bf.best_q2, 0);
  SynthesisSettings s{.model = model, .fingers = 4};
  s.restarts = 16;
  s.seed = 3;
  const SynthesisResult r = synthesize(cube, s);
  expect_certified_local_optima(cube, model, r, 4);
  EXPECT_EQ(r.grasps[0].exact.quality_squared, bf.best_q2)
      << "synthesized Q^2 " << to_string(r.grasps[0].exact.quality_squared) << " vs brute force "
      << to_string(bf.best_q2);
}

TEST(Synthesis, IcosahedronThreeFingersReachesBruteForceOptimum) {
  const GraspObject ico = object_of(icosphere(0), "synth_icosahedron.off");
  ASSERT_EQ(ico.num_points(), 20u);
  const ContactModel model = hard(1, 2, 4);
  const BruteForce bf = brute_force(ico, model, 3);
  ASSERT_GT(bf.best_q2, 0);
  SynthesisSettings s{.model = model, .fingers = 3};
  s.restarts = 16;
  s.seed = 11;
  const SynthesisResult r = synthesize(ico, s);
  expect_certified_local_optima(ico, model, r, 3);
  EXPECT_EQ(r.grasps[0].exact.quality_squared, bf.best_q2);
  // Every returned grasp with one restart is at most the optimum, and a local optimum.
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    SynthesisSettings one{.model = model, .fingers = 3};
    one.restarts = 1;
    one.seed = seed;
    const SynthesisResult r1 = synthesize(ico, one);
    expect_certified_local_optima(ico, model, r1, 3);
    if (!r1.grasps.empty()) EXPECT_LE(r1.grasps[0].exact.quality_squared, bf.best_q2);
  }
}

// ---- local optimality on coarse curved meshes

int hausdorff_hops(const GraspObject& obj, const std::vector<int>& a, const std::vector<int>& b) {
  auto hops_to = [&](int p, const std::vector<int>& targets) {
    std::map<int, int> dist{{p, 0}};
    std::vector<int> frontier{p};
    for (int d = 0; !frontier.empty(); ++d) {
      for (int q : frontier)
        if (std::find(targets.begin(), targets.end(), q) != targets.end()) return d;
      std::vector<int> next;
      for (int q : frontier)
        for (int nb : neighbours(obj, q))
          if (dist.emplace(nb, d + 1).second) next.push_back(nb);
      frontier = std::move(next);
    }
    return std::numeric_limits<int>::max();
  };
  int h = 0;
  for (int p : a) h = std::max(h, hops_to(p, b));
  for (int p : b) h = std::max(h, hops_to(p, a));
  return h;
}

TEST(Synthesis, IcosphereFourFingersLocalOptimaAndSpacing) {
  const GraspObject sphere = object_of(icosphere(1), "synth_icosphere1.off");
  ASSERT_EQ(sphere.num_points(), 80u);
  const ContactModel model = hard(1, 2, 4);
  SynthesisSettings s{.model = model, .fingers = 4};
  s.restarts = 6;
  s.best = 2;
  s.min_spacing = 2;
  const SynthesisResult r = synthesize(sphere, s);
  expect_certified_local_optima(sphere, model, r, 4);
  ASSERT_EQ(r.grasps.size(), 2u) << r.message;
  EXPECT_GE(r.grasps[0].exact.quality_squared, r.grasps[1].exact.quality_squared);
  EXPECT_GE(hausdorff_hops(sphere, r.grasps[0].contacts, r.grasps[1].contacts), 2);
  EXPECT_GT(r.evaluations, 0u);
  EXPECT_EQ(r.restarts_done, 6);
}

TEST(Synthesis, CylinderSoftFingerLocalOptimum) {
  const GraspObject cyl = object_of(cylinder(8), "synth_cylinder8.off");
  ASSERT_EQ(cyl.num_points(), 32u);
  const ContactModel model = ContactModel::sfl(Exact(3, 10), Exact(1, 10), 4);
  SynthesisSettings s{.model = model, .fingers = 3};
  s.restarts = 4;
  s.seed = 5;
  const SynthesisResult r = synthesize(cyl, s);
  expect_certified_local_optima(cyl, model, r, 3);
}

// ---- determinism

/// Three fingers on icosphere(1), mu = 1/2, m = 4: 3 restarts, the best 2 grasps.
SynthesisSettings three_on_sphere(std::uint64_t seed) {
  SynthesisSettings s{.model = hard(1, 2, 4), .fingers = 3};
  s.restarts = 3;
  s.seed = seed;
  s.best = 2;
  return s;
}

TEST(Synthesis, SameSeedSameResultDifferentSeedsValid) {
  const GraspObject sphere = object_of(icosphere(1), "synth_icosphere1_det.off");
  const SynthesisSettings s = three_on_sphere(42);
  const ContactModel& model = s.model;
  const SynthesisResult a = synthesize(sphere, s);
  const SynthesisResult b = synthesize(sphere, s);
  ASSERT_FALSE(a.grasps.empty()) << a.message;
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t k = 0; k < a.grasps.size(); ++k) {
    EXPECT_EQ(a.grasps[k].contacts, b.grasps[k].contacts);
    EXPECT_EQ(a.grasps[k].exact.quality_squared, b.grasps[k].exact.quality_squared);
    EXPECT_EQ(a.grasps[k].float_quality, b.grasps[k].float_quality);
    EXPECT_EQ(a.grasps[k].restart, b.grasps[k].restart);
  }
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.message, b.message);

  std::set<std::vector<int>> distinct;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SynthesisSettings t{.model = model, .fingers = 3};
    t.restarts = 1;
    t.seed = seed;
    const SynthesisResult r = synthesize(sphere, t);
    expect_certified_local_optima(sphere, model, r, 3);
    if (!r.grasps.empty()) distinct.insert(r.grasps[0].contacts);
  }
  // The starts are random: four seeds do not all climb to the same grasp.
  EXPECT_GT(distinct.size(), 1u);
}

// Float arithmetic: the same search, no exact hull; the kept grasps carry their float answers,
// which agree with an independent float evaluation, and the float check holds for every single
// neighbour move (none improves the float quality by more than the climb's tolerance). The
// exact status of the returned grasps is computed here, apart: on this sphere they are force
// closure too, but the result does not claim it.
TEST(Synthesis, FloatArithmeticKeepsFloatAnswersWithoutExactHulls) {
  const GraspObject sphere = object_of(icosphere(1), "synth_icosphere1_float.off");
  SynthesisSettings s = three_on_sphere(5);
  const ContactModel model = s.model;
  const SynthesisResult certified = synthesize(sphere, s);
  s.arithmetic = Arithmetic::floating;
  const SynthesisResult fl = synthesize(sphere, s);
  ASSERT_FALSE(fl.grasps.empty()) << fl.message;
  EXPECT_EQ(fl.exact_evaluations, 0u);
  EXPECT_GT(certified.exact_evaluations, 0u);
  EXPECT_EQ(fl.evaluations, certified.evaluations) << "the float search itself is the same";
  ASSERT_EQ(fl.grasps.size(), certified.grasps.size());
  for (std::size_t k = 0; k < fl.grasps.size(); ++k) {
    const SynthesizedGrasp& g = fl.grasps[k];
    EXPECT_EQ(g.contacts, certified.grasps[k].contacts);
    EXPECT_EQ(g.floating.status, ClosureStatus::interior);
    EXPECT_EQ(g.floating.quality, float_quality(sphere, model, g.contacts));
    EXPECT_EQ(g.float_quality, g.floating.quality);
    EXPECT_TRUE(g.local_optimum_verified);
    EXPECT_GT(g.neighbour_moves_checked, 0u);
    for (std::size_t i = 0; i < g.contacts.size(); ++i)
      for (int nb : sphere.neighbours(g.contacts[i])) {
        if (std::find(g.contacts.begin(), g.contacts.end(), nb) != g.contacts.end()) continue;
        std::vector<int> moved = g.contacts;
        moved[i] = nb;
        EXPECT_LE(float_quality(sphere, model, moved), g.float_quality * (1 + 1e-9));
      }
    EXPECT_TRUE(exact_closure(sphere, model, g.contacts).force_closure());
  }
  for (std::size_t k = 1; k < fl.grasps.size(); ++k)
    EXPECT_GE(fl.grasps[k - 1].float_quality, fl.grasps[k].float_quality);
}

/// The force-closure triple of lowest float quality among 200 random triples (empty if none).
std::vector<int> poor_start(const GraspObject& object, const ContactModel& model, unsigned seed) {
  std::vector<int> start;
  double start_q = 0;
  std::mt19937 rng(seed);
  for (int t = 0; t < 200; ++t) {
    std::vector<int> c;
    while (c.size() < 3) {
      const int p = static_cast<int>(rng() % object.num_points());
      if (std::find(c.begin(), c.end(), p) == c.end()) c.push_back(p);
    }
    const double q = float_quality(object, model, c);
    if (q > 0 && (start.empty() || q < start_q)) start = c, start_q = q;
  }
  return start;
}

// Ring moves (SynthesisSettings::move_radius): from a poor start and with only 3 accepted moves,
// single neighbour moves can take the grasp at most 3 hops (Hausdorff distance over the
// neighbour graph), ring moves of radius up to 8 at most 24; on this 1280-face sphere the ring
// climb does go farther than 3 hops, and its grasp is better than the neighbour climb's.
TEST(Synthesis, RingMovesTravelFartherInTheSameNumberOfMoves) {
  const GraspObject sphere = object_of(icosphere(3), "synth_icosphere3_rings.off");
  const ContactModel model = hard(1, 2, 4);
  const std::vector<int> start = poor_start(sphere, model, 11);
  ASSERT_FALSE(start.empty());
  SynthesisSettings s{.model = model, .fingers = 3};
  s.restarts = 1;
  s.initial = start;
  s.max_iterations = 3;
  s.verify_local_optimum = false;
  s.move_radius = 1;
  const SynthesisResult near = synthesize(sphere, s);
  s.move_radius = 8;
  const SynthesisResult far = synthesize(sphere, s);
  ASSERT_EQ(near.grasps.size(), 1u) << near.message;
  ASSERT_EQ(far.grasps.size(), 1u) << far.message;
  EXPECT_EQ(near.moves, 3u);
  EXPECT_EQ(far.moves, 3u);
  EXPECT_LE(hausdorff_hops(sphere, near.grasps[0].contacts, start), 3);
  const int travelled = hausdorff_hops(sphere, far.grasps[0].contacts, start);
  EXPECT_LE(travelled, 24);
  EXPECT_GT(travelled, 3) << "the ring climb made only neighbour moves";
  EXPECT_GT(far.grasps[0].exact.quality_squared, near.grasps[0].exact.quality_squared);
}

TEST(Synthesis, InitialGraspIsImprovedNotWorsened) {
  const GraspObject sphere = object_of(icosphere(1), "synth_icosphere1_init.off");
  const ContactModel model = hard(1, 2, 4);
  // A poor but valid start: the force-closure triple of lowest float quality among 200 random
  // triples.
  const std::vector<int> start = poor_start(sphere, model, 7);
  ASSERT_FALSE(start.empty());
  SynthesisSettings s{.model = model, .fingers = 3};
  s.restarts = 1;
  s.initial = start;
  const SynthesisResult r = synthesize(sphere, s);
  expect_certified_local_optima(sphere, model, r, 3);
  EXPECT_EQ(r.grasps[0].restart, 0);
  EXPECT_GT(r.grasps[0].exact.quality_squared, exact_q2(sphere, model, start));

  // No float climbing at all: the exact verification finds better neighbours and takes up to 4
  // of them (refinements), each strictly improving the exact Q^2.
  s.max_iterations = 0;
  const SynthesisResult e = synthesize(sphere, s);
  ASSERT_EQ(e.grasps.size(), 1u) << e.message;
  const auto& g = e.grasps[0];
  EXPECT_GE(g.refinements, 1);
  EXPECT_LE(g.refinements, 4);
  EXPECT_GT(g.exact.quality_squared, exact_q2(sphere, model, start));
  EXPECT_EQ(g.exact.quality_squared, exact_q2(sphere, model, g.contacts));
  const auto [better, checked] = better_neighbour_moves(sphere, model, g.contacts);
  EXPECT_EQ(g.local_optimum_verified, better == 0);
  EXPECT_GT(checked, 0);
  if (g.refinements < 4) EXPECT_TRUE(g.local_optimum_verified);
}

// ---- no force closure, budgets, progress

TEST(Synthesis, NoForceClosureGivesMessageQuickly) {
  const GraspObject sphere = object_of(icosphere(1), "synth_icosphere1_nofc.off");
  SynthesisSettings s{.model = hard(1, 1000, 8), .fingers = 2};
  s.restarts = 20;
  const auto t0 = Clock::now();
  const SynthesisResult r = synthesize(sphere, s);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_NE(r.message.find("no force-closure grasp"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("rank < 6"), std::string::npos) << r.message;
  EXPECT_EQ(r.restarts_done, 20);
  EXPECT_EQ(r.exact_evaluations, 0u);
  EXPECT_LT(seconds, 10.0);
}

TEST(Synthesis, TimeBudgetBoundsTheSearch) {
  const GraspObject box = object_of(data("box.off"));
  SynthesisSettings s{.model = hard(1, 2, 8), .fingers = 4};
  s.restarts = 100000;
  s.max_iterations = 100000;
  s.time_budget_seconds = 0.5;
  s.verify_local_optimum = false;
  const auto t0 = Clock::now();
  const SynthesisResult r = synthesize(box, s);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(r.budget_exhausted);
  EXPECT_LT(r.restarts_done, 100000);
  EXPECT_LT(seconds, 10.0);  // 0.5 s of search plus one exact certification
  for (const auto& g : r.grasps) EXPECT_TRUE(g.exact.force_closure());
  EXPECT_NE(r.message.find("time budget"), std::string::npos) << r.message;
}

// A budget far beyond the clock's range (1e10 s and more) never runs out: the search ends by its
// restarts, as without a budget, instead of reporting an overflowed deadline as exhausted.
TEST(Synthesis, HugeTimeBudgetIsNoLimit) {
  const GraspObject cube = object_of(data("cube.off"));
  SynthesisSettings s{.model = hard(1, 2, 4), .fingers = 3};
  s.restarts = 2;
  for (double budget : {1e10, 1e300}) {
    s.time_budget_seconds = budget;
    const SynthesisResult r = synthesize(cube, s);
    EXPECT_FALSE(r.budget_exhausted) << budget;
    EXPECT_EQ(r.restarts_done, 2) << budget;
    ASSERT_FALSE(r.grasps.empty()) << budget;
  }
}

TEST(Synthesis, ProgressIsReported) {
  const GraspObject cube = object_of(data("cube.off"));
  SynthesisSettings s{.model = hard(1, 2, 4), .fingers = 3};
  s.restarts = 4;
  std::vector<std::array<double, 3>> calls;
  const SynthesisResult r = synthesize(cube, s, [&](int restart, int iteration, double best) {
    calls.push_back({double(restart), double(iteration), best});
  });
  ASSERT_FALSE(calls.empty());
  int starts = 0;
  for (std::size_t k = 0; k < calls.size(); ++k) {
    starts += calls[k][1] == 0;
    EXPECT_GE(calls[k][0], 0);
    EXPECT_LT(calls[k][0], 4);
    if (k > 0) {
      EXPECT_GE(calls[k][0], calls[k - 1][0]);
      EXPECT_GE(calls[k][2], calls[k - 1][2]);
    }
  }
  EXPECT_GE(starts, 4);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_GE(calls.back()[2], r.grasps[0].float_quality);
  EXPECT_GT(r.grasps[0].float_quality, 0);
}

}  // namespace
}  // namespace certgrasp
