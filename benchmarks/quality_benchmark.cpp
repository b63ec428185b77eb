// Grasp quality on the same wrenches by every engine, side by side: certgrasp filtered (qhull
// proposes, exact certificate), exact (CGAL dD + certificate), float (qhull, default options), and
// the peers' pipeline: bare qhull with 'Qt' or 'QJ' and the smallest facet offset.
// Scenes: 4 hard-finger contacts on a sphere, m = 8, 16, 40 edges; 4 SFE contacts, J = 8, K = 3.
// Run: build/benchmarks/quality_benchmark, then benchmarks/ratio_table.py (see RESULTS.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <string>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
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

/// Scene: hard finger with m edges, or (m = 0) SFE with J = 8, K = 3, mu_e = 1/5.
WrenchSet<Exact> wrenches(int m) {
  const ContactModel model =
      m > 0 ? ContactModel::hard(Exact(1, 2), m) : ContactModel::sfe(Exact(1, 2), Exact(1, 5), 8, 3);
  return primitive_wrenches(sphere_grasp(), model, TorqueFrame<Exact>{{0, 0, 0}, Exact(1)});
}

void counters(benchmark::State& state, std::size_t facets, std::size_t n) {
  state.counters["facets"] = static_cast<double>(facets);
  state.counters["wrenches"] = static_cast<double>(n);
}

void BM_QualityExact(benchmark::State& state, int m) {
  const auto w = wrenches(m);
  std::size_t facets = 0;
  for (auto _ : state) {
    auto r = evaluate_closure(convex_hull(w.wrenches));
    facets = r.num_facets;
    benchmark::DoNotOptimize(r.quality);
  }
  counters(state, facets, w.size());
}

void BM_QualityFiltered(benchmark::State& state, int m) {
  const auto w = wrenches(m);
  std::size_t facets = 0;
  FilterStats last;
  for (auto _ : state) {
    FilterStats stats;
    auto r = evaluate_closure(filtered_convex_hull(w.wrenches, &stats), Arithmetic::filtered, &stats);
    facets = r.num_facets;
    last = stats;
    benchmark::DoNotOptimize(r.quality);
  }
  counters(state, facets, w.size());
  // Filter failures: decisions left to rationals, and hulls the exact engine had to rebuild.
  state.counters["exact_fallbacks"] = static_cast<double>(last.exact_fallbacks);
  state.counters["filtered"] = static_cast<double>(last.filtered);
  state.counters["hull_fallbacks"] = static_cast<double>(last.hull_fallbacks);
}

void BM_QualityFloat(benchmark::State& state, int m) {
  const auto w = convert_wrenches<Float>(wrenches(m));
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
  const auto w = convert_wrenches<Float>(wrenches(m));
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

#define CERTGRASP_SCENES(fn)                                                 \
  BENCHMARK_CAPTURE(fn, hard_m08, 8)->Unit(benchmark::kMillisecond);          \
  BENCHMARK_CAPTURE(fn, hard_m16, 16)->Unit(benchmark::kMillisecond);         \
  BENCHMARK_CAPTURE(fn, hard_m40, 40)->Unit(benchmark::kMillisecond);         \
  BENCHMARK_CAPTURE(fn, sfe_J8_K3, 0)->Unit(benchmark::kMillisecond)

CERTGRASP_SCENES(BM_QualityFiltered);
CERTGRASP_SCENES(BM_QualityFloat);
CERTGRASP_SCENES(BM_QhullQt);
CERTGRASP_SCENES(BM_QhullQJ);
BENCHMARK_CAPTURE(BM_QualityExact, hard_m08, 8)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_QualityExact, hard_m16, 16)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_QualityExact, hard_m40, 40)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_QualityExact, sfe_J8_K3, 0)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
