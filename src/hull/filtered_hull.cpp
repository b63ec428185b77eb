// Filtered exact 6D convex hull (docs/design.md section 5): qhull in double proposes the boundary,
// the completeness certificate (src/hull/boundary_certificate.hpp: supporting hyperplanes, an
// oriented cycle, outward orientation) proves it in exact arithmetic with double and interval
// filters in front, and the exact engine (exact_hull.cpp) rebuilds the hull only when the
// certificate fails.
//
// qhull runs with 'Qt' on the wrenches rounded to double, so its output is a list of 6-vertex
// simplices (some of zero volume where it triangulated a merged facet); the simplices of one
// merged facet share qhull's normal and form one group of the certificate.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "hull/boundary_certificate.hpp"
#include "hull/qhull_run.hpp"

namespace certgrasp {

namespace {

/// qhull's triangulated boundary of the wrenches rounded to double, or false with the reason.
bool qhull_simplices(const std::vector<Wrench<Exact>>& points, std::vector<internal::ProposedSimplex>& out,
                     std::string& reason, const RunControl& control) {
  std::vector<coordT> coords(points.size() * 6);
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (int i = 0; i < 6; ++i) {
      coords[6 * p + i] = to_double(points[p][i]);
      if (!std::isfinite(coords[6 * p + i])) {
        reason = "a wrench is outside the double range";
        return false;
      }
    }
  }
  internal::MessageStream messages(control);
  internal::QhullRun run(messages.file());
  qhT* qh = run.get();
  messages.watch(qh);
  std::string command = std::string("qhull Qt") + messages.options();
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(points.size()), coords.data(), False, command.data(),
                                    nullptr, messages.file());
  control.check();
  if (exitcode != 0) {
    reason = "qhull: " + internal::first_error_line(messages.text());
    return false;
  }
  std::map<const double*, long> groups;
  facetT* facet;
  vertexT *vertex, **vertexp;
  FORALLfacets {
    internal::ProposedSimplex s;
    int k = 0;
    FOREACHvertex_(facet->vertices) {
      if (k == 6) break;
      s.vertices[k++] = qh_pointid(qh, vertex->point);
    }
    if (k != 6 || qh_setsize(qh, facet->vertices) != 6) {
      reason = "qhull returned a facet that is not a 5-simplex";
      return false;
    }
    s.group = groups.emplace(facet->normal, static_cast<long>(groups.size())).first->second;
    out.push_back(s);
  }
  return !out.empty();
}

}  // namespace

namespace internal {

bool filtered_boundary(const std::vector<Wrench<Exact>>& points, CertifiedBoundary& boundary, std::string& reason,
                       FilterStats& stats, const RunControl& control,
                       const std::vector<std::vector<int>>& affine_groups) {
  ++stats.hulls;
  if (points.size() < 7) {
    reason = "fewer than 7 wrenches";
    return false;
  }
  std::vector<ProposedSimplex> simplices;
  return qhull_simplices(points, simplices, reason, control) &&
         certify_boundary(points, simplices, true, boundary, reason, stats, control, affine_groups);
}

}  // namespace internal

ConvexHull<Exact> filtered_convex_hull(const std::vector<Wrench<Exact>>& points, FilterStats* stats,
                                       const RunControl& control) {
  FilterStats local;
  FilterStats& s = stats ? *stats : local;
  std::string reason;
  internal::CertifiedBoundary boundary;
  if (internal::filtered_boundary(points, boundary, reason, s, control)) return boundary.hull(s);
  ++s.hull_fallbacks;
  s.hull_fallback_reason = reason;
  return convex_hull<Exact>(points, control);
}

}  // namespace certgrasp
