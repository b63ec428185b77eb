#include "oracle/brute_force_hull.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

namespace certgrasp::oracle {

namespace {

using Row = std::vector<Exact>;
using Matrix = std::vector<Row>;

/// Reduced row echelon form in place; returns the pivot column of each pivot row.
std::vector<std::size_t> rref(Matrix& m) {
  std::vector<std::size_t> pivots;
  if (m.empty()) return pivots;
  const std::size_t cols = m[0].size();
  std::size_t r = 0;
  for (std::size_t c = 0; c < cols && r < m.size(); ++c) {
    std::size_t p = r;
    while (p < m.size() && m[p][c] == 0) ++p;
    if (p == m.size()) continue;
    std::swap(m[r], m[p]);
    const Exact inv = 1 / m[r][c];
    for (std::size_t j = c; j < cols; ++j) m[r][j] *= inv;
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (i == r || m[i][c] == 0) continue;
      const Exact f = m[i][c];
      for (std::size_t j = c; j < cols; ++j) m[i][j] -= f * m[r][j];
    }
    pivots.push_back(c);
    ++r;
  }
  return pivots;
}

Exact evaluate(const std::array<Exact, 6>& a, const Wrench<Exact>& x) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * x[i];
  return s;
}

Exact squared_norm(const std::array<Exact, 6>& a) {
  Exact s = 0;
  for (int i = 0; i < 6; ++i) s += a[i] * a[i];
  return s;
}

}  // namespace

std::string to_string(Status s) {
  switch (s) {
    case Status::interior: return "interior";
    case Status::boundary: return "boundary";
    case Status::outside: return "outside";
    case Status::degenerate: return "degenerate";
  }
  return "?";
}

int oracle_affine_rank(const std::vector<Wrench<Exact>>& points) {
  if (points.empty()) return -1;
  Matrix m;
  for (std::size_t p = 1; p < points.size(); ++p) {
    Row r(6);
    for (int i = 0; i < 6; ++i) r[i] = points[p][i] - points[0][i];
    m.push_back(std::move(r));
  }
  return static_cast<int>(rref(m).size());
}

void canonicalize(std::array<Exact, 6>& normal, Exact& offset) {
  mpz_class den = 1, g = 0;
  auto visit = [&](Exact& q) {
    q.canonicalize();
    mpz_lcm(den.get_mpz_t(), den.get_mpz_t(), q.get_den_mpz_t());
  };
  for (auto& a : normal) visit(a);
  visit(offset);
  for (auto& a : normal) a *= den;
  offset *= den;
  for (const auto& a : normal) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), a.get_num_mpz_t());
  mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), offset.get_num_mpz_t());
  if (g == 0) throw std::invalid_argument("canonicalize: zero hyperplane");
  for (auto& a : normal) a /= g;
  offset /= g;
}

std::string key(const std::array<Exact, 6>& normal, const Exact& offset) {
  std::string s = "(";
  for (int i = 0; i < 6; ++i) s += (i ? "," : "") + normal[i].get_str();
  return s + ")<=" + offset.get_str();
}

std::string describe(const Facet& f) {
  std::string s = key(f.normal, f.offset) + " on {";
  for (std::size_t i = 0; i < f.on_facet.size(); ++i)
    s += (i ? "," : "") + std::to_string(f.on_facet[i]);
  return s + "}";
}

Hull brute_force_hull(const std::vector<Wrench<Exact>>& points) {
  const std::size_t n = points.size();
  if (n > kMaxPoints)
    throw std::invalid_argument("brute_force_hull: " + std::to_string(n) + " points (at most " +
                                std::to_string(kMaxPoints) + ")");
  Hull hull;
  hull.affine_rank = oracle_affine_rank(points);
  if (hull.affine_rank < 6) return hull;

  std::map<std::string, Facet> found;
  std::array<std::size_t, 6> idx;
  // Enumerate 6-subsets idx[0] < ... < idx[5] in lexicographic order.
  for (int i = 0; i < 6; ++i) idx[i] = static_cast<std::size_t>(i);
  for (;;) {
    Matrix m;
    for (std::size_t r : idx) {
      Row row(7);
      for (int i = 0; i < 6; ++i) row[i] = points[r][i];
      row[6] = -1;
      m.push_back(std::move(row));
    }
    const auto pivots = rref(m);
    if (pivots.size() == 6) {
      // One free column f; null vector x with x_f = 1, x_pivot(r) = -m[r][f].
      std::size_t f = 0;
      while (std::find(pivots.begin(), pivots.end(), f) != pivots.end()) ++f;
      std::array<Exact, 7> x;
      for (auto& v : x) v = 0;
      x[f] = 1;
      for (std::size_t r = 0; r < 6; ++r) x[pivots[r]] = -m[r][f];
      // x = (a, b) with a . p - b = 0 on the six points.
      std::array<Exact, 6> a;
      for (int i = 0; i < 6; ++i) a[i] = x[i];
      Exact b = x[6];
      bool above = false, below = false;
      for (const auto& p : points) {
        const int s = sgn(Exact(evaluate(a, p) - b));
        above |= s > 0;
        below |= s < 0;
      }
      if (!(above && below)) {
        // Rank 6 guarantees some point off the hyperplane; orient so that it is below.
        if (above) {
          for (auto& v : a) v = -v;
          b = -b;
        }
        canonicalize(a, b);
        const std::string k = key(a, b);
        if (!found.count(k)) {
          Facet facet{a, b, {}};
          for (std::size_t p = 0; p < n; ++p)
            if (evaluate(a, points[p]) == b) facet.on_facet.push_back(static_cast<int>(p));
          found.emplace(k, std::move(facet));
        }
      }
    }
    // Next subset.
    int i = 5;
    while (i >= 0 && idx[i] == n - 6 + static_cast<std::size_t>(i)) --i;
    if (i < 0) break;
    ++idx[i];
    for (int j = i + 1; j < 6; ++j) idx[j] = idx[j - 1] + 1;
  }
  for (auto& [k, f] : found) hull.facets.push_back(std::move(f));
  return hull;
}

Status oracle_status(const Hull& hull) {
  if (hull.affine_rank < 6) return Status::degenerate;
  bool on = false;
  for (const auto& f : hull.facets) {
    if (f.offset < 0) return Status::outside;
    if (f.offset == 0) on = true;
  }
  return on ? Status::boundary : Status::interior;
}

Status oracle_status(const std::vector<Wrench<Exact>>& points) {
  return oracle_status(brute_force_hull(points));
}

Exact oracle_quality_squared(const Hull& hull) {
  if (oracle_status(hull) != Status::interior) return 0;
  Exact best = -1;
  for (const auto& f : hull.facets) {
    const Exact q = f.offset * f.offset / squared_norm(f.normal);
    if (best < 0 || q < best) best = q;
  }
  return best;
}

Exact oracle_quality_squared(const std::vector<Wrench<Exact>>& points) {
  return oracle_quality_squared(brute_force_hull(points));
}

bool in_general_position(const std::vector<Wrench<Exact>>& points, const Hull& hull) {
  std::set<std::array<Exact, 6>> distinct(points.begin(), points.end());
  if (distinct.size() != points.size()) return false;
  if (hull.affine_rank != 6) return false;
  return std::all_of(hull.facets.begin(), hull.facets.end(),
                     [](const Facet& f) { return f.on_facet.size() == 6; });
}

}  // namespace certgrasp::oracle
