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

}  // namespace certgrasp
