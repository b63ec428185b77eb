// Float 6D convex hull: reentrant qhull (libqhull_r) in double with its default options (facet
// merging, 'Qx' pre-merges in 6D), and the affine rank by an SVD with a relative tolerance.
// No certificate: this is the fast path users compare against (docs/design.md section 5).
//
// Thread safety: every call owns its qhT, its error stream and its point copy; nothing global
// is touched, so convex_hull<Float> may run on several threads at once.
// The library never prints: qhull's messages go to an in-memory stream and are reported, when
// qhull fails, as the text of a HullError.

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen 3.4's triangular products.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "hull/qhull_run.hpp"

namespace certgrasp {

namespace {

using internal::MessageStream;
using internal::QhullRun;
using internal::first_error_line;
using internal::is_flat_error;

constexpr double kRelativeRankTolerance = 1e-12;

void check_finite(const std::vector<Wrench<Float>>& points) {
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(points[p][i]))
        throw HullError("float hull: wrench " + std::to_string(p) + " has a non-finite coordinate");
}

}  // namespace

template <>
int affine_rank<Float>(const std::vector<Wrench<Float>>& points) {
  if (points.empty()) return -1;
  check_finite(points);
  if (points.size() == 1) return 0;
  const Eigen::Index rows = static_cast<Eigen::Index>(points.size() - 1);
  Eigen::Matrix<double, Eigen::Dynamic, 6> diff(rows, 6);
  double max_coord = 0;
  for (const auto& p : points)
    for (int i = 0; i < 6; ++i) max_coord = std::max(max_coord, std::abs(p[i]));
  for (Eigen::Index r = 0; r < rows; ++r)
    for (int i = 0; i < 6; ++i) diff(r, i) = points[r + 1][i] - points[0][i];
  if (max_coord == 0) return 0;
  // Singular values only (no U, V). JacobiSVD QR-preconditions tall matrices: O(n * 36).
  Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(diff);
  const auto& sigma = svd.singularValues();  // sorted, decreasing
  const double largest = sigma.size() > 0 ? sigma(0) : 0.0;
  // Relative to the largest singular value and to the coordinate magnitude: a difference of two
  // coordinates of size c carries a rounding error of about 1e-16 c.
  const double tol = kRelativeRankTolerance * std::max(largest, max_coord);
  int rank = 0;
  for (Eigen::Index k = 0; k < sigma.size(); ++k)
    if (sigma(k) > tol) ++rank;
  return rank;
}

template <>
ConvexHull<Float> convex_hull<Float>(const std::vector<Wrench<Float>>& points, const RunControl& control) {
  ConvexHull<Float> hull;
  hull.num_points = points.size();
  hull.affine_rank = affine_rank<Float>(points);
  if (hull.affine_rank < 6) return hull;

  std::vector<coordT> coords(points.size() * 6);
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int i = 0; i < 6; ++i) coords[6 * p + i] = points[p][i];

  MessageStream messages(control);
  QhullRun run(messages.file());
  qhT* qh = run.get();
  messages.watch(qh);
  std::string command = std::string("qhull") + messages.options();
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(points.size()), coords.data(), False,
                                    command.data(), nullptr, messages.file());
  control.check();
  if (exitcode != 0) {
    const std::string text = messages.text();
    const std::string line = first_error_line(text);
    if (is_flat_error(text)) {
      // Our rank test said 6 (we would not have called qhull otherwise): qhull's tolerance is
      // coarser than ours, so the input is nearly flat. Report it rather than guess a rank.
      throw HullError("float hull: qhull found the input flat although its relative-1e-12 affine "
                      "rank is 6: " + line);
    }
    throw HullError("float hull: qhull failed (exit code " + std::to_string(exitcode) + "): " +
                    line);
  }

  facetT* facet;
  vertexT *vertex, **vertexp;
  hull.facets.reserve(static_cast<std::size_t>(qh->num_facets));
  FORALLfacets {
    HullFacet<Float> f;
    // qhull: normal . x + offset <= 0 inside, unit outward normal; ours: normal . x <= offset.
    for (int i = 0; i < 6; ++i) f.normal[i] = facet->normal[i];
    f.offset = -facet->offset;
    FOREACHvertex_(facet->vertices) { f.on_facet.push_back(qh_pointid(qh, vertex->point)); }
    std::sort(f.on_facet.begin(), f.on_facet.end());
    hull.facets.push_back(std::move(f));
  }
  return hull;
}

}  // namespace certgrasp
