// ICR region growing, filtered vs float vs exact, on a real mesh refined by midpoint subdivision
// (each triangle into four; the middle child keeps its parent's centroid and normal direction, so
// the starting grasp and its quality are the same on every level).
// Mesh: $CERTGRASP_BENCH_MESH, default build/test-data/elephant.off (scripts/fetch_test_data.sh).
// Levels 1..3 by default; $CERTGRASP_BENCH_LEVELS=4 adds the level with more than a million faces.
// Run: build/benchmarks/icr_benchmark, then benchmarks/ratio_table.py (see RESULTS.md).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"

namespace {

using namespace certgrasp;

std::string base_mesh_path() {
  const char* p = std::getenv("CERTGRASP_BENCH_MESH");
  return p ? p : "build/test-data/elephant.off";
}

/// One midpoint subdivision: face f becomes 4f (at a), 4f+1 (at b), 4f+2 (at c), 4f+3 (middle).
Mesh subdivide(const Mesh& m) {
  Mesh out;
  out.vertices = m.vertices;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const auto& p = m.vertices[a];
    const auto& q = m.vertices[b];
    // Exact in double for the meshes used here (coordinates with spare low bits); any rounding
    // would only move the new vertex, the mesh stays closed and consistently oriented.
    out.vertices.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
    const int v = static_cast<int>(out.vertices.size()) - 1;
    mid.emplace(key, v);
    return v;
  };
  out.faces.reserve(4 * m.faces.size());
  for (const auto& f : m.faces) {
    const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
    out.faces.push_back({f[0], ab, ca});
    out.faces.push_back({ab, f[1], bc});
    out.faces.push_back({ca, bc, f[2]});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

struct Scene {
  std::unique_ptr<GraspObject> object;
  std::vector<int> start;
};

const ContactModel& model() {
  static const ContactModel m = ContactModel::hard(Exact(1, 2), 8);
  return m;
}

/// The scene of a level, built once: the start grasp is synthesized on the base mesh and mapped
/// to the middle children.
const Scene& scene(int level) {
  static std::map<int, Scene> cache;
  auto it = cache.find(level);
  if (it != cache.end()) return it->second;
  static const Mesh base = read_mesh(base_mesh_path());
  static const std::vector<int> base_start = [] {
    const GraspObject object = GraspObject::from_mesh(base);
    SynthesisSettings s{.model = model(), .fingers = 4};
    s.restarts = 4;
    s.move_radius = 1;  // the start grasp of benchmarks/RESULTS.md (neighbour moves only)
    const SynthesisResult r = synthesize(object, s);
    if (r.grasps.empty()) throw GeometryError("no force-closure start grasp on the benchmark mesh");
    return r.grasps.front().contacts;
  }();
  Mesh m = base;
  std::vector<int> start = base_start;
  for (int l = 0; l < level; ++l) {
    m = subdivide(m);
    for (int& f : start) f = 4 * f + 3;
  }
  Scene s{std::make_unique<GraspObject>(GraspObject::from_mesh(m)), start};
  return cache.emplace(level, std::move(s)).first->second;
}

template <class T>
void grow(benchmark::State& state, Arithmetic mode) {
  const Scene& sc = scene(static_cast<int>(state.range(0)));
  IcrSettings s{.model = model(), .contacts = sc.start, .alpha = Exact(1, 2), .rule = InclusionRule::primitive};
  s.arithmetic = mode;
  s.threads = static_cast<int>(state.range(1));
  std::size_t tested = 0, zone_tests = 0, exact_points = 0, zone_exact = 0, region_points = 0;
  for (auto _ : state) {
    const IcrResult<T> r = independent_contact_regions<T>(*sc.object, s);
    state.SetIterationTime(r.nominal.seconds_growing);
    state.counters["zones_ms"] = 1e3 * r.nominal.seconds_zones;
    tested = zone_tests = exact_points = zone_exact = region_points = 0;
    for (const auto& st : r.nominal.stats) {
      tested += st.points_tested;
      zone_tests += st.zone_tests.tests;
      exact_points += st.points_exact;
      zone_exact += st.zone_tests.exact_fallbacks;
    }
    for (const auto& reg : r.nominal.regions) region_points += reg.size();
  }
  state.counters["faces"] = static_cast<double>(sc.object->num_points());
  state.counters["points_tested"] = static_cast<double>(tested);
  state.counters["region_points"] = static_cast<double>(region_points);
  if (mode == Arithmetic::filtered) {
    // Filter failures: points the intervals left to the exact path.
    state.counters["exact_points"] = static_cast<double>(exact_points);
    state.counters["zone_tests"] = static_cast<double>(zone_tests);
  }
}

void BM_GrowFiltered(benchmark::State& state) { grow<Exact>(state, Arithmetic::filtered); }
void BM_GrowFloat(benchmark::State& state) { grow<Float>(state, Arithmetic::floating); }
void BM_GrowExact(benchmark::State& state) { grow<Exact>(state, Arithmetic::exact); }

int max_level() {
  const char* p = std::getenv("CERTGRASP_BENCH_LEVELS");
  return p ? std::atoi(p) : 3;
}

}  // namespace

// Arguments: subdivision level, threads growing the regions.
BENCHMARK(BM_GrowFiltered)
    ->ArgsProduct({benchmark::CreateDenseRange(1, max_level(), 1), {1, 2}})
    ->UseManualTime()->Iterations(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrowFloat)
    ->ArgsProduct({benchmark::CreateDenseRange(1, max_level(), 1), {1, 2}})
    ->UseManualTime()->Iterations(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrowExact)->ArgsProduct({{1, 2}, {1}})->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
