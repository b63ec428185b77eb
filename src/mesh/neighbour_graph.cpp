#include "mesh/neighbour_graph.hpp"

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <cstddef>

#include "certgrasp/errors.hpp"

namespace certgrasp::internal {

void knn_graph(const std::vector<Vec3<double>>& pts, int k, std::vector<int>& offsets,
               std::vector<int>& adjacency) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  using Base = CGAL::Search_traits_3<Kernel>;
  using Pmap = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, Pmap, Base>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  using Tree = Search::Tree;
  using Distance = Search::Distance;

  const std::size_t n = pts.size();
  std::vector<Point> points;
  points.reserve(n);
  for (const auto& p : pts) points.emplace_back(p[0], p[1], p[2]);
  Pmap pmap = CGAL::make_property_map(points);
  Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(n),
            Tree::Splitter(), Traits(pmap));
  tree.build();
  const Distance distance(pmap);

  // Directed k nearest of every point.
  const auto ku = static_cast<std::size_t>(k);
  std::vector<int> nearest(n * ku);
  for (std::size_t i = 0; i < n; ++i) {
    // k + 1 nearest, exact search (eps = 0), sorted by distance; then drop i itself, or the
    // farthest when i is hidden among more than k coincident points.
    Search search(tree, points[i], static_cast<unsigned int>(k + 1), 0.0, true, distance);
    std::size_t taken = 0;
    for (auto it = search.begin(); it != search.end() && taken < ku; ++it) {
      const std::size_t j = it->first;
      if (j == i) continue;
      nearest[i * ku + taken++] = static_cast<int>(j);
    }
    CERTGRASP_ASSERT(taken == ku, "k-nearest-neighbour search returned too few points");
  }
  // Symmetric closure: row i holds its own k nearest and every j that chose i; then each row is
  // sorted and deduplicated in place and the rows are compacted.
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    start[i + 1] += ku;
    for (std::size_t t = 0; t < ku; ++t) ++start[static_cast<std::size_t>(nearest[i * ku + t]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<int> rows(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t t = 0; t < ku; ++t) {
      const auto j = static_cast<std::size_t>(nearest[i * ku + t]);
      rows[fill[i]++] = static_cast<int>(j);
      rows[fill[j]++] = static_cast<int>(i);
    }
  offsets.assign(n + 1, 0);
  adjacency.clear();
  adjacency.reserve(rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    auto b = rows.begin() + static_cast<std::ptrdiff_t>(start[i]);
    auto e = rows.begin() + static_cast<std::ptrdiff_t>(start[i + 1]);
    std::sort(b, e);
    adjacency.insert(adjacency.end(), b, std::unique(b, e));
    offsets[i + 1] = static_cast<int>(adjacency.size());
  }
}

}  // namespace certgrasp::internal
