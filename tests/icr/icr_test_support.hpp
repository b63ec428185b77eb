#pragma once
// Shared helpers of the ICR tests (tests/icr/*_test.cpp, tests/cli/icr_cli_test.cpp): objects,
// deterministic force-closure starting grasps, exact grasp quality from the library's exact hull,
// exact rational perturbations inside a ball, and small exact utilities written independently of
// the library code under test.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "oracle/cdd_hull.hpp"

namespace certgrasp::icr_test {

/// The contact point of `object` nearest to the position t (brute force over the float points).
inline int nearest_point(const GraspObject& object, const std::array<double, 3>& t) {
  const auto& pts = object.float_points().points;
  int best = -1;
  double best_d = 1e300;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (pts[i][k] - t[k]) * (pts[i][k] - t[k]);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

inline std::string data_file(const std::string& name) {
  return std::string(CERTGRASP_SOURCE_DIR) + "/data/" + name;
}

/// Real meshes from CGAL's demo data (not made here), fetched once by scripts/fetch_test_data.sh.
inline std::string real_mesh(const std::string& name) {
  const std::string dir = CERTGRASP_TEST_DATA_DIR;
  const std::string path = dir + "/" + name;
  if (!std::filesystem::exists(path)) {
    const std::string cmd =
        std::string("sh '") + CERTGRASP_SOURCE_DIR + "/scripts/fetch_test_data.sh' '" + dir + "'";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << "fetch_test_data.sh failed";
  }
  return path;
}

/// p/q in canonical form.
inline Exact rat(long p, long q = 1) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

inline GraspObject load_object(const std::string& path, const ObjectOptions& options = {}) {
  return GraspObject::from_mesh(read_mesh(path), options);
}

/// The test objects, each loaded once per test process.
inline const GraspObject& box() {
  static const GraspObject o = load_object(data_file("box.off"));
  return o;
}
inline const GraspObject& cylinder() {
  static const GraspObject o = load_object(data_file("cylinder.off"));
  return o;
}
inline const GraspObject& ellipsoid() {
  static const GraspObject o = load_object(data_file("ellipsoid.off"));
  return o;
}
inline const GraspObject& fandisk() {
  static const GraspObject o = load_object(real_mesh("fandisk.off"));
  return o;
}

/// The exact closure result of the grasp made of `contacts` (explicit contacts, e.g. perturbed).
inline ClosureResult<Exact> exact_closure(const std::vector<Contact<Exact>>& contacts,
                                          const ContactModel& model, const TorqueFrame<Exact>& frame) {
  const WrenchSet<Exact> w = primitive_wrenches(contacts, model, frame);
  return evaluate_closure(convex_hull(w.wrenches));
}

/// The exact closure result of the grasp made of the object's points `indices`.
inline ClosureResult<Exact> exact_closure(const GraspObject& object, const ContactModel& model,
                                          const std::vector<int>& indices) {
  return exact_closure(object.contacts<Exact>(indices), model, object.torque_frame<Exact>());
}

/// Float (qhull) quality of a grasp, 0 unless force closure; for ranking candidates only.
inline double float_quality(const GraspObject& object, const ContactModel& model,
                            const std::vector<int>& indices) {
  try {
    const WrenchSet<Float> w = primitive_wrenches(object.contacts<Float>(indices), model,
                                                  object.torque_frame<Float>());
    const ClosureResult<Float> r = evaluate_closure(convex_hull(w.wrenches));
    return r.force_closure() ? r.quality : 0.0;
  } catch (const std::exception&) {
    return 0.0;
  }
}

/// Index of the point with the largest centroid . d (ties: smallest index), among points with a
/// non-zero normal, in double (a heuristic pick; exactness is not needed here).
inline int extreme_point(const GraspObject& object, const std::array<double, 3>& d) {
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

/// A deterministic force-closure starting grasp of n contacts (n = 3 or 4): candidate direction
/// sets (a regular tetrahedron, or a triangle, under fixed-seed random rotations), each contact
/// the point extreme in its direction; the candidates are ranked by float quality and the best
/// one whose EXACT closure is interior is returned (empty if none is).
inline std::vector<int> find_start_grasp(const GraspObject& object, const ContactModel& model, int n = 4,
                                         int candidates = 24, unsigned seed = 12345) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::array<double, 3>> base;
  if (n == 4) {
    base = {{{1, 1, 1}}, {{1, -1, -1}}, {{-1, 1, -1}}, {{-1, -1, 1}}};
  } else {
    base = {{{1, 0, 0}}, {{-0.5, 0.8660254037844386, 0}}, {{-0.5, -0.8660254037844386, 0}}};
  }
  std::vector<std::pair<double, std::vector<int>>> ranked;
  for (int c = 0; c < candidates; ++c) {
    // Random rotation from a random unit quaternion (identity for the first candidate).
    double q[4] = {1, 0, 0, 0};
    if (c > 0) {
      double s = 0;
      for (double& x : q) {
        x = g(rng);
        s += x * x;
      }
      s = std::sqrt(s);
      for (double& x : q) x /= s;
    }
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    std::vector<int> grasp;
    for (const auto& b : base) {
      std::array<double, 3> d{};
      for (int i = 0; i < 3; ++i) d[i] = R[i][0] * b[0] + R[i][1] * b[1] + R[i][2] * b[2];
      grasp.push_back(extreme_point(object, d));
    }
    if (std::set<int>(grasp.begin(), grasp.end()).size() != grasp.size()) continue;
    const double qf = float_quality(object, model, grasp);
    if (qf > 0) ranked.push_back({qf, grasp});
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [qf, grasp] : ranked)
    if (exact_closure(object, model, grasp).force_closure()) return grasp;
  return {};
}

/// A deterministic search for a starting grasp of n contacts whose `paper` regions are not all
/// the bare start (with n = 4 and hard or soft contacts every paper region tends to be {p_i}:
/// the normals of F(i) then span the space and S_i is empty). Contacts are the points extreme in
/// fixed-seed random directions; the first force-closure candidate with a paper region of two or
/// more points is returned (empty if none among `candidates`).
inline std::vector<int> find_nontrivial_paper_grasp(const GraspObject& object, const ContactModel& model, int n,
                                                    const Exact& alpha, unsigned seed, int candidates = 60) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int t = 0; t < candidates; ++t) {
    std::vector<int> grasp;
    for (int i = 0; i < n; ++i) grasp.push_back(extreme_point(object, {g(rng), g(rng), g(rng)}));
    if (std::set<int>(grasp.begin(), grasp.end()).size() != grasp.size()) continue;
    if (float_quality(object, model, grasp) <= 0) continue;
    if (!exact_closure(object, model, grasp).force_closure()) continue;
    IcrSettings s{.model = model, .contacts = grasp, .alpha = alpha, .rule = InclusionRule::paper};
    const IcrResult<Exact> r = independent_contact_regions<Exact>(object, s);
    for (const auto& reg : r.nominal.regions)
      if (reg.size() >= 2) return grasp;
  }
  return {};
}

/// Points of `region` having a mesh neighbour outside it (the region's boundary points).
inline std::vector<int> boundary_points(const GraspObject& object, const std::vector<int>& region) {
  const std::set<int> in(region.begin(), region.end());
  const auto& pts = object.float_points();
  std::vector<int> out;
  for (int p : region)
    for (int k = pts.neighbour_offsets[p]; k < pts.neighbour_offsets[p + 1]; ++k)
      if (!in.count(pts.neighbours[k])) {
        out.push_back(p);
        break;
      }
  return out;
}

/// Mesh neighbours of `region` that are not in it.
inline std::vector<int> outer_neighbours(const GraspObject& object, const std::vector<int>& region) {
  const std::set<int> in(region.begin(), region.end());
  const auto& pts = object.float_points();
  std::set<int> out;
  for (int p : region)
    for (int k = pts.neighbour_offsets[p]; k < pts.neighbour_offsets[p + 1]; ++k)
      if (!in.count(pts.neighbours[k])) out.insert(pts.neighbours[k]);
  return {out.begin(), out.end()};
}

/// Random grasps with one point in each region: grasp 0 takes boundary points (a neighbour
/// outside the region) of every region where there are some, the others alternate between
/// boundary points and uniformly drawn region points. Grasps with a repeated point and repeated
/// grasps are redrawn (so fewer than `count` come back when the regions are small).
inline std::vector<std::vector<int>> draw_grasps(const GraspObject& object,
                                                 const std::vector<std::vector<int>>& regions, int count,
                                                 std::mt19937& rng) {
  std::vector<std::vector<int>> boundary;
  for (const auto& r : regions) boundary.push_back(boundary_points(object, r));
  std::vector<std::vector<int>> out;
  for (int g = 0; g < count; ++g) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      std::vector<int> grasp;
      for (std::size_t i = 0; i < regions.size(); ++i) {
        const bool use_boundary = !boundary[i].empty() && (g == 0 || (g + static_cast<int>(i)) % 2 == 0);
        const auto& pool = use_boundary ? boundary[i] : regions[i];
        grasp.push_back(pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)]);
      }
      if (std::set<int>(grasp.begin(), grasp.end()).size() == grasp.size() &&
          std::find(out.begin(), out.end(), grasp) == out.end()) {
        out.push_back(grasp);
        break;
      }
    }
  }
  return out;
}

/// ceil(sqrt(n)) for n >= 0.
inline mpz_class isqrt_ceil(const mpz_class& n) {
  mpz_class r;
  mpz_sqrt(r.get_mpz_t(), n.get_mpz_t());
  if (r * r < n) ++r;
  return r;
}

/// A rational lower bound of sqrt(x) within 2^-bits (x >= 0): floor(sqrt(floor(x 4^bits))) / 2^bits,
/// by GMP's integer root.
inline Exact sqrt_lower(const Exact& x, unsigned bits) {
  const mpz_class scale = mpz_class(1) << bits;
  const mpz_class n = (x.get_num() * scale * scale) / x.get_den();
  mpz_class r;
  mpz_sqrt(r.get_mpz_t(), n.get_mpz_t());
  Exact q(r, scale);
  q.canonicalize();
  return q;
}

/// A rational displacement with |delta|^2 <= dp^2 exactly. `on_sphere` picks an integer vector
/// with an integer norm (so |delta| = dp exactly); otherwise a random direction scaled by a
/// rational lower bound of dp / |v| times a random t in (0, 1], and t = 1 rounds towards the
/// inside of the ball only by the rational bound of 1/|v| (relative 1e-12).
inline Vec3<Exact> ball_displacement(const Exact& dp, bool on_sphere, std::mt19937& rng) {
  Vec3<Exact> d;
  if (on_sphere) {
    static const int kPyth[][4] = {{2, 3, 6, 7}, {1, 4, 8, 9}, {2, 6, 9, 11}, {3, 4, 12, 13},
                                   {2, 10, 11, 15}, {1, 12, 12, 17}, {0, 3, 4, 5}, {0, 0, 1, 1}};
    const auto& p = kPyth[std::uniform_int_distribution<int>(0, 7)(rng)];
    std::array<int, 3> v{p[0], p[1], p[2]};
    std::shuffle(v.begin(), v.end(), rng);
    for (int i = 0; i < 3; ++i) {
      const int s = std::uniform_int_distribution<int>(0, 1)(rng) ? 1 : -1;
      d[i] = dp * rat(s * v[i], p[3]);
    }
    return d;
  }
  std::uniform_int_distribution<long> comp(-1000, 1000);
  long v[3];
  do {
    for (long& x : v) x = comp(rng);
  } while (v[0] == 0 && v[1] == 0 && v[2] == 0);
  const mpz_class n2 = mpz_class(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const mpz_class scale("1000000000000");  // 1e12
  const mpz_class r = isqrt_ceil(n2 * scale * scale);  // r / 1e12 >= |v|
  const long t_num = std::uniform_int_distribution<long>(1, 4)(rng);  // t in {1/4, .., 1}
  for (int i = 0; i < 3; ++i) {
    Exact f(mpz_class(v[i]) * scale * t_num, r * 4);
    f.canonicalize();
    d[i] = dp * f;
  }
  return d;
}

/// Exact dot of two wrenches, written here (not the library's dot6).
inline Exact dot_exact(const std::array<Exact, 6>& a, const std::array<Exact, 6>& b) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

/// Independent decision of the open half-space a.x > Q_r |a| (Qr2 = Q_r^2), exact.
inline bool halfspace_exact(const std::array<Exact, 6>& a, const Exact& qr2, const std::array<Exact, 6>& x) {
  const Exact ax = dot_exact(a, x);
  if (sgn(ax) <= 0) return false;
  return ax * ax > qr2 * dot_exact(a, a);
}

/// Independent decision of the robust half-space a.x - c |f| |a_tau| > Q_r |a| with c = dp / rho,
/// written as A - sqrt(Y) > sqrt(X): first A > sqrt(Y), then (A - sqrt(Y))^2 > X, i.e.
/// E = A^2 + Y - X > 2 A sqrt(Y) <=> E > 0 and E^2 > 4 A^2 Y (a different route from the
/// library's D = A^2 - X - Y, D^2 > 4 X Y).
inline bool robust_halfspace_exact(const std::array<Exact, 6>& a, const Exact& qr2, const Exact& c,
                                   const std::array<Exact, 6>& x) {
  const Exact A = dot_exact(a, x);
  const Exact f2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  const Exact t2 = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
  const Exact X = c * c * f2 * t2;
  const Exact Y = qr2 * dot_exact(a, a);
  if (sgn(A) <= 0) return false;
  if (!(A * A > Y)) return false;  // A <= sqrt(Y) <= sqrt(X) + sqrt(Y)
  const Exact E = A * A + Y - X;
  if (sgn(E) <= 0) return false;
  return E * E > 4 * A * A * Y;
}

/// One contact's zones as plain data: the facets F(i) (outward normals a, offsets b) and the
/// primitive zones as indices into them (the layout of RESULT.json's `zones`).
struct ZoneData {
  std::vector<std::array<Exact, 6>> normals;
  std::vector<Exact> offsets;
  std::vector<std::vector<int>> primitive_zones;
  std::vector<int> zone_primitive;  ///< primitive j (0-based within the contact) of each zone
  std::vector<int> global;          ///< index of each facet in the hull's list (when known)
};

/// The test's own incidence: input indices p with a . w_p == b, exactly, per facet.
inline std::vector<std::vector<int>> incidence(const ConvexHull<Exact>& hull, const WrenchSet<Exact>& w) {
  std::vector<std::vector<int>> on(hull.facets.size());
  for (std::size_t k = 0; k < hull.facets.size(); ++k)
    for (std::size_t p = 0; p < w.size(); ++p)
      if (dot_exact(hull.facets[k].normal, w.wrenches[p]) == hull.facets[k].offset) on[k].push_back(static_cast<int>(p));
  return on;
}

/// Contact c's zones built independently of search_zones(): F(c) = facets with a wrench of c on
/// them (ascending hull order); one zone per primitive of c on some facet (in primitive order).
inline ZoneData independent_zones(const ConvexHull<Exact>& hull, const WrenchSet<Exact>& w, int c) {
  const auto on = incidence(hull, w);
  ZoneData z;
  std::map<int, int> local;
  for (std::size_t k = 0; k < on.size(); ++k) {
    bool has = false;
    for (int p : on[k]) has |= w.contact_of[p] == c;
    if (!has) continue;
    local[static_cast<int>(k)] = static_cast<int>(z.normals.size());
    z.normals.push_back(hull.facets[k].normal);
    z.offsets.push_back(hull.facets[k].offset);
    z.global.push_back(static_cast<int>(k));
  }
  int j = 0;
  for (std::size_t p = 0; p < w.size(); ++p) {
    if (w.contact_of[p] != c) continue;
    std::vector<int> zone;
    for (std::size_t k = 0; k < on.size(); ++k)
      if (std::find(on[k].begin(), on[k].end(), static_cast<int>(p)) != on[k].end()) zone.push_back(local.at(static_cast<int>(k)));
    if (!zone.empty()) {
      z.primitive_zones.push_back(zone);
      z.zone_primitive.push_back(j);
    }
    ++j;
  }
  return z;
}

/// The inclusion rule decided by the test's own code: `paper` = one wrench in every facet's
/// half-space; `primitive` = every primitive zone holds one wrench (in all of its half-spaces).
/// c = dp / rho selects the robust half-spaces (c = 0: the plain ones).
inline bool independent_rule(const ZoneData& z, bool paper, const Exact& qr2, const Exact& c,
                             const std::vector<Wrench<Exact>>& wrenches) {
  auto in = [&](int k, const Wrench<Exact>& x) {
    return sgn(c) == 0 ? halfspace_exact(z.normals[k], qr2, x) : robust_halfspace_exact(z.normals[k], qr2, c, x);
  };
  auto all_in = [&](const std::vector<int>& facets, const Wrench<Exact>& x) {
    for (int k : facets)
      if (!in(k, x)) return false;
    return true;
  };
  if (paper) {
    std::vector<int> every(z.normals.size());
    for (std::size_t k = 0; k < every.size(); ++k) every[k] = static_cast<int>(k);
    for (const auto& x : wrenches)
      if (all_in(every, x)) return true;
    return false;
  }
  for (const auto& zone : z.primitive_zones) {
    bool served = false;
    for (const auto& x : wrenches)
      if (all_in(zone, x)) {
        served = true;
        break;
      }
    if (!served) return false;
  }
  return true;
}

/// The lp rule decided by the test's own code: each primitive zone holds one wrench (in all of
/// its half-spaces, decided as in independent_rule) or cddlib's exact LP finds a convex
/// combination x with a_k.x - t_k > 0 on every facet k of the zone. `t` are the LP's right-hand
/// sides per facet of `z` (the library's upper bounds of Q_r |a_k|; the caller checks them).
inline bool independent_lp_rule(const ZoneData& z, const std::vector<Exact>& t, const Exact& qr2,
                                const std::vector<Wrench<Exact>>& wrenches) {
  for (const auto& zone : z.primitive_zones) {
    bool served = false;
    for (const auto& x : wrenches) {
      bool all = true;
      for (int k : zone) all = all && halfspace_exact(z.normals[k], qr2, x);
      served = served || all;
    }
    if (served) continue;
    // Every wrench outside one half-space: so is every combination (a linear function), no LP.
    bool blocked = false;
    for (int k : zone) {
      bool all_out = true;
      for (const auto& x : wrenches) all_out = all_out && !halfspace_exact(z.normals[k], qr2, x);
      blocked = blocked || all_out;
    }
    if (blocked) return false;
    std::vector<std::vector<Exact>> rows;
    std::vector<Exact> rhs;
    for (int k : zone) {
      std::vector<Exact> row;
      for (const auto& x : wrenches) row.push_back(dot_exact(z.normals[k], x));
      rows.push_back(row);
      rhs.push_back(t[k]);
    }
    if (sgn(oracle::cdd_zone_lp_maximum(rows, rhs)) <= 0) return false;
  }
  return true;
}

/// Whether `region` is connected through mesh neighbours (BFS inside it from its first point).
inline bool connected(const GraspObject& object, const std::vector<int>& region) {
  if (region.empty()) return true;
  const std::set<int> in(region.begin(), region.end());
  const auto& pts = object.float_points();
  std::set<int> seen{region.front()};
  std::vector<int> stack{region.front()};
  while (!stack.empty()) {
    const int h = stack.back();
    stack.pop_back();
    for (int k = pts.neighbour_offsets[h]; k < pts.neighbour_offsets[h + 1]; ++k) {
      const int s = pts.neighbours[k];
      if (in.count(s) && seen.insert(s).second) stack.push_back(s);
    }
  }
  return seen.size() == in.size();
}

/// Whether every element of a is in b.
inline bool subset(const std::vector<int>& a, const std::vector<int>& b) {
  const std::set<int> sb(b.begin(), b.end());
  for (int x : a)
    if (!sb.count(x)) return false;
  return true;
}

/// Mean of sizes.
inline double mean_size(const std::vector<std::vector<int>>& regions) {
  if (regions.empty()) return 0;
  double s = 0;
  for (const auto& r : regions) s += static_cast<double>(r.size());
  return s / static_cast<double>(regions.size());
}

}  // namespace certgrasp::icr_test
