// Exact vs float quality on 4 hard-finger contacts on a sphere, m = 8, 16, 40 edges.
// Run: build/benchmarks/quality_benchmark  (or scripts/bench-quality.sh for the ratio table)
#include <benchmark/benchmark.h>

#include <cmath>

#include "certgrasp/closure.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"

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

WrenchSet<Exact> wrenches(int m) {
  return primitive_wrenches(sphere_grasp(), ContactModel::hard(Exact(1, 2), m),
                            TorqueFrame<Exact>{{0, 0, 0}, Exact(1)});
}

void BM_QualityExact(benchmark::State& state) {
  const auto w = wrenches(static_cast<int>(state.range(0)));
  std::size_t facets = 0;
  for (auto _ : state) {
    auto r = evaluate_closure(convex_hull(w.wrenches));
    facets = r.num_facets;
    benchmark::DoNotOptimize(r.quality);
  }
  state.counters["facets"] = static_cast<double>(facets);
  state.counters["wrenches"] = static_cast<double>(w.size());
}

void BM_QualityFloat(benchmark::State& state) {
  const auto w = convert_wrenches<Float>(wrenches(static_cast<int>(state.range(0))));
  std::size_t facets = 0;
  for (auto _ : state) {
    auto r = evaluate_closure(convex_hull(w.wrenches));
    facets = r.num_facets;
    benchmark::DoNotOptimize(r.quality);
  }
  state.counters["facets"] = static_cast<double>(facets);
  state.counters["wrenches"] = static_cast<double>(w.size());
}

}  // namespace

BENCHMARK(BM_QualityExact)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QualityExact)->Arg(40)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QualityFloat)->Arg(8)->Arg(16)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
