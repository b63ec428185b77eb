#include "certgrasp/mesh/mesh.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

// One directed use of an undirected edge {lo, hi} by a face.
struct EdgeUse {
  int lo, hi;
  int face;
  bool forward;  // the face traverses lo -> hi
};

// Builds CSR (offsets, values) from (row, value) pairs; rows in [0, rows). Values per row are
// sorted ascending and deduplicated.
void build_csr(std::size_t rows, std::vector<std::pair<int, int>>& pairs, std::vector<int>& offsets,
               std::vector<int>& values) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  offsets.assign(rows + 1, 0);
  for (const auto& p : pairs) ++offsets[static_cast<std::size_t>(p.first) + 1];
  for (std::size_t r = 0; r < rows; ++r) offsets[r + 1] += offsets[r];
  values.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) values[k] = pairs[k].second;
}

}  // namespace

MeshTopology mesh_topology(const Mesh& mesh) {
  const std::size_t nv = mesh.vertices.size(), nf = mesh.faces.size();
  if (nf > static_cast<std::size_t>(INT_MAX) / 3 || nv > static_cast<std::size_t>(INT_MAX))
    throw InputError("mesh", std::to_string(nf), "too many faces or vertices for int indices");
  MeshTopology topo;
  std::vector<EdgeUse> uses;
  uses.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv)
        throw InputError("mesh", std::to_string(t[k]),
                         "face " + std::to_string(f) + " has a vertex index out of range [0, " +
                             std::to_string(nv) + ")");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++topo.repeated_vertex_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      int u = t[k], v = t[(k + 1) % 3];
      uses.push_back({std::min(u, v), std::max(u, v), static_cast<int>(f), u < v});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& a, const EdgeUse& b) {
    if (a.lo != b.lo) return a.lo < b.lo;
    if (a.hi != b.hi) return a.hi < b.hi;
    return a.face < b.face;
  });

  std::vector<std::pair<int, int>> face_pairs, vertex_pairs;
  face_pairs.reserve(3 * nf);
  vertex_pairs.reserve(uses.size());
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    long balance = 0;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) {
      balance += uses[j].forward ? 1 : -1;
      ++j;
    }
    const std::size_t count = j - i;
    ++topo.num_edges;
    if (count == 1) ++topo.boundary_edges;
    if (count >= 3) ++topo.non_manifold_edges;
    if (count >= 2 && balance != 0) ++topo.inconsistent_edges;
    vertex_pairs.emplace_back(uses[i].lo, uses[i].hi);
    vertex_pairs.emplace_back(uses[i].hi, uses[i].lo);
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = i; b < j; ++b)
        if (uses[a].face != uses[b].face) face_pairs.emplace_back(uses[a].face, uses[b].face);
    i = j;
  }
  build_csr(nf, face_pairs, topo.face_neighbour_offsets, topo.face_neighbours);
  build_csr(nv, vertex_pairs, topo.vertex_neighbour_offsets, topo.vertex_neighbours);
  return topo;
}

ScaledIntegerVertices scaled_integer_vertices(const Mesh& mesh) {
  // Each finite nonzero double is m * 2^k with m an odd integer, |m| < 2^53.
  struct Split {
    std::int64_t m;
    long k;
  };
  std::vector<Split> split;
  split.reserve(3 * mesh.vertices.size());
  long min_k = std::numeric_limits<long>::max();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      double x = mesh.vertices[i][c];
      if (!std::isfinite(x))
        throw InputError("mesh", format_double(x),
                         "vertex " + std::to_string(i) + " has a non-finite coordinate");
      if (x == 0) {
        split.push_back({0, 0});
        continue;
      }
      int e;
      double f = std::frexp(x, &e);                                // x = f 2^e, 0.5 <= |f| < 1
      auto m = static_cast<std::int64_t>(std::ldexp(f, 53));    // exact: |m| < 2^53
      long k = static_cast<long>(e) - 53;
      int tz = __builtin_ctzll(static_cast<unsigned long long>(m < 0 ? -m : m));
      m >>= tz;  // arithmetic shift of an exact multiple of 2^tz: exact for negatives too
      k += tz;
      split.push_back({m, k});
      min_k = std::min(min_k, k);
    }
  }
  ScaledIntegerVertices out;
  out.exponent = min_k == std::numeric_limits<long>::max() ? 0 : min_k;
  out.coords.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const Split& s = split[3 * i + static_cast<std::size_t>(c)];
      mpz_class& z = out.coords[i][c];
      z = static_cast<long>(s.m);
      if (s.m != 0) mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<unsigned long>(s.k - out.exponent));
    }
  }
  return out;
}

Exact times_power_of_two(const mpz_class& q, long e) {
  Exact r(q);
  if (e > 0)
    mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<unsigned long>(e));
  else if (e < 0)
    mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<unsigned long>(-e));
  return r;
}

}  // namespace certgrasp
