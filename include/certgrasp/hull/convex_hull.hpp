#pragma once
/// @file
/// The convex hull CH(W) of a set of 6D wrenches (docs/design.md section 3): its affine rank and, when
/// the rank is 6, its distinct facet hyperplanes with the wrenches lying on each.
///
/// Exact (T = Exact): CGAL dD triangulation with exact predicates for the combinatorics, facet
/// hyperplanes recomputed from the input by fraction-free integer elimination, coplanar simplices
/// merged, incidence decided exactly, every input re-checked against every facet (a certificate).
/// Filtered (T = Exact, filtered_convex_hull): qhull in double proposes a triangulated boundary,
/// which is certified in exact arithmetic (every simplex on an exact supporting hyperplane, the
/// simplices an oriented cycle whose non-degenerate members all face outwards, hence covering the
/// boundary); the exact engine rebuilds the hull when that certificate fails. Same result as the
/// exact engine, facet for facet.
/// Float (T = Float): qhull in double with its default facet merging; qhull errors are reported,
/// never hidden.

#include <cstddef>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/filter_stats.hpp"
#include "certgrasp/run_control.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

/// One facet: the hyperplane normal . x = offset, normal pointing out of the hull, so that
/// normal . x <= offset for every input wrench x.
/// Exact: normal and offset are coprime integers (as rationals), a canonical form; the facets of
/// an exact hull are sorted by (normal, offset), so both certified engines list them alike.
/// Float: normal is a unit vector (qhull's).
template <class T>
struct HullFacet {
  Wrench<T> normal;
  T offset;
  std::vector<int> on_facet;  ///< input indices on the hyperplane (exact: all of them)
};

template <class T>
struct ConvexHull {
  std::size_t num_points = 0;
  /// Dimension of the affine hull of the points: 6 for a full-dimensional hull, -1 for no points.
  int affine_rank = -1;
  /// Distinct facets; empty unless affine_rank == 6.
  std::vector<HullFacet<T>> facets;
};

/// Affine rank (dimension of the affine hull) of the points, 0..6, or -1 for an empty set.
/// Exact: rational elimination. Float: singular values of the differences to the first point,
/// counted above 1e-12 * max(largest singular value, largest |coordinate|).
template <class T>
int affine_rank(const std::vector<Wrench<T>>& points);

/// CH(points). Exact: decided without tolerance. Float: qhull; throws HullError on qhull failures
/// other than a flat input (which is reported as affine_rank < 6). `control` (run_control.hpp)
/// can stop the run: throws Cancelled when its token asks.
template <class T>
ConvexHull<T> convex_hull(const std::vector<Wrench<T>>& points, const RunControl& control = {});

/// CH(points) by the filtered engine: identical to convex_hull<Exact>(points). `stats` (optional)
/// receives the filter's counts and, when the double hull could not be certified, the reason.
/// Throws Cancelled when the token of `control` asks.
ConvexHull<Exact> filtered_convex_hull(const std::vector<Wrench<Exact>>& points, FilterStats* stats = nullptr,
                                       const RunControl& control = {});

/// CH(points) by the engine of a certified mode: Arithmetic::exact or Arithmetic::filtered.
/// Throws Cancelled when the token of `control` asks.
ConvexHull<Exact> certified_convex_hull(const std::vector<Wrench<Exact>>& points, Arithmetic mode,
                                        FilterStats* stats = nullptr, const RunControl& control = {});

/// Sorts exact facets by (normal, offset): the canonical order of both certified engines.
void sort_facets(ConvexHull<Exact>& hull);

// The two engines (src/hull/exact_hull.cpp, src/hull/float_hull.cpp).
template <>
int affine_rank<Exact>(const std::vector<Wrench<Exact>>& points);
template <>
int affine_rank<Float>(const std::vector<Wrench<Float>>& points);
template <>
ConvexHull<Exact> convex_hull<Exact>(const std::vector<Wrench<Exact>>& points, const RunControl& control);
template <>
ConvexHull<Float> convex_hull<Float>(const std::vector<Wrench<Float>>& points, const RunControl& control);

}  // namespace certgrasp
