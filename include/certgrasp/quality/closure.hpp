#pragma once
/// @file
/// Force-closure status and Ferrari-Canny quality (docs/design.md section 3).

#include <cstddef>
#include <string>
#include <vector>

#include "certgrasp/enum_names.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/run_control.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp {

/// Where the origin lies with respect to CH(W). Force closure <=> interior.
enum class ClosureStatus {
  interior,   ///< origin strictly inside: force closure
  boundary,   ///< origin on a facet
  outside,    ///< origin outside CH(W)
  degenerate  ///< affine rank of W < 6 (see ClosureResult::rank)
};

/// Names "interior", "boundary", "outside" and "degenerate" (to_string(ClosureStatus)).
template <>
struct EnumNames<ClosureStatus> {
  static constexpr std::string_view field = "status";
  static constexpr std::array<EnumName<ClosureStatus>, 4> names{{
      {ClosureStatus::interior, "interior"},
      {ClosureStatus::boundary, "boundary"},
      {ClosureStatus::outside, "outside"},
      {ClosureStatus::degenerate, "degenerate"}}};
};

template <class T>
struct ClosureResult {
  ClosureStatus status = ClosureStatus::degenerate;
  int rank = -1;                 ///< affine rank of W (0..6; -1 for no wrenches)
  T quality_squared = T(0);      ///< Q^2 = min_k offset_k^2 / |normal_k|^2 when interior, else 0
  double quality = 0;            ///< Q as the nearest double (exact mode: correctly rounded sqrt)
  int closest_facet = -1;        ///< index of a facet reaching the minimum, -1 unless interior (or no hull)
  /// Interior: the facet reaching the minimum (exact: the first such in canonical order, so
  /// every certified engine reports the same one); empty otherwise.
  HullFacet<T> closest_plane;
  std::size_t num_facets = 0;
  bool force_closure() const { return status == ClosureStatus::interior; }
};

/// Status and quality from a computed hull.
template <class T>
ClosureResult<T> evaluate_closure(const ConvexHull<T>& hull);

/// The same result as evaluate_closure(hull); in Arithmetic::filtered the minimum over the facets
/// is found in double with a proven relative error bound, and only the facets the bound cannot
/// rule out are compared in rationals (counted in `stats`).
ClosureResult<Exact> evaluate_closure(const ConvexHull<Exact>& hull, Arithmetic mode, FilterStats* stats = nullptr);

/// Status and quality of CH(points) in a certified mode (Arithmetic::exact or ::filtered),
/// without returning the hull: the same status, rank, facet count, Q^2 and closest_plane as
/// evaluate_closure(certified_convex_hull(points, mode)); closest_facet is -1 (there is no hull
/// to index). Filtered: facets certified from interval enclosures (docs/design.md P5.9) get
/// integer hyperplanes only where the status or the minimum needs them (counted in `stats`).
/// Throws Cancelled when the token of `control` asks.
ClosureResult<Exact> certified_closure(const std::vector<Wrench<Exact>>& points, Arithmetic mode,
                                       FilterStats* stats = nullptr, const RunControl& control = {});

/// The same for a wrench set whose wrenches are tagged by contact: in filtered mode the wrenches
/// of one contact form an affine group, and so does each set of wrench indices in `groups`; the
/// certificate computes each group's dimension exactly (the sets are hints, never trusted), looks
/// for the 2D faces of 3D groups (soft contacts) itself, and then knows which wrenches lie on a
/// facet without a sign test (P5.9). The answer is the same; only the work differs.
ClosureResult<Exact> certified_closure(const WrenchSet<Exact>& wrenches, Arithmetic mode,
                                       FilterStats* stats = nullptr, const RunControl& control = {},
                                       const std::vector<std::vector<int>>& groups = {});

/// The nearest double to sqrt(q), q >= 0, correctly rounded.
double sqrt_nearest(const Exact& q);

}  // namespace certgrasp
