#include "certgrasp/mesh/nearest_point.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <boost/iterator/counting_iterator.hpp>

#include <cmath>
#include <string>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

Point point_of(const Vec3<double>& v) { return {v[0], v[1], v[2]}; }

std::vector<int> nearest_faces(const GraspObject& object, const std::vector<Point>& queries,
                               const std::vector<int>& usable) {
  using Triangle = Kernel::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  const Mesh& mesh = object.mesh();
  std::vector<Triangle> triangles;
  triangles.reserve(usable.size());
  for (const int f : usable) {
    const auto& t = mesh.faces[static_cast<std::size_t>(f)];
    triangles.emplace_back(point_of(mesh.vertices[static_cast<std::size_t>(t[0])]),
                           point_of(mesh.vertices[static_cast<std::size_t>(t[1])]),
                           point_of(mesh.vertices[static_cast<std::size_t>(t[2])]));
  }
  const Tree tree(triangles.cbegin(), triangles.cend());
  std::vector<int> out;
  out.reserve(queries.size());
  for (const Point& q : queries) {
    const auto hit = tree.closest_point_and_primitive(q);
    out.push_back(usable[static_cast<std::size_t>(hit.second - triangles.cbegin())]);
  }
  return out;
}

std::vector<int> nearest_vertices(const GraspObject& object, const std::vector<Point>& queries,
                                  const std::vector<int>& usable) {
  using Base = CGAL::Search_traits_3<Kernel>;
  using Pmap = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, Pmap, Base>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  using Tree = Search::Tree;
  std::vector<Point> points;
  points.reserve(usable.size());
  for (const int i : usable) points.push_back(point_of(object.float_points().points[static_cast<std::size_t>(i)]));
  Pmap pmap = CGAL::make_property_map(points);
  Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(points.size()),
            Tree::Splitter(), Traits(pmap));
  tree.build();
  const Search::Distance distance(pmap);
  std::vector<int> out;
  out.reserve(queries.size());
  for (const Point& q : queries) {
    const Search search(tree, q, 1, 0.0, true, distance);
    out.push_back(usable[search.begin()->first]);
  }
  return out;
}

}  // namespace

std::vector<int> nearest_points(const GraspObject& object, const std::vector<Vec3<double>>& queries) {
  std::vector<Point> q;
  q.reserve(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    for (const double x : queries[i])
      if (!std::isfinite(x))
        throw InputError("points", std::to_string(x), "query " + std::to_string(i) + " is not a finite point");
    q.push_back(point_of(queries[i]));
  }
  std::vector<int> usable;
  for (int i = 0; i < static_cast<int>(object.num_points()); ++i)
    if (object.usable(i)) usable.push_back(i);
  if (usable.empty()) throw GeometryError("the object has no usable contact point");
  if (q.empty()) return {};
  return object.point_kind() == PointKind::faces ? nearest_faces(object, q, usable)
                                                 : nearest_vertices(object, q, usable);
}

}  // namespace certgrasp
