#pragma once
// The completeness certificate of a 6D convex hull (docs/design.md section 3, proof P3), shared by the
// exact and the filtered engines: whichever engine proposes the boundary simplices, its facet list
// is accepted only when this check passes, so neither CGAL nor qhull is taken on trust.
//
//  1. every simplex lies on an exact hyperplane through input points (fraction-free integers),
//     and every input wrench is on or below it (a supporting hyperplane, facing out of the hull);
//  2. the simplices form an oriented cycle: the induced orientations on every 5-vertex ridge sum
//     to zero; the orientation of a simplex of non-zero volume is fixed by geometry, that of a
//     zero-volume one propagated over two-simplex ridges;
//  3. every simplex of non-zero volume is oriented with its outward normal.
// Then the map of the cycle into the boundary of CH(W) (a 5-sphere) has a degree, every
// non-degenerate simplex counts +1, so the degree is at least one and every boundary point is
// covered: the distinct hyperplanes are exactly the facets of CH(W).

#include <array>
#include <string>
#include <vector>

#include "certgrasp/filter_stats.hpp"
#include "certgrasp/hull/convex_hull.hpp"

namespace certgrasp::internal {

/// A boundary simplex proposed by an engine: six input indices (any order) and a group; the
/// simplices of one group (qhull: one merged facet) are tried on a shared hyperplane first.
struct ProposedSimplex {
  std::array<int, 6> vertices;
  long group = 0;
};

/// Certifies that `simplices` cover the boundary of CH(points) (steps 1-3 above). On success
/// fills `hull` (rank 6, the distinct facets with exact incidence, canonical order) and returns
/// true; otherwise returns false with `reason`. `use_filters`: signs are first evaluated in double
/// or intervals with proven error bounds (counted in `stats`); false decides all in integers.
/// `control` is polled per proposed simplex (stage "certificate"; throws Cancelled).
bool certify_boundary(const std::vector<Wrench<Exact>>& points, const std::vector<ProposedSimplex>& simplices,
                      bool use_filters, ConvexHull<Exact>& hull, std::string& reason, FilterStats& stats,
                      const RunControl& control = {});

}  // namespace certgrasp::internal
