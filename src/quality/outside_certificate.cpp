#include "quality/outside_certificate.hpp"

#include <array>
#include <cmath>

namespace certgrasp::internal {

namespace {

using Interval = CGAL::Interval_nt<false>;
constexpr int kGilbertIterations = 64;

double dot(const std::array<double, 6>& a, const std::array<double, 6>& b) {
  double s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * b[i];
  return s;
}

/// Step 1: a.w > 0 on every box, for the direction `a` (taken as exact doubles).
bool separates(const std::array<double, 6>& a, const std::vector<Wrench<Interval>>& boxes) {
  for (const auto& w : boxes) {
    Interval s = Interval(a[0]) * w[0];
    for (int i = 1; i < 6; ++i) s += Interval(a[i]) * w[i];
    if (!(s.inf() > 0)) return false;
  }
  return true;
}

/// Step 2: six rows of (w_i - w_0) whose interval elimination keeps pivots that exclude 0.
bool rank_six(const std::vector<Wrench<Interval>>& boxes) {
  std::vector<std::array<Interval, 6>> rows;
  for (std::size_t i = 1; i < boxes.size(); ++i) {
    std::array<Interval, 6> r;
    for (int k = 0; k < 6; ++k) r[k] = boxes[i][k] - boxes[0][k];
    rows.push_back(r);
  }
  std::array<bool, 6> used_col{};
  std::vector<bool> used_row(rows.size(), false);
  for (int step = 0; step < 6; ++step) {
    // The pivot: the entry farthest from 0 (by its smaller end) among unused rows and columns.
    double best = 0;
    std::size_t pr = 0;
    int pc = -1;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (used_row[r]) continue;
      for (int c = 0; c < 6; ++c) {
        if (used_col[c]) continue;
        const Interval& x = rows[r][c];
        const double m = x.inf() > 0 ? x.inf() : (x.sup() < 0 ? -x.sup() : 0);
        if (m > best) best = m, pr = r, pc = c;
      }
    }
    if (pc < 0) return false;
    used_row[pr] = true;
    used_col[static_cast<std::size_t>(pc)] = true;
    const std::array<Interval, 6> p = rows[pr];
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (used_row[r]) continue;
      const Interval f = rows[r][pc] / p[pc];
      for (int c = 0; c < 6; ++c)
        if (!used_col[c]) rows[r][c] -= f * p[c];
    }
  }
  return true;
}

}  // namespace

bool certify_outside(const std::vector<Wrench<Interval>>& boxes) {
  if (boxes.size() < 7) return false;
  std::vector<std::array<double, 6>> mid(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (int k = 0; k < 6; ++k) {
      const double lo = boxes[i][k].inf(), hi = boxes[i][k].sup();
      if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
      mid[i][k] = lo / 2 + hi / 2;
    }
  // A separating direction from Gilbert's iteration towards the point of CH(mid) nearest the
  // origin (only a candidate: step 1 checks it on the boxes).
  std::array<double, 6> x = mid[0];
  bool found = false;
  for (int it = 0; it < kGilbertIterations; ++it) {
    std::size_t j = 0;
    double low = dot(x, mid[0]);
    for (std::size_t i = 1; i < mid.size(); ++i) {
      const double d = dot(x, mid[i]);
      if (d < low) low = d, j = i;
    }
    if (low > 0 && separates(x, boxes)) {
      found = true;
      break;
    }
    std::array<double, 6> step;
    for (int k = 0; k < 6; ++k) step[k] = mid[j][k] - x[k];
    const double len2 = dot(step, step);
    if (!(len2 > 0)) return false;
    const double t = std::min(1.0, std::max(0.0, -dot(x, step) / len2));
    if (t == 0) return false;  // x is (numerically) the nearest point: no better direction
    for (int k = 0; k < 6; ++k) x[k] += t * step[k];
  }
  return found && rank_six(boxes);
}

}  // namespace certgrasp::internal
