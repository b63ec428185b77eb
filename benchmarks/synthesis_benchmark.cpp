// Grasp synthesis throughput on data/box.off (2816 faces), 4 hard fingers, mu = 1/2, m = 8
// (32 primitive wrenches per grasp): grasps evaluated per second (items_per_second) with the
// float quality (qhull) and the exact quality (CGAL, certified generator), on the grasps the
// search actually visits (a float local optimum and its single neighbour moves), and the
// end-to-end float search (one climb, no exact verification).
// Run: build/benchmarks/synthesis_benchmark  (finds data/box.off from its source path, or set
// CERTGRASP_DATA_DIR)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

namespace {

using namespace certgrasp;

/// data/ of the source tree (from this file's path), or $CERTGRASP_DATA_DIR.
std::string data_dir() {
  if (const char* env = std::getenv("CERTGRASP_DATA_DIR")) return env;
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "data").string();
}

const GraspObject& box() {
  static const GraspObject object = GraspObject::from_mesh(read_mesh(data_dir() + "/box.off"));
  return object;
}

ContactModel model() { return ContactModel::hard(Exact(1, 2), 8); }

SynthesisSettings settings() {
  SynthesisSettings s{.model = model(), .fingers = 4};
  s.seed = 1;
  s.restarts = 1;
  s.verify_local_optimum = false;
  return s;
}

/// A float local optimum found by one climb, and all its single neighbour moves.
const std::vector<std::vector<int>>& workload() {
  static const std::vector<std::vector<int>> grasps = [] {
    const SynthesisResult r = synthesize(box(), settings());
    std::vector<int> g = r.grasps.empty() ? std::vector<int>{2140, 2212, 2408, 2646} : r.grasps[0].contacts;
    std::vector<std::vector<int>> out{g};
    for (std::size_t i = 0; i < g.size(); ++i)
      for (int n : box().neighbours(g[i])) {
        std::vector<int> h = g;
        h[i] = n;
        bool dup = false;
        for (std::size_t j = 0; j < g.size(); ++j) dup |= j != i && g[j] == h[i];
        if (!dup) out.push_back(h);
      }
    return out;
  }();
  return grasps;
}

template <class T>
void evaluate_grasps(benchmark::State& state) {
  const GraspObject& object = box();
  const ContactModel m = model();
  const auto& grasps = workload();
  const TorqueFrame<T> frame = object.torque_frame<T>();
  std::size_t k = 0, interior = 0, failures = 0;
  for (auto _ : state) {
    const auto& g = grasps[k++ % grasps.size()];
    try {
      auto w = primitive_wrenches(object.contacts<T>(g), m, frame);
      auto r = evaluate_closure(convex_hull(w.wrenches));
      interior += r.force_closure();
      benchmark::DoNotOptimize(r.quality);
    } catch (const HullError&) {
      ++failures;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["grasps"] = static_cast<double>(grasps.size());
  state.counters["wrenches"] = 4.0 * m.primitives_per_contact();
  state.counters["force_closure_fraction"] =
      state.iterations() ? static_cast<double>(interior) / static_cast<double>(state.iterations()) : 0;
  state.counters["hull_failures"] = static_cast<double>(failures);
}

void BM_GraspEvaluationFloat(benchmark::State& state) { evaluate_grasps<Float>(state); }
void BM_GraspEvaluationExact(benchmark::State& state) { evaluate_grasps<Exact>(state); }

/// One full float climb from a random start (seed varies per iteration), no exact verification;
/// items = float evaluations.
void BM_SynthesisClimbFloat(benchmark::State& state) {
  const GraspObject& object = box();
  std::uint64_t seed = 1;
  std::size_t evaluations = 0, failures = 0;
  for (auto _ : state) {
    SynthesisSettings s = settings();
    s.seed = seed++;
    const SynthesisResult r = synthesize(object, s);
    evaluations += r.evaluations;
    failures += r.hull_failures;
    benchmark::DoNotOptimize(r.grasps.size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));
  state.counters["evaluations_per_climb"] =
      static_cast<double>(evaluations) / static_cast<double>(state.iterations());
  state.counters["hull_failures"] = static_cast<double>(failures);
}

}  // namespace

BENCHMARK(BM_GraspEvaluationFloat)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GraspEvaluationExact)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SynthesisClimbFloat)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
