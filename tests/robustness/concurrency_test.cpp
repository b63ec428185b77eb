// Concurrent use of the exact path (ThreadSanitizer target; scripts/sanitize.sh tsan
// runs every test named *Concurrent*). GraspObject is documented as immutable and safe to share
// between threads; the exact hull (CGAL dD with Epeck_d, lazy exact numbers and their static
// caches), the certified generator and the float hull (qhull, reentrant) must give every thread
// the serial answer. The float-hull concurrency test is FloatHull.ConcurrentCallsGiveTheSerialResults.

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/mesh/mesh_io.hpp"

namespace certgrasp {
namespace {

struct Result {
  ClosureStatus status;
  std::string q2;
  std::size_t facets;
  ClosureStatus float_status;
};

Result evaluate(const GraspObject& g, const std::vector<int>& contacts, const ContactModel& m) {
  const WrenchSet<Exact> w = primitive_wrenches(g.contacts<Exact>(contacts), m, g.torque_frame<Exact>());
  const ClosureResult<Exact> r = evaluate_closure(convex_hull(w.wrenches));
  const WrenchSet<Float> wf = primitive_wrenches(g.contacts<Float>(contacts), m, g.torque_frame<Float>());
  const ClosureResult<Float> rf = evaluate_closure(convex_hull(wf.wrenches));
  return {r.status, to_string(r.quality_squared), r.num_facets, rf.status};
}

TEST(ConcurrentExact, SharedObjectGivesEveryThreadTheSerialAnswer) {
  const GraspObject g = GraspObject::from_mesh(read_mesh(std::string(CERTGRASP_SOURCE_DIR) + "/data/cube.off"));
  const ContactModel m = ContactModel::hard(parse_rational("1/2"), 6);
  const std::vector<std::vector<int>> grasps = {
      {8, 10, 0, 2, 4, 6}, {9, 11, 1, 3, 5, 7}, {8, 10, 4, 6}, {0, 2, 8, 10}, {8, 10}};
  std::vector<Result> serial;
  for (const auto& c : grasps) serial.push_back(evaluate(g, c, m));

  constexpr int kThreads = 4;
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 2; ++round)
        for (std::size_t k = 0; k < grasps.size(); ++k) {
          const std::size_t i = (k + static_cast<std::size_t>(t)) % grasps.size();
          const Result r = evaluate(g, grasps[i], m);
          if (r.status != serial[i].status || r.q2 != serial[i].q2 || r.facets != serial[i].facets ||
              r.float_status != serial[i].float_status)
            ++mismatches;
        }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

// Objects built concurrently from the same file (reader, topology, exact centroid).
TEST(ConcurrentExact, ObjectsBuiltInParallel) {
  const std::string file = std::string(CERTGRASP_SOURCE_DIR) + "/data/box.off";
  const GraspObject ref = GraspObject::from_mesh(read_mesh(file));
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      const GraspObject g = GraspObject::from_mesh(read_mesh(file));
      if (g.center() != ref.center() || g.num_points() != ref.num_points()) ++mismatches;
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

}  // namespace
}  // namespace certgrasp
