// Exact 6D convex hull: CGAL's dD triangulation (Epeck_d, exact predicates) proposes the boundary
// simplices; the completeness certificate (src/hull/boundary_certificate.hpp) recomputes the facet
// hyperplanes from the input wrenches in integers, checks that they support every wrench, that the
// simplices form an outward-oriented cycle, and so proves that the facet list is complete.
#ifndef CGAL_USE_GMPXX
#define CGAL_USE_GMPXX 1
#endif

#include <CGAL/Epeck_d.h>
#include <CGAL/Triangulation.h>

#include <algorithm>
#include <numeric>

#include "certgrasp/errors.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "hull/boundary_certificate.hpp"
#include "hull/integer_hyperplane.hpp"
#include "run_stage.hpp"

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
ConvexHull<Exact> convex_hull<Exact>(const std::vector<Wrench<Exact>>& points, const RunControl& control) {
  ConvexHull<Exact> hull;
  hull.num_points = points.size();
  hull.affine_rank = internal::exact_affine_rank(points, control);
  if (hull.affine_rank < 6) return hull;

  Triangulation tri(6);
  Triangulation::Full_cell_handle hint;
  internal::RunStage stage(control, "exact hull", points.size());
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    stage.step(static_cast<std::size_t>(i));
    const std::size_t before = tri.number_of_vertices();
    Triangulation::Vertex_handle v = tri.insert(to_cgal(points[i]), hint);
    if (tri.number_of_vertices() != before) v->data() = i;
    hint = v->full_cell();
  }
  stage.finish(points.size());
  CERTGRASP_ASSERT(tri.current_dimension() == 6, "CGAL and the exact rank disagree on dimension");

  // The boundary simplices: the finite vertices of every infinite full cell. CGAL's answer is
  // not taken on trust: the completeness certificate (supporting hyperplanes, oriented cycle,
  // outward orientation; docs/design.md section 3) proves it, deciding every sign in integers.
  std::vector<internal::ProposedSimplex> simplices;
  for (auto c = tri.full_cells_begin(); c != tri.full_cells_end(); ++c) {
    if (!tri.is_infinite(c)) continue;
    internal::ProposedSimplex s;
    int k = 0;
    for (int j = 0; j <= 6; ++j) {
      auto v = c->vertex(j);
      if (!tri.is_infinite(v)) {
        CERTGRASP_ASSERT(k < 6, "an infinite full cell must have 6 finite vertices");
        s.vertices[k++] = v->data();
      }
    }
    CERTGRASP_ASSERT(k == 6, "an infinite full cell must have 6 finite vertices");
    simplices.push_back(s);
  }
  std::string reason;
  FilterStats unused;
  if (!internal::certify_boundary(points, simplices, false, hull, reason, unused, control))
    throw InternalError("exact hull: CGAL's boundary failed the completeness certificate: " + reason);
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
                                        FilterStats* stats, const RunControl& control) {
  switch (mode) {
    case Arithmetic::exact: return convex_hull<Exact>(points, control);
    case Arithmetic::filtered: return filtered_convex_hull(points, stats, control);
    case Arithmetic::floating: break;
  }
  throw InternalError("certified_convex_hull: the float mode is not certified");
}

}  // namespace certgrasp
