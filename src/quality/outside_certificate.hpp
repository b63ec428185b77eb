#pragma once
// A cheap proof that the origin is outside CH(W), on interval enclosures of the wrenches
// (docs/design.md P3.3): a direction a with a.w > 0 for every w, and an interval elimination that
// shows W has affine rank 6. Used by the batch quality before the exact hull.

#include <vector>

#include <CGAL/Interval_nt.h>

#include "certgrasp/wrench.hpp"

namespace certgrasp::internal {

/// True when, for every wrench set W with one point in each box of `boxes`, the origin is
/// outside CH(W) and W has affine rank 6, i.e. its exact status is `outside`. False when this
/// test cannot show it (nothing is claimed then). Must run under CGAL::Protect_FPU_rounding<true>.
bool certify_outside(const std::vector<Wrench<CGAL::Interval_nt<false>>>& boxes);

}  // namespace certgrasp::internal
