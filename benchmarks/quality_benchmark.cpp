// Grasp quality on the same wrenches by every engine, side by side: certgrasp filtered (qhull
// proposes, exact certificate), exact (CGAL dD + certificate), float (qhull, default options), and
// the peers' pipeline: bare qhull with 'Qt' or 'QJ' and the smallest facet offset.
// Scenes: 4 hard-finger contacts on a sphere, m = 8, 16, 40 edges; 4 SFE contacts, J = 8, K = 3
// (short rational coordinates); and the same models on grasps on real meshes, whose normals and
// centroid use all their digits: data/ellipsoid.off (in the repository) and elephant.off from
// Debian's libcgal-demo ($CERTGRASP_BENCH_MESH_DIR, default build/test-data, filled by
// scripts/fetch_test_data.sh). The grasps were found by `certgrasp grasp --mesh M --fingers 4 --move-radius 1
// --mu 0.5` (seed 1). Filtered quality is what `grasp_quality` runs: certified_closure.
// Run: build/benchmarks/quality_benchmark, then benchmarks/ratio_table.py (see RESULTS.md).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "hull/qhull_run.hpp"

namespace {

using namespace certgrasp;

// Four contacts in a tetrahedral arrangement on the sphere of radius sqrt(3)/2 about the
// origin, at exact rational points, inward normals -p, mu = 1/2.
std::vector<Contact<Exact>> sphere_grasp() {
  const std::array<std::array<int, 3>, 4> dirs{{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}};
  std::vector<Contact<Exact>> c;
  for (const auto& d : dirs) {
    Vec3<Exact> p{Exact(d[0], 2), Exact(d[1], 2), Exact(d[2], 2)};
    c.push_back({p, Vec3<Exact>{-p[0], -p[1], -p[2]}});
  }
  return c;
}

ContactModel scene_model(int m) {
  return m > 0 ? ContactModel::hard(Exact(1, 2), m) : ContactModel::sfe(Exact(1, 2), Exact(1, 5), 8, 3);
}

/// Synthetic scene: hard finger with m edges, or (m = 0) SFE with J = 8, K = 3, mu_e = 1/5.
WrenchSet<Exact> wrenches(int m) {
  return primitive_wrenches(sphere_grasp(), scene_model(m), TorqueFrame<Exact>{{0, 0, 0}, Exact(1)});
}

std::string mesh_path(const std::string& name) {
  if (name == "ellipsoid.off") return std::string(CERTGRASP_SOURCE_DIR) + "/data/ellipsoid.off";
  const char* dir = std::getenv("CERTGRASP_BENCH_MESH_DIR");
  return std::string(dir ? dir : "build/test-data") + "/" + name;
}

/// Mesh scene: the grasp found on the mesh, with the model of wrenches(m). Cached per scene.
const WrenchSet<Exact>& mesh_wrenches(const std::string& name, int m) {
  static std::map<std::pair<std::string, int>, WrenchSet<Exact>> cache;
  auto it = cache.find({name, m});
  if (it != cache.end()) return it->second;
  static const std::map<std::string, std::vector<int>> grasps = {{"ellipsoid.off", {1228, 1292, 2540, 2727}},
                                                                 {"elephant.off", {2804, 3280, 3970, 5455}}};
  const GraspObject object = GraspObject::from_mesh(read_mesh(mesh_path(name)));
  WrenchSet<Exact> w =
      primitive_wrenches(object.contacts<Exact>(grasps.at(name)), scene_model(m), object.torque_frame<Exact>());
  return cache.emplace(std::make_pair(name, m), std::move(w)).first->second;
}

/// Scene by argument: 0..3 the sphere (m = 8, 16, 40, SFE), 10 + k the ellipsoid, 20 + k the
/// elephant (k = 0, 1, 2: m = 8, 16, SFE).
WrenchSet<Exact> scene(int arg) {
  if (arg < 10) return wrenches(std::array<int, 4>{8, 16, 40, 0}[arg]);
  const int m = std::array<int, 3>{8, 16, 0}[arg % 10];
  return mesh_wrenches(arg < 20 ? "ellipsoid.off" : "elephant.off", m);
}

void counters(benchmark::State& state, std::size_t facets, std::size_t n) {
  state.counters["facets"] = static_cast<double>(facets);
  state.counters["wrenches"] = static_cast<double>(n);
}

void BM_QualityExact(benchmark::State& state, int m) {
  const auto w = scene(m);
  std::size_t facets = 0;
  for (auto _ : state) {
    auto r = evaluate_closure(convex_hull(w.wrenches));
    facets = r.num_facets;
    benchmark::DoNotOptimize(r.quality);
  }
  counters(state, facets, w.size());
}

void filter_counters(benchmark::State& state, const FilterStats& last) {
  // Filter failures: decisions left to rationals, and hulls the exact engine had to rebuild.
  state.counters["exact_fallbacks"] = static_cast<double>(last.exact_fallbacks);
  state.counters["filtered"] = static_cast<double>(last.filtered);
  state.counters["hull_fallbacks"] = static_cast<double>(last.hull_fallbacks);
  state.counters["exact_planes"] = static_cast<double>(last.exact_planes);
  state.counters["interval_facets"] = static_cast<double>(last.interval_facets);
}

/// A certified quality per iteration by `run(wrenches, stats)`, with the filter's counters.
template <class Run>
void certified_quality(benchmark::State& state, int m, Run run) {
  const auto w = scene(m);
  std::size_t facets = 0;
  FilterStats last;
  for (auto _ : state) {
    FilterStats stats;
    auto r = run(w, stats);
    facets = r.num_facets;
    last = stats;
    benchmark::DoNotOptimize(r.quality);
  }
  counters(state, facets, w.size());
  filter_counters(state, last);
}

/// The certified quality as grasp_quality computes it: no hull is returned (P5.9).
void BM_QualityFiltered(benchmark::State& state, int m) {
  certified_quality(state, m, [](const WrenchSet<Exact>& w, FilterStats& stats) {
    return certified_closure(w, Arithmetic::filtered, &stats);
  });
}

/// The whole certified hull (every facet's integer hyperplane), then the quality.
void BM_HullFiltered(benchmark::State& state, int m) {
  certified_quality(state, m, [](const WrenchSet<Exact>& w, FilterStats& stats) {
    return evaluate_closure(filtered_convex_hull(w.wrenches, &stats), Arithmetic::filtered, &stats);
  });
}

void BM_QualityFloat(benchmark::State& state, int m) {
  const auto w = convert_wrenches<Float>(scene(m));
  std::size_t facets = 0;
  for (auto _ : state) {
    auto r = evaluate_closure(convex_hull(w.wrenches));
    facets = r.num_facets;
    benchmark::DoNotOptimize(r.quality);
  }
  counters(state, facets, w.size());
}

/// What GraspIt!-style code does: qhull with the given options, quality = the smallest -offset
/// over the facets (no rank test, no certificate).
void qhull_pipeline(benchmark::State& state, int m, const char* options) {
  const auto w = convert_wrenches<Float>(scene(m));
  std::vector<coordT> coords(w.size() * 6);
  std::size_t facets = 0;
  for (auto _ : state) {
    for (std::size_t p = 0; p < w.size(); ++p)
      for (int i = 0; i < 6; ++i) coords[6 * p + i] = w.wrenches[p][i];
    internal::MessageStream messages;
    internal::QhullRun run(messages.file());
    qhT* qh = run.get();
    std::string command = std::string("qhull ") + options;
    if (qh_new_qhull(qh, 6, static_cast<int>(w.size()), coords.data(), False, command.data(), nullptr,
                     messages.file()) != 0) {
      state.SkipWithError("qhull failed");
      return;
    }
    double q = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets { q = std::min(q, -facet->offset); }
    facets = static_cast<std::size_t>(qh->num_facets);
    benchmark::DoNotOptimize(q);
  }
  counters(state, facets, w.size());
}

void BM_QhullQt(benchmark::State& state, int m) { qhull_pipeline(state, m, "Qt"); }
void BM_QhullQJ(benchmark::State& state, int m) { qhull_pipeline(state, m, "QJ"); }

}  // namespace

#define CERTGRASP_SCENES(fn)                                                   \
  BENCHMARK_CAPTURE(fn, hard_m08, 0)->Unit(benchmark::kMillisecond);            \
  BENCHMARK_CAPTURE(fn, hard_m16, 1)->Unit(benchmark::kMillisecond);            \
  BENCHMARK_CAPTURE(fn, hard_m40, 2)->Unit(benchmark::kMillisecond);            \
  BENCHMARK_CAPTURE(fn, sfe_J8_K3, 3)->Unit(benchmark::kMillisecond);           \
  BENCHMARK_CAPTURE(fn, ellipsoid_hard_m08, 10)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(fn, ellipsoid_hard_m16, 11)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(fn, ellipsoid_sfe_J8_K3, 12)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(fn, elephant_hard_m08, 20)->Unit(benchmark::kMillisecond);  \
  BENCHMARK_CAPTURE(fn, elephant_hard_m16, 21)->Unit(benchmark::kMillisecond);  \
  BENCHMARK_CAPTURE(fn, elephant_sfe_J8_K3, 22)->Unit(benchmark::kMillisecond)

CERTGRASP_SCENES(BM_QualityFiltered);
CERTGRASP_SCENES(BM_HullFiltered);
CERTGRASP_SCENES(BM_QualityFloat);
CERTGRASP_SCENES(BM_QhullQt);
CERTGRASP_SCENES(BM_QhullQJ);
BENCHMARK_CAPTURE(BM_QualityExact, hard_m08, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_QualityExact, hard_m16, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_QualityExact, hard_m40, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_QualityExact, sfe_J8_K3, 3)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
