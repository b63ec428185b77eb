#pragma once
// An independent exact reference for the 6D convex hull of a SMALL point set (tests only).
//
// It shares nothing with the library but the Exact and Wrench types: every 6-subset of the
// points is tried, the hyperplane through it is found by plain rational Gaussian elimination
// (the null space of the 6x7 matrix [p_i, -1]), and kept when all points lie on one side.
// Cost: C(n, 6) eliminations, so n is limited to kMaxPoints (designed for n <= 14).
//
// Canonical facet form (the same one the exact engine promises): the hyperplane
// normal . x = offset with (normal, offset) coprime integers, oriented outwards, so that
// normal . x <= offset for every point.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/wrench.hpp"

namespace certgrasp::oracle {

/// The largest input brute_force_hull accepts (C(16, 6) = 8008 subsets).
inline constexpr std::size_t kMaxPoints = 16;

struct Facet {
  std::array<Exact, 6> normal;  ///< coprime integers together with offset
  Exact offset;
  std::vector<int> on_facet;    ///< every input index with normal . x == offset, increasing
};

struct Hull {
  int affine_rank = -1;         ///< -1 for no points, else 0..6
  std::vector<Facet> facets;    ///< distinct; empty unless affine_rank == 6; sorted by key()
};

enum class Status { interior, boundary, outside, degenerate };

std::string to_string(Status s);

/// Affine rank (dimension of the affine hull) by rational elimination; -1 for no points.
/// Any number of points.
int oracle_affine_rank(const std::vector<Wrench<Exact>>& points);

/// All facets by brute force. Throws std::invalid_argument for more than kMaxPoints points.
Hull brute_force_hull(const std::vector<Wrench<Exact>>& points);

/// The canonical form of the hyperplane normal . x = offset: scaled by a POSITIVE rational to
/// coprime integers (orientation kept). Throws std::invalid_argument if all seven are zero.
void canonicalize(std::array<Exact, 6>& normal, Exact& offset);

/// Text key of a facet's hyperplane, "(a1,...,a6)<=b", for sorting and readable diffs.
std::string key(const std::array<Exact, 6>& normal, const Exact& offset);
/// key() plus the incidence set, "(a1,...,a6)<=b on {i,j,...}".
std::string describe(const Facet& f);

/// Where the origin lies with respect to the hull of the points.
Status oracle_status(const std::vector<Wrench<Exact>>& points);
Status oracle_status(const Hull& hull);

/// Ferrari-Canny Q^2 = min over facets of offset^2 / |normal|^2 when the origin is interior,
/// else 0.
Exact oracle_quality_squared(const std::vector<Wrench<Exact>>& points);
Exact oracle_quality_squared(const Hull& hull);

/// True when no two points coincide and every facet holds exactly 6 points (a simplicial hull
/// with no point on a facet it does not span): the inputs on which float engines are reliable.
bool in_general_position(const std::vector<Wrench<Exact>>& points, const Hull& hull);

}  // namespace certgrasp::oracle
