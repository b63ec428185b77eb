#pragma once
// The linear program of the lp inclusion rule (docs/design.md P4.7, P4.8): is some convex
// combination of a point's wrenches strictly inside all half-spaces of a primitive zone?

#include <vector>

#include "certgrasp/arithmetic.hpp"

namespace certgrasp::internal {

/// A rational t with t >= 0 and t^2 >= x, within about 2^-62 relatively of sqrt(x) (x >= 0):
/// MPFR's square root rounded upward at 64 bits of an argument rounded upward, re-checked by
/// squaring (an InternalError if the check fails). P4.8.
Exact sqrt_upper_bound(const Exact& x);

/// s* = max s subject to sum_w lambda_w rows[k][w] - s >= rhs[k] for every k, lambda >= 0,
/// sum_w lambda_w = 1 (at least one column and one row). Exact: solved exactly by CGAL's
/// QP_solver (each row scaled to integers, ET = Gmpz). Float: the double data solved exactly
/// (ET = Gmpzf) and the optimum rounded to double.
Exact zone_lp_optimum(const std::vector<std::vector<Exact>>& rows, const std::vector<Exact>& rhs);
double zone_lp_optimum(const std::vector<std::vector<double>>& rows, const std::vector<double>& rhs);

}  // namespace certgrasp::internal
