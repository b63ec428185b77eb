#pragma once
// The completeness certificate of a 6D convex hull (docs/design.md section 3, proof P3), shared by the
// exact and the filtered engines: whichever engine proposes the boundary simplices, its facet list
// is accepted only when this check passes, so neither CGAL nor qhull is taken on trust.
//
//  1. every simplex lies on an exact hyperplane through input points, and every input wrench is on
//     or below it (a supporting hyperplane, facing out of the hull);
//  2. the simplices form an oriented cycle: the induced orientations on every 5-vertex ridge sum
//     to zero; the orientation of a simplex of non-zero volume is fixed by geometry, that of a
//     zero-volume one propagated over two-simplex ridges;
//  3. every simplex of non-zero volume is oriented with its outward normal.
// Then the map of the cycle into the boundary of CH(W) (a 5-sphere) has a degree, every
// non-degenerate simplex counts +1, so the degree is at least one and every boundary point is
// covered: the distinct hyperplanes are exactly the facets of CH(W).
//
// Step 1 comes in two forms (docs/design.md section 5, P5.9). The exact form builds the hyperplane
// in fraction-free integers and decides each wrench's side in integers behind a double filter.
// The interval form, tried first with filters, encloses the hyperplane's cofactors in intervals;
// the wrenches on it are known without a sign test (the six vertices, and every affine group of
// the caller, such as one contact's wrenches, of dimension d holding d + 1 vertices), and every
// other wrench is proved strictly on one side. Facets are identified by the exact set of wrenches
// on them, and a facet's integer hyperplane is made only when a caller asks for it.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <CGAL/Interval_nt.h>

#include "certgrasp/filter_stats.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "hull/integer_hyperplane.hpp"

namespace certgrasp::internal {

/// A boundary simplex proposed by an engine: six input indices (any order) and a group; the
/// simplices of one group (qhull: one merged facet) are tried on a shared hyperplane first.
struct ProposedSimplex {
  std::array<int, 6> vertices;
  long group = 0;
};

/// The certified facets of CH(points), each with its exact outward hyperplane or, when the
/// interval form of step 1 proved it, with an enclosure of that hyperplane and the integer form
/// made on first use. Holds the points in integer form (not a reference to them).
class CertifiedBoundary {
public:
  using Interval = CGAL::Interval_nt<false>;

  CertifiedBoundary() = default;
  explicit CertifiedBoundary(const std::vector<Wrench<Exact>>& points) : ipts_(points) {}

  std::size_t size() const { return facets_.size(); }
  std::size_t num_points() const { return ipts_.size(); }
  /// Facet k's outward hyperplane a.x = b (a.x <= b for every point), coprime integers; made in
  /// integers the first time it is asked for (counted in `stats`).
  const IntegerHyperplane& plane(std::size_t k, FilterStats& stats);
  /// Whether facet k's integer hyperplane exists yet.
  bool has_plane(std::size_t k) const { return facets_[k].plane.has_value(); }
  /// Sign of facet k's offset b: +1 when the origin lies strictly inside its half-space. From the
  /// enclosure when it proves the sign, else from the integer hyperplane.
  int offset_sign(std::size_t k, FilterStats& stats);
  /// A certified enclosure [lo, hi] of b^2 / |a|^2 for facet k (hi may be infinite; lo >= 0).
  std::pair<double, double> quality_squared_enclosure(std::size_t k) const;
  /// Input indices on facet k, ascending.
  std::vector<int> on_facet(std::size_t k) const;
  /// The hull these facets prove: every integer hyperplane made, canonical order.
  ConvexHull<Exact> hull(FilterStats& stats);

private:
  friend class Certifier;
  struct Facet {
    std::optional<IntegerHyperplane> plane;  ///< outward, lowest terms, once made
    int normal_index = 0;                    ///< with a plane: an index k with plane->normal[k] != 0
    std::vector<char> on;                    ///< on[p]: wrench p lies on the hyperplane (exact)
    // Interval form: the hyperplane g.(x, 1) = 0 of `simplex` (ascending), with g_k = (-1)^k
    // det(rows (w_v, 1) without column k) enclosed in `g`; every point off it has
    // sign(g.(x, 1)) = outward.
    std::array<int, 6> simplex{};
    std::array<Interval, 7> g{};
    int outward = 0;  ///< 0 for the exact form
  };
  IntegerPoints ipts_;
  std::vector<Facet> facets_;
};

/// Certifies that `simplices` cover the boundary of CH(points) (steps 1-3 above). On success fills
/// `boundary` (rank 6, at least 7 distinct facets) and returns true; otherwise returns false with
/// `reason`. `use_filters`: signs are first evaluated in double or intervals with proven error
/// bounds, and the interval form of step 1 is tried (counted in `stats`); false decides every
/// sign in integers and makes every hyperplane. `affine_groups` (optional sets of point indices,
/// which may overlap) are hints whose affine dimension is computed exactly and used by the
/// interval form.
/// `control` is polled per proposed simplex (stage "certificate"; throws Cancelled).
bool certify_boundary(const std::vector<Wrench<Exact>>& points, const std::vector<ProposedSimplex>& simplices,
                      bool use_filters, CertifiedBoundary& boundary, std::string& reason, FilterStats& stats,
                      const RunControl& control = {}, const std::vector<std::vector<int>>& affine_groups = {});

/// As above, returning the certified hull (every hyperplane made, canonical order).
bool certify_boundary(const std::vector<Wrench<Exact>>& points, const std::vector<ProposedSimplex>& simplices,
                      bool use_filters, ConvexHull<Exact>& hull, std::string& reason, FilterStats& stats,
                      const RunControl& control = {});

/// The filtered engine's boundary (src/hull/filtered_hull.cpp): qhull 'Qt' on the wrenches rounded
/// to double, certified with filters (and the affine groups, as above). False with `reason` when
/// qhull fails or the certificate does (the caller then uses the exact engine). Counts the hull in
/// `stats.hulls`.
bool filtered_boundary(const std::vector<Wrench<Exact>>& points, CertifiedBoundary& boundary, std::string& reason,
                       FilterStats& stats, const RunControl& control = {},
                       const std::vector<std::vector<int>>& affine_groups = {});

}  // namespace certgrasp::internal
