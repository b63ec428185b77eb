// The completeness certificate of a 6D convex hull (proof in
// src/hull/boundary_certificate.hpp and docs/design.md section 3).
//
// With filters, each hyperplane is first tried in the interval form of step 1 (its cofactor
// hyperplane enclosed in intervals, the wrenches on it known from the vertices and the caller's
// affine groups, every other wrench proved strictly on one side); otherwise every sign in step 1
// is first evaluated in double with a proven error bound and only decided in integers when the
// bound does not settle it (always the case for wrenches exactly on a facet); the orientations
// are first evaluated in interval arithmetic. Without filters every sign is decided in integers.
#include "hull/boundary_certificate.hpp"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"
#include "hull/integer_hyperplane.hpp"
#include "numeric/scaled_double.hpp"
#include "run_stage.hpp"

namespace certgrasp::internal {

namespace {


constexpr double kUnit = 0x1p-53;  // unit roundoff of double

using Interval = CGAL::Interval_nt<false>;  // needs upward rounding: CGAL::Protect_FPU_rounding

/// The wrenches rounded to nearest, whether each one is safe for the side filter, and a
/// certified enclosure [round_down, round_up] of every coordinate.
struct DoublePoints {
  explicit DoublePoints(const std::vector<Wrench<Exact>>& points)
      : coords(points.size()), usable(points.size()), lo(points.size()), hi(points.size()) {
    for (std::size_t p = 0; p < points.size(); ++p) {
      bool ok = true;
      for (int i = 0; i < 6; ++i) {
        coords[p][i] = to_double(points[p][i]);
        ok = ok && std::abs(coords[p][i]) <= 0x1p900;  // false for an infinite rounding
        if (!ok) continue;
        const int c = cmp(Exact(coords[p][i]), points[p][i]);
        lo[p][i] = c <= 0 ? coords[p][i] : std::nextafter(coords[p][i], -HUGE_VAL);
        hi[p][i] = c >= 0 ? coords[p][i] : std::nextafter(coords[p][i], HUGE_VAL);
      }
      usable[p] = ok;
    }
  }
  std::vector<std::array<double, 6>> coords;
  std::vector<char> usable;
  std::vector<std::array<double, 6>> lo, hi;
};

/// An enclosure of the determinant of an interval matrix: Gaussian elimination with the pivot of
/// largest lower magnitude; when every candidate pivot interval contains zero, the remaining minor
/// is enclosed by Hadamard's bound (|det| <= product of the row norms). The caller holds
/// CGAL::Protect_FPU_rounding.
Interval interval_determinant(std::array<std::array<Interval, 6>, 6>& m) {
  Interval det(1);
  for (int k = 0; k < 6; ++k) {
    int best = -1;
    double best_mag = 0;
    for (int r = k; r < 6; ++r) {
      const double mag = m[r][k].inf() > 0 ? m[r][k].inf() : (m[r][k].sup() < 0 ? -m[r][k].sup() : 0.0);
      if (mag > best_mag) best = r, best_mag = mag;
    }
    if (best < 0) {
      Interval bound(1);
      for (int r = k; r < 6; ++r) {
        Interval norm2(0);
        for (int j = k; j < 6; ++j) norm2 += CGAL::square(m[r][j]);
        bound *= CGAL::sqrt(norm2);
      }
      return det * Interval(-bound.sup(), bound.sup());
    }
    if (best != k) {
      std::swap(m[k], m[best]);
      det = -det;
    }
    det *= m[k][k];
    for (int i = k + 1; i < 6; ++i) {
      const Interval f = m[i][k] / m[k][k];
      for (int j = k + 1; j < 6; ++j) m[i][j] -= f * m[k][j];
    }
  }
  return det;
}

/// +1 / -1 when the interval proves the sign, 0 otherwise.
int proven_sign(const Interval& x) { return x.inf() > 0 ? 1 : (x.sup() < 0 ? -1 : 0); }

/// An exact hyperplane a.x = b scaled by 2^-E (E = the bit length of the largest normal entry) and
/// truncated to double (numeric/scaled_double.hpp): |a_i| < 1, each entry within 2u relatively
/// plus kScaledFlush of the scaled exact value; unusable when b 2^-E is outside the scaled range.
struct ScaledPlane {
  explicit ScaledPlane(const IntegerHyperplane& h) {
    const internal::ScaledVector<6> s(h.normal);
    a = s.value;
    const std::optional<double> ob = internal::scaled_double(h.offset.get_mpz_t(), s.bits);
    usable = ob.has_value();
    b = ob.value_or(0.0);
  }
  std::array<double, 6> a{};
  double b = 0;
  bool usable = false;
};

/// Sign of a.w - b for wrench p: the double value when its error bound proves the sign, else
/// the exact integer test. Bound: inputs within 2 ulps (plane) and 1/2 ulp (wrench), a 7-term
/// dot product (gamma_7), all below 16 u of the sum of magnitudes, plus an absolute term for
/// scaled entries flushed to zero or underflowed.
int filtered_side(const IntegerPoints& ipts, const DoublePoints& dpts, std::size_t p, const IntegerHyperplane& h,
                  const ScaledPlane& s, bool use_filters, FilterStats& stats) {
  if (!use_filters) return internal::side(ipts, p, h);
  if (s.usable && dpts.usable[p]) {
    const auto& w = dpts.coords[p];
    double value = -s.b, magnitude = std::abs(s.b), coords = 1;
    for (int i = 0; i < 6; ++i) {
      value += s.a[i] * w[i];
      magnitude += std::abs(s.a[i] * w[i]);
      coords += std::abs(w[i]);
    }
    const double bound = 16 * kUnit * magnitude + (0x1p-1000 + 2 * kScaledFlush) * coords;
    if (value > bound || value < -bound) {
      ++stats.filtered;
      return value > 0 ? 1 : -1;
    }
  }
  ++stats.exact_fallbacks;
  return internal::side(ipts, p, h);
}

}  // namespace

/// Checks a proposed boundary and fills a CertifiedBoundary (steps 1-3 of the header).
class Certifier {
public:
  Certifier(const std::vector<Wrench<Exact>>& points, const std::vector<ProposedSimplex>& proposed,
            const std::vector<std::vector<int>>& affine_groups, bool use_filters, CertifiedBoundary& out,
            FilterStats& stats, const RunControl& control)
      : points_(points), out_(out), dpts_(points), use_filters_(use_filters), stats_(stats),
        stage_(control, "certificate", proposed.size()) {
    for (const ProposedSimplex& p : proposed) {
      Simplex s;
      s.v = p.vertices;
      s.group = p.group;
      std::sort(s.v.begin(), s.v.end());
      simplices_.push_back(s);
    }
    if (use_filters_) measure_groups(affine_groups, control);
  }

  /// True when the proposal is certified (out_ then holds the facets), or false with the reason.
  bool run(std::string& reason) {
    if (simplices_.empty()) {
      reason = "no boundary simplices";
      return false;
    }
    for (const Simplex& s : simplices_)
      for (int i = 0; i < 6; ++i)
        if (s.v[i] < 0 || static_cast<std::size_t>(s.v[i]) >= points_.size() || (i > 0 && s.v[i] == s.v[i - 1])) {
          reason = "a proposed simplex does not have six distinct input points";
          return false;
        }
    const bool planes = certify_planes(reason);
    stage_.finish(placed_);
    if (!planes) return false;
    if (!certify_cycle(reason)) return false;
    if (out_.facets_.size() < 7) {
      reason = "fewer than 7 certified facets";
      return false;
    }
    return true;
  }

private:
  using Facet = CertifiedBoundary::Facet;

  /// One proposed simplex: point indices ascending, its group, and the facet it is certified on.
  struct Simplex {
    std::array<int, 6> v;
    long group = 0;
    int facet = -1;
    int orientation = 0;  ///< +1 / -1 relative to the outward normal; 0 unknown (zero volume)
    bool degenerate = false;
  };

  enum class IntervalForm { certified, undecided, separates };

  /// The affine groups of the caller (sets of point indices) with the exact dimension of each
  /// group's affine hull; only groups of dimension at most 4 with a point beyond d + 1 can help
  /// (P5.9). A group of dimension 3 (a soft contact) also proposes its 2D faces with more than
  /// three points, found in double (double_faces); they are groups like any other, their
  /// dimension computed exactly. Indices out of range are ignored.
  void measure_groups(const std::vector<std::vector<int>>& sets, const RunControl& control) {
    groups_of_.assign(points_.size(), {});
    std::vector<std::vector<int>> work = sets;
    std::set<std::vector<int>> seen;
    for (std::size_t next = 0; next < work.size(); ++next) {
      std::vector<int> m;
      for (int p : work[next])
        if (p >= 0 && static_cast<std::size_t>(p) < points_.size()) m.push_back(p);
      std::sort(m.begin(), m.end());
      m.erase(std::unique(m.begin(), m.end()), m.end());
      if (m.size() < 4 || !seen.insert(m).second) continue;
      // A subset's dimension bounds the group's from below: a few points usually rule it out.
      std::vector<Wrench<Exact>> w;
      for (std::size_t i = 0; i < std::min<std::size_t>(m.size(), 12); ++i) w.push_back(points_[m[i]]);
      int dim = internal::exact_affine_rank(w, control);
      if (dim > 4) continue;
      if (w.size() < m.size()) {
        for (std::size_t i = w.size(); i < m.size(); ++i) w.push_back(points_[m[i]]);
        dim = internal::exact_affine_rank(w, control);
      }
      if (dim == 3)
        for (auto& face : double_faces(m)) work.push_back(std::move(face));
      if (dim > 4 || static_cast<int>(m.size()) < dim + 2) continue;  // adds no point beyond the vertices
      for (int p : m) groups_of_[p].push_back(static_cast<int>(group_members_.size()));
      group_members_.push_back(std::move(m));
      group_dim_.push_back(dim);
    }
  }

  /// Candidate 2D faces of a group of at most 64 points spanning a 3D affine space, in double:
  /// the group in coordinates of a Gram-Schmidt basis of its span, and for every triple the points
  /// within a relative 1e-9 of its plane when no point of the group is clearly on each side, if
  /// there are at least four. Only a hint: nothing here is trusted.
  std::vector<std::vector<int>> double_faces(const std::vector<int>& m) const {
    std::vector<std::vector<int>> faces;
    if (m.size() < 5 || m.size() > 64) return faces;
    using V6 = std::array<double, 6>;
    auto diff = [&](int p) {
      V6 d;
      for (int i = 0; i < 6; ++i) d[i] = dpts_.coords[p][i] - dpts_.coords[m[0]][i];
      return d;
    };
    auto dot = [](const V6& a, const V6& b) {
      double s = 0;
      for (int i = 0; i < 6; ++i) s += a[i] * b[i];
      return s;
    };
    std::vector<V6> basis;
    for (int axis = 0; axis < 3; ++axis) {
      V6 best{};
      double best_norm = 0;
      for (int p : m) {
        V6 r = diff(p);
        for (const V6& e : basis) {
          const double c = dot(r, e);
          for (int i = 0; i < 6; ++i) r[i] -= c * e[i];
        }
        const double n = std::sqrt(dot(r, r));
        if (n > best_norm) best = r, best_norm = n;
      }
      if (!(best_norm > 0)) return faces;
      for (double& x : best) x /= best_norm;
      basis.push_back(best);
    }
    std::vector<std::array<double, 3>> y(m.size());
    double diameter = 0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const V6 d = diff(m[i]);
      for (int k = 0; k < 3; ++k) y[i][k] = dot(d, basis[k]);
      diameter = std::max(diameter, std::sqrt(dot(d, d)));
    }
    const double tol = 1e-9 * diameter;
    std::set<std::vector<int>> found;
    const std::size_t n = m.size();
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        for (std::size_t c = b + 1; c < n; ++c) {
          std::array<double, 3> u, v, nrm;
          for (int k = 0; k < 3; ++k) u[k] = y[b][k] - y[a][k], v[k] = y[c][k] - y[a][k];
          nrm = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
          const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
          if (!(len > tol * diameter)) continue;
          std::vector<int> on;
          bool above = false, below = false;
          for (std::size_t p = 0; p < n && !(above && below); ++p) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += nrm[k] * (y[p][k] - y[a][k]);
            d /= len;
            if (d > tol) above = true;
            else if (d < -tol) below = true;
            else on.push_back(m[p]);
          }
          if (!(above && below) && on.size() >= 4) found.insert(on);
        }
    faces.assign(found.begin(), found.end());
    return faces;
  }

  /// The groups holding vertices of v, each with the number of its vertices in v.
  std::vector<std::pair<int, int>> vertex_counts(const std::array<int, 6>& v) const {
    std::vector<std::pair<int, int>> counts;
    if (groups_of_.empty()) return counts;
    for (int p : v)
      for (int g : groups_of_[p]) {
        auto it = std::find_if(counts.begin(), counts.end(), [g](const auto& c) { return c.first == g; });
        if (it == counts.end()) counts.push_back({g, 1});
        else ++it->second;
      }
    return counts;
  }

  /// True when some affine group of dimension d holds d + 2 of the vertices: they are affinely
  /// dependent, so the simplex has zero volume (P5.9) and no sign needs to show it.
  bool known_degenerate(const std::array<int, 6>& v) const {
    for (const auto& [g, count] : vertex_counts(v))
      if (count >= group_dim_[g] + 2) return true;
    return false;
  }

  /// Step 1: a supporting hyperplane for every simplex, shared by the simplices of one qhull group
  /// when they lie on it. With filters each hyperplane is first tried in interval form, else made
  /// in integers. Facets are identified by their exact sets of wrenches on them.
  bool certify_planes(std::string& reason) {
    std::map<long, std::vector<int>> groups;
    for (int s = 0; s < static_cast<int>(simplices_.size()); ++s) groups[simplices_[s].group].push_back(s);
    for (auto& [key, members] : groups) {
      std::vector<int> pending = members;
      while (!pending.empty()) {
        int facet = -1;
        // The interval form from the first simplex that settles it (another one may hold enough
        // vertices of each group on the facet). Without groups only a lone simplex can: the
        // wrenches of a merged facet beyond six are never known without a sign test.
        const bool try_intervals = use_filters_ && (pending.size() == 1 || !group_members_.empty());
        for (std::size_t i = 0; try_intervals && facet < 0 && i < pending.size(); ++i) {
          if (known_degenerate(simplices_[pending[i]].v)) continue;
          if (certify_by_intervals(pending[i], facet) == IntervalForm::separates) {
            reason = "a hyperplane of the proposed boundary separates the wrenches";
            return false;
          }
        }
        std::vector<int> rest;
        for (int s : pending) {
          stage_.step(placed_);
          if (facet < 0) {
            if (known_degenerate(simplices_[s].v)) {
              rest.push_back(s);
              continue;
            }
            IntegerHyperplane h;
            if (!internal::hyperplane_if_independent(out_.ipts_, simplices_[s].v, h)) {
              rest.push_back(s);
              continue;
            }
            ++stats_.exact_planes;
            facet = add_facet(h, reason);
            if (facet < 0) return false;
          }
          if (!place(s, facet)) rest.push_back(s);
        }
        if (facet < 0) {
          // Every remaining simplex has zero volume: each must lie on a facet found elsewhere.
          for (int s : rest) {
            stage_.step(placed_);
            if (!place_on_any(s)) {
              reason = "a zero-volume simplex lies on no certified facet";
              return false;
            }
          }
          break;
        }
        pending.swap(rest);
      }
    }
    return true;
  }

  /// The interval form of step 1 (docs/design.md P5.9) for simplex s: g_k = (-1)^k times the
  /// determinant of the rows (w_v, 1) without column k, enclosed from the certified enclosures of
  /// the wrenches, so that g.(x, 1) = det[(w_v0, 1); ...; (w_v5, 1); (x, 1)]. The wrenches on the
  /// hyperplane are the six vertices and every affine group of dimension d holding d + 1 of them.
  /// When every other wrench has a proven sign of g.(x, 1), all the same, the hyperplane supports
  /// them all: a facet with outward normal -sign g, whose index goes to `facet`.
  IntervalForm certify_by_intervals(int s, int& facet) {
    const auto& v = simplices_[s].v;
    for (int p : v)
      if (!dpts_.usable[p]) return IntervalForm::undecided;
    Facet f;
    f.on.assign(points_.size(), 0);
    for (int p : v) f.on[p] = 1;
    for (const auto& [g, count] : vertex_counts(v))
      if (count >= group_dim_[g] + 1)
        for (int p : group_members_[g]) f.on[p] = 1;
    CGAL::Protect_FPU_rounding<true> upward;
    for (int k = 0; k < 7; ++k) {
      std::array<std::array<Interval, 6>, 6> m;
      for (int r = 0; r < 6; ++r) {
        int c = 0;
        for (int col = 0; col < 7; ++col) {
          if (col == k) continue;
          m[r][c++] = col < 6 ? Interval(dpts_.lo[v[r]][col], dpts_.hi[v[r]][col]) : Interval(1);
        }
      }
      const Interval d = interval_determinant(m);
      f.g[k] = k % 2 ? -d : d;
    }
    int outward = 0;
    bool above = false, below = false;
    for (std::size_t p = 0; p < points_.size(); ++p) {
      if (f.on[p]) continue;
      if (!dpts_.usable[p]) return IntervalForm::undecided;
      Interval side = f.g[6];
      for (int i = 0; i < 6; ++i) side += f.g[i] * Interval(dpts_.lo[p][i], dpts_.hi[p][i]);
      const int sign = proven_sign(side);
      if (sign == 0) return IntervalForm::undecided;
      ++stats_.filtered;
      above |= sign > 0;
      below |= sign < 0;
      outward = sign;
    }
    if (above && below) return IntervalForm::separates;
    if (outward == 0) return IntervalForm::undecided;
    std::vector<int> key = on_set(f.on);
    auto it = index_.find(key);
    if (it != index_.end()) {
      facet = it->second;
      return IntervalForm::certified;
    }
    f.simplex = v;
    f.outward = outward;
    out_.facets_.push_back(std::move(f));
    ++stats_.interval_facets;
    facet = static_cast<int>(out_.facets_.size()) - 1;
    index_.emplace(std::move(key), facet);
    return IntervalForm::certified;
  }

  static std::vector<int> on_set(const std::vector<char>& on) {
    std::vector<int> key;
    for (std::size_t p = 0; p < on.size(); ++p)
      if (on[p]) key.push_back(static_cast<int>(p));
    return key;
  }

  /// Orients h outwards, checks it supports the wrenches, and returns its facet index (an
  /// existing one when the same wrenches lie on a known facet: then it is the same hyperplane);
  /// -1 with `reason` when it separates.
  int add_facet(IntegerHyperplane h, std::string& reason) {
    const ScaledPlane scaled(h);
    std::vector<int> signs(points_.size());
    bool above = false, below = false;
    for (std::size_t p = 0; p < points_.size(); ++p) {
      signs[p] = filtered_side(out_.ipts_, dpts_, p, h, scaled, use_filters_, stats_);
      above |= signs[p] > 0;
      below |= signs[p] < 0;
    }
    if (above && below) {
      reason = "a hyperplane of the proposed boundary separates the wrenches";
      return -1;
    }
    if (!above && !below) {
      reason = "all wrenches lie on one hyperplane";
      return -1;
    }
    if (above) h.negate();
    Facet f;
    f.on.resize(points_.size());
    for (std::size_t p = 0; p < points_.size(); ++p) f.on[p] = signs[p] == 0;
    std::vector<int> key = on_set(f.on);
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    f.plane = std::move(h);
    while (f.plane->normal[f.normal_index] == 0) ++f.normal_index;
    out_.facets_.push_back(std::move(f));
    const int index = static_cast<int>(out_.facets_.size()) - 1;
    index_.emplace(std::move(key), index);
    return index;
  }

  /// Puts simplex s on facet f if its six vertices lie on it, and fixes its orientation: the
  /// cofactor normal of s is c_s times the facet normal; one cofactor entry k with a known
  /// nonzero facet normal entry gives the sign of c_s (for a facet in interval form, an entry
  /// whose enclosure proves its sign, or else the integer hyperplane is made).
  bool place(int s, int f) {
    Simplex& simplex = simplices_[s];
    const Facet& facet = out_.facets_[f];
    for (int p : simplex.v)
      if (!facet.on[p]) return false;
    int k = -1, normal_sign = 0;
    if (!facet.plane) {
      for (int i = 0; i < 6 && k < 0; ++i)
        if (proven_sign(facet.g[i]) != 0) k = i, normal_sign = -facet.outward * proven_sign(facet.g[i]);
    }
    if (k < 0) {
      const IntegerHyperplane& h = out_.plane(static_cast<std::size_t>(f), stats_);
      k = out_.facets_[f].normal_index;
      normal_sign = sgn(h.normal[k]);
    }
    simplex.facet = f;
    ++placed_;
    const int c = known_degenerate(simplex.v) ? 0 : cofactor_sign(simplex.v, k);
    simplex.degenerate = c == 0;
    simplex.orientation = c * normal_sign;
    return true;
  }

  bool place_on_any(int s) {
    for (int f = 0; f < static_cast<int>(out_.facets_.size()); ++f)
      if (place(s, f)) return true;
    return false;
  }

  /// Sign of entry k of the cofactor normal of the ordered points (see hyperplane_if_independent):
  /// (-1)^k times the determinant of the 6x7 rows (W_i, -d_i) without column k, whose sign is
  /// that of the rows (w_i, -1) (d_i > 0): first in intervals, then, if unproven, in integers.
  int cofactor_sign(const std::array<int, 6>& v, int k) {
    if (use_filters_) {
      bool ok = true;
      for (int p : v) ok = ok && dpts_.usable[p] != 0;
      if (ok) {
        CGAL::Protect_FPU_rounding<true> upward;
        std::array<std::array<Interval, 6>, 6> box;
        for (int r = 0; r < 6; ++r) {
          int c = 0;
          for (int col = 0; col < 6; ++col)
            if (col != k) box[r][c++] = Interval(dpts_.lo[v[r]][col], dpts_.hi[v[r]][col]);
          box[r][5] = Interval(-1);
        }
        const int s = proven_sign(interval_determinant(box));
        if (s != 0) {
          ++stats_.filtered;
          return k % 2 ? -s : s;
        }
      }
      ++stats_.exact_fallbacks;
    }
    std::array<std::array<mpz_class, 6>, 6> m;
    for (int r = 0; r < 6; ++r) {
      int c = 0;
      for (int col = 0; col < 7; ++col) {
        if (col == k) continue;
        m[r][c++] = col < 6 ? out_.ipts_.coords[v[r]][col] : mpz_class(-out_.ipts_.denominators[v[r]]);
      }
    }
    const int s = internal::determinant_sign(m);
    return k % 2 ? -s : s;
  }

  /// Steps 2 and 3: ridges in pairs with opposite induced orientations. A simplex with non-zero
  /// volume takes its geometric orientation (cofactor normal outwards: +1), so that every one of
  /// them counts +1 in the degree; the zero-volume ones take what the ridges impose.
  bool certify_cycle(std::string& reason) {
    struct Entry {
      std::array<int, 5> ridge;
      int simplex;
      int parity;  // (-1)^i for the vertex left out
    };
    std::vector<Entry> entries;
    entries.reserve(simplices_.size() * 6);
    bool any_volume = false;
    for (int s = 0; s < static_cast<int>(simplices_.size()); ++s) {
      any_volume |= !simplices_[s].degenerate;
      for (int i = 0; i < 6; ++i) {
        Entry e;
        int k = 0;
        for (int j = 0; j < 6; ++j)
          if (j != i) e.ridge[k++] = simplices_[s].v[j];
        e.simplex = s;
        e.parity = i % 2 ? -1 : 1;
        entries.push_back(e);
      }
    }
    if (!any_volume) {
      reason = "every simplex has zero volume";
      return false;
    }
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.ridge < b.ridge; });
    // adjacent[s]: (t, rel) for each ridge shared only with t, where the cycle needs
    // eps_t = rel eps_s. A ridge in 4, 6, ... simplices (qhull's zero-volume simplices can
    // produce them) only needs the signed sum of its induced orientations to vanish; it is
    // checked once every orientation is known.
    std::vector<std::vector<std::pair<int, int>>> adjacent(simplices_.size());
    std::vector<std::pair<std::size_t, std::size_t>> crowded;
    for (std::size_t i = 0; i < entries.size();) {
      std::size_t j = i;
      while (j < entries.size() && entries[j].ridge == entries[i].ridge) ++j;
      if ((j - i) % 2 != 0) {
        reason = "a ridge of the proposed boundary lies in " + std::to_string(j - i) + " simplices";
        return false;
      }
      if (j - i == 2) {
        // Opposite induced orientations: parity_a eps_a = -parity_b eps_b.
        const int rel = -entries[i].parity * entries[i + 1].parity;
        adjacent[entries[i].simplex].push_back({entries[i + 1].simplex, rel});
        adjacent[entries[i + 1].simplex].push_back({entries[i].simplex, rel});
      } else {
        crowded.push_back({i, j});
      }
      i = j;
    }
    std::vector<int> eps(simplices_.size(), 0);
    std::vector<int> queue;
    for (int s = 0; s < static_cast<int>(simplices_.size()); ++s)
      if (!simplices_[s].degenerate) {
        eps[s] = simplices_[s].orientation;
        queue.push_back(s);
      }
    while (!queue.empty()) {
      const int s = queue.back();
      queue.pop_back();
      for (auto [t, rel] : adjacent[s]) {
        const int want = rel * eps[s];
        if (eps[t] == 0) {
          eps[t] = want;
          queue.push_back(t);
        } else if (eps[t] != want) {
          reason = "the proposed boundary is not an oriented cycle";
          return false;
        }
      }
    }
    for (int e : eps)
      if (e == 0) {
        reason = "a zero-volume simplex could not be oriented";
        return false;
      }
    for (auto [i, j] : crowded) {
      int sum = 0;
      for (std::size_t k = i; k < j; ++k) sum += entries[k].parity * eps[entries[k].simplex];
      if (sum != 0) {
        reason = "the proposed boundary is not a cycle at a ridge of " + std::to_string(j - i) + " simplices";
        return false;
      }
    }
    return true;
  }

  const std::vector<Wrench<Exact>>& points_;
  CertifiedBoundary& out_;
  DoublePoints dpts_;
  bool use_filters_;
  FilterStats& stats_;
  RunStage stage_;
  std::size_t placed_ = 0;  ///< simplices placed on a certified facet
  std::vector<Simplex> simplices_;
  std::map<std::vector<int>, int> index_;  ///< facet by the wrenches on it
  std::vector<std::vector<int>> groups_of_;  ///< the affine groups of each point
  std::vector<std::vector<int>> group_members_;
  std::vector<int> group_dim_;
};

const IntegerHyperplane& CertifiedBoundary::plane(std::size_t k, FilterStats& stats) {
  Facet& f = facets_[k];
  if (f.plane) return *f.plane;
  IntegerHyperplane h;
  CERTGRASP_ASSERT(hyperplane_if_independent(ipts_, f.simplex, h),
                   "the simplex of an interval-certified facet is affinely dependent");
  ++stats.exact_planes;
  if (f.outward < 0) h.negate();
  // Re-check the orientation argument: the outward hyperplane is a positive multiple of
  // (-outward g_0..5, outward g_6), so every sign the enclosure proves must agree.
  for (int i = 0; i < 7; ++i) {
    const int proven = proven_sign(f.g[i]);
    if (proven == 0) continue;
    const int expected = i < 6 ? -f.outward * proven : f.outward * proven;
    CERTGRASP_ASSERT(sgn(i < 6 ? h.normal[i] : h.offset) == expected,
                     "an interval-certified facet's integer hyperplane contradicts its enclosure");
  }
  while (h.normal[f.normal_index] == 0) ++f.normal_index;
  f.plane = std::move(h);
  return *f.plane;
}

int CertifiedBoundary::offset_sign(std::size_t k, FilterStats& stats) {
  const Facet& f = facets_[k];
  if (f.plane) return sgn(f.plane->offset);
  const int proven = proven_sign(f.g[6]);
  if (proven != 0) {
    ++stats.filtered;
    return f.outward * proven;
  }
  ++stats.exact_fallbacks;
  return sgn(plane(k, stats).offset);
}

std::pair<double, double> CertifiedBoundary::quality_squared_enclosure(std::size_t k) const {
  const Facet& f = facets_[k];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (f.plane) {
    const double approx = approximate_quality_squared(f.plane->normal, f.plane->offset);
    if (!std::isnormal(approx)) return {0.0, kInf};
    return {approx / kQualitySquaredSlack, approx * kQualitySquaredSlack};
  }
  CGAL::Protect_FPU_rounding<true> upward;
  Interval norm2(0);
  for (int i = 0; i < 6; ++i) norm2 += CGAL::square(f.g[i]);
  if (!(norm2.inf() > 0)) return {0.0, kInf};
  const Interval q = CGAL::square(f.g[6]) / norm2;
  return {std::max(0.0, q.inf()), q.sup()};
}

std::vector<int> CertifiedBoundary::on_facet(std::size_t k) const {
  const Facet& f = facets_[k];
  std::vector<int> out;
  for (std::size_t p = 0; p < f.on.size(); ++p)
    if (f.on[p]) out.push_back(static_cast<int>(p));
  return out;
}

ConvexHull<Exact> CertifiedBoundary::hull(FilterStats& stats) {
  ConvexHull<Exact> hull;
  hull.num_points = ipts_.size();
  hull.affine_rank = 6;  // a simplex of non-zero volume exists (checked in certify_cycle)
  for (std::size_t k = 0; k < facets_.size(); ++k) {
    const IntegerHyperplane& h = plane(k, stats);
    HullFacet<Exact> out;
    for (int i = 0; i < 6; ++i) out.normal[i] = Exact(h.normal[i]);
    out.offset = Exact(h.offset);
    out.on_facet = on_facet(k);
    hull.facets.push_back(std::move(out));
  }
  sort_facets(hull);
  return hull;
}

bool certify_boundary(const std::vector<Wrench<Exact>>& points, const std::vector<ProposedSimplex>& simplices,
                      bool use_filters, CertifiedBoundary& boundary, std::string& reason, FilterStats& stats,
                      const RunControl& control, const std::vector<std::vector<int>>& affine_groups) {
  boundary = CertifiedBoundary(points);
  Certifier certifier(points, simplices, affine_groups, use_filters, boundary, stats, control);
  if (certifier.run(reason)) return true;
  boundary = CertifiedBoundary{};
  return false;
}

bool certify_boundary(const std::vector<Wrench<Exact>>& points, const std::vector<ProposedSimplex>& simplices,
                      bool use_filters, ConvexHull<Exact>& hull, std::string& reason, FilterStats& stats,
                      const RunControl& control) {
  hull = ConvexHull<Exact>{};
  CertifiedBoundary boundary;
  if (!certify_boundary(points, simplices, use_filters, boundary, reason, stats, control)) return false;
  hull = boundary.hull(stats);
  return true;
}

}  // namespace certgrasp::internal
