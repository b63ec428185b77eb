// Exact 6D convex hull: CGAL's dD triangulation (Epeck_d, exact predicates) supplies the
// combinatorics; the facet hyperplanes are recomputed here from the input wrenches by
// fraction-free integer elimination, merged, oriented, and every input point is re-checked
// against every facet, so the output is certified by construction.
#ifndef CGAL_USE_GMPXX
#define CGAL_USE_GMPXX 1
#endif

#include <CGAL/Epeck_d.h>
#include <CGAL/Triangulation.h>

#include <algorithm>
#include <numeric>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/internal/integer_hyperplane.hpp"

namespace certgrasp {

template <>
int affine_rank<Exact>(const std::vector<Wrench<Exact>>& points) {
  return internal::exact_affine_rank(points);
}

namespace {

using Kernel = CGAL::Epeck_d<CGAL::Dimension_tag<6>>;
using VertexBase = CGAL::Triangulation_vertex<Kernel, int>;
using CellBase = CGAL::Triangulation_full_cell<Kernel>;
using Tds = CGAL::Triangulation_data_structure<CGAL::Dimension_tag<6>, VertexBase, CellBase>;
using Triangulation = CGAL::Triangulation<Kernel, Tds>;

Kernel::Point_d to_cgal(const Wrench<Exact>& w) {
  std::array<Kernel::FT, 6> c;
  for (int i = 0; i < 6; ++i) c[i] = Kernel::FT(w[i]);
  return Kernel::Point_d(c.begin(), c.end());
}

}  // namespace

template <>
ConvexHull<Exact> convex_hull<Exact>(const std::vector<Wrench<Exact>>& points) {
  ConvexHull<Exact> hull;
  hull.num_points = points.size();
  hull.affine_rank = internal::exact_affine_rank(points);
  if (hull.affine_rank < 6) return hull;

  const internal::IntegerPoints ipts(points);

  Triangulation tri(6);
  Triangulation::Full_cell_handle hint;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const std::size_t before = tri.number_of_vertices();
    Triangulation::Vertex_handle v = tri.insert(to_cgal(points[i]), hint);
    if (tri.number_of_vertices() != before) v->data() = i;
    hint = v->full_cell();
  }
  CERTGRASP_ASSERT(tri.current_dimension() == 6, "CGAL and the exact rank disagree on dimension");

  // facets_of[v]: indices of facets already found that contain input point v.
  std::vector<std::vector<int>> facets_of(points.size());
  std::vector<std::vector<char>> on_facet_mask;
  std::array<int, 6> simplex;
  for (auto c = tri.full_cells_begin(); c != tri.full_cells_end(); ++c) {
    if (!tri.is_infinite(c)) continue;
    int k = 0;
    for (int j = 0; j <= 6; ++j) {
      auto v = c->vertex(j);
      if (!tri.is_infinite(v)) simplex[k++] = v->data();
    }
    CERTGRASP_ASSERT(k == 6, "an infinite full cell must have 6 finite vertices");

    bool known = false;
    for (int f : facets_of[simplex[0]]) {
      const auto& mask = on_facet_mask[f];
      if (std::all_of(simplex.begin() + 1, simplex.end(), [&](int p) { return mask[p] != 0; })) {
        known = true;
        break;
      }
    }
    if (known) continue;

    internal::IntegerHyperplane h = internal::hyperplane_through(ipts, simplex);
    // Orient outwards and certify: every input point on or below the hyperplane.
    std::vector<int> signs(points.size());
    bool any_above = false, any_below = false;
    for (std::size_t p = 0; p < points.size(); ++p) {
      signs[p] = internal::side(ipts, p, h);
      any_above |= signs[p] > 0;
      any_below |= signs[p] < 0;
    }
    CERTGRASP_ASSERT(!(any_above && any_below), "a hull facet separates input points");
    CERTGRASP_ASSERT(any_above || any_below, "a facet hyperplane contains every point");
    if (any_above) {
      h.negate();
      for (int& s : signs) s = -s;
    }
    const int fi = static_cast<int>(hull.facets.size());
    HullFacet<Exact> facet;
    std::vector<char> mask(points.size(), 0);
    for (std::size_t p = 0; p < points.size(); ++p) {
      if (signs[p] == 0) {
        mask[p] = 1;
        facet.on_facet.push_back(static_cast<int>(p));
        facets_of[p].push_back(fi);
      }
    }
    for (int i = 0; i < 6; ++i) facet.normal[i] = Exact(h.normal[i]);
    facet.offset = Exact(h.offset);
    hull.facets.push_back(std::move(facet));
    on_facet_mask.push_back(std::move(mask));
  }
  CERTGRASP_ASSERT(hull.facets.size() >= 7, "a 6D polytope has at least 7 facets");
  sort_facets(hull);
  return hull;
}

void sort_facets(ConvexHull<Exact>& hull) {
  std::sort(hull.facets.begin(), hull.facets.end(), [](const HullFacet<Exact>& a, const HullFacet<Exact>& b) {
    for (int i = 0; i < 6; ++i)
      if (a.normal[i] != b.normal[i]) return a.normal[i] < b.normal[i];
    return a.offset < b.offset;
  });
}

ConvexHull<Exact> certified_convex_hull(const std::vector<Wrench<Exact>>& points, Arithmetic mode,
                                        FilterStats* stats) {
  switch (mode) {
    case Arithmetic::exact: return convex_hull<Exact>(points);
    case Arithmetic::filtered: return filtered_convex_hull(points, stats);
    case Arithmetic::floating: break;
  }
  throw InternalError("certified_convex_hull: the float mode is not certified");
}

}  // namespace certgrasp
