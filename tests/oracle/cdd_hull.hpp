#pragma once
// An independent exact reference for the 6D convex hull of any number of points (tests only),
// built on cddlib's double description method in GMP rationals (libcddgmp, Debian libcdd-dev).
//
// It shares nothing with the library but the Exact, Wrench and ClosureStatus types (cdd_zone_lp_maximum,
// an exact LP, likewise): the points
// are handed to cddlib as a V-representation and dd_DDMatrix2Poly converts it to an
// H-representation, whose linearity (equation) rows describe the affine hull and whose other
// rows are candidate facets. The affine rank is computed here by plain rational Gaussian
// elimination and cross-checked against the number of equations cddlib finds (6 - rank).
// Redundancy is removed exactly here, not by cddlib's LP-based dd_MatrixCanonicalize (far too
// slow on these degenerate inputs): a row is kept iff the points on it span a 5-flat, duplicates
// after normalisation are merged, and a row some point violates throws, so a misuse of cddlib
// cannot produce a wrong reference silently.
//
// Canonical facet form (the one the library's exact engines promise): the hyperplane
// normal . x = offset with (normal, offset) coprime integers, oriented outwards, so that
// normal . x <= offset for every point; facets sorted by (normal, offset) lexicographically,
// as sort_facets does.
//
// Thread-safe: cddlib is initialised once (std::call_once) and, since it is not documented as
// reentrant (it keeps global constants and statistics counters), calls into it are serialised.

#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp::oracle {

struct CddFacet {
  Wrench<Exact> normal;  ///< coprime integers together with offset; outward
  Exact offset;          ///< normal . x <= offset for every point
};

struct CddHull {
  int affine_rank = -1;          ///< -1 for no points, else 0..6
  std::vector<CddFacet> facets;  ///< distinct; empty unless affine_rank == 6; sorted like sort_facets
};

/// CH(points) by cddlib (V->H conversion in GMP rationals). Throws std::runtime_error when
/// cddlib reports an error or its answer fails the consistency checks above.
CddHull cdd_convex_hull(const std::vector<Wrench<Exact>>& points);

/// Where the origin lies: degenerate if rank < 6, outside if some offset < 0, boundary if the
/// smallest offset is 0, interior otherwise.
ClosureStatus cdd_status(const CddHull& hull);

/// Ferrari-Canny Q^2 = min over facets of offset^2 / |normal|^2 when interior, else 0.
Exact cdd_quality_squared(const CddHull& hull);

/// The LP of the lp inclusion rule solved by cddlib's exact dual simplex (GMP rationals):
/// max s s.t. sum_w lambda_w rows[k][w] - s >= rhs[k] for all k, lambda >= 0, sum lambda = 1.
/// Throws std::runtime_error when cddlib fails or does not report an optimum.
Exact cdd_zone_lp_maximum(const std::vector<std::vector<Exact>>& rows, const std::vector<Exact>& rhs);

}  // namespace certgrasp::oracle
