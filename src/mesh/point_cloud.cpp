#include "certgrasp/mesh/point_cloud.hpp"

#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <string_view>

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "io/cloud_values.hpp"
#include "io/input_bytes.hpp"
#include "io/ply_cloud.hpp"
#include "io/text_scan.hpp"
#include "io/xyz_format.hpp"
#include "mesh/scaled_integer.hpp"

namespace certgrasp {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using internal::finite;
using internal::zero;

// ---------------------------------------------------------------------------------------------
// Clouds as contact points

void check_cloud(const PointCloud& cloud) {
  if (cloud.normals.size() != cloud.points.size())
    throw InputError("cloud", "", "the cloud has " + std::to_string(cloud.points.size()) + " points but " +
                                      std::to_string(cloud.normals.size()) + " normals");
  if (cloud.points.size() >= static_cast<std::size_t>(INT_MAX))
    throw InputError("cloud", "", "too many points (more than 2^31 - 1)");
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!finite(cloud.points[i]) || !finite(cloud.normals[i]))
      throw InputError("cloud", std::to_string(i), "point has a non-finite coordinate or normal");
    if (zero(cloud.normals[i])) throw InputError("cloud", std::to_string(i), "point has a zero normal");
  }
}

// Symmetric k-nearest-neighbour graph as sorted CSR.
void knn_graph(const std::vector<Vec3<double>>& pts, int k, std::vector<int>& offsets,
               std::vector<int>& adjacency) {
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

Vec3<Exact> exact_vec(const Vec3<double>& v) {
  return {exact_from_double(v[0], "cloud"), exact_from_double(v[1], "cloud"), exact_from_double(v[2], "cloud")};
}

// Sign of n . (c - p), exactly: a double evaluation with a generous error bound, exact otherwise.
int facing_sign(const Vec3<double>& n, const Vec3<double>& p, const Vec3<double>& cd, const Vec3<Exact>& c) {
  double s = 0, m = 0;
  for (int k = 0; k < 3; ++k) {
    s += n[k] * (cd[k] - p[k]);
    m += std::fabs(n[k]) * (std::fabs(cd[k]) + std::fabs(p[k]));
  }
  // The rounding error of s (c rounded to cd included) is below 8 u m plus underflow terms far
  // below 1e-300; 1e-10 m is a wide margin.
  if (std::isfinite(s) && std::isfinite(m) && m > 1e-200 && std::fabs(s) > 1e-10 * m)
    return s > 0 ? 1 : -1;
  const Vec3<Exact> en = exact_vec(n), ep = exact_vec(p);
  return sgn(dot(en, c - ep));
}

}  // namespace

// ---------------------------------------------------------------------------------------------

CloudFormat cloud_format_of(const std::string& path) {
  const std::string ext = internal::lower(std::filesystem::path(path).extension().string());
  if (ext == ".ply") return CloudFormat::ply;
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts") return CloudFormat::xyz;
  throw FileError(path, 0,
                  (ext.empty() ? std::string("the file name has no extension")
                               : "unknown point-cloud format '" + ext + "'") +
                      " (expected .ply, .xyz, .txt or .pts, any case)");
}

namespace {

PointCloud read_cloud_bytes(const std::string& name, CloudFormat format, std::string_view bytes) {
  PointCloud cloud =
      format == CloudFormat::ply ? internal::read_ply_cloud(name, bytes) : internal::read_xyz_cloud(name, bytes);
  internal::check_cloud_size(name, 0, cloud.points.size());
  return cloud;
}

}  // namespace

PointCloud read_point_cloud(const std::string& path) {
  const CloudFormat format = cloud_format_of(path);
  return read_cloud_bytes(path, format, internal::read_input_file(path, "point-cloud"));
}

PointCloud read_point_cloud(std::istream& in, CloudFormat format, const std::string& name_for_messages) {
  return read_cloud_bytes(name_for_messages, format, internal::read_input_stream(in, name_for_messages));
}

CloudNormals parse_cloud_normals(std::string_view text) {
  if (text == "inward") return CloudNormals::inward;
  if (text == "outward") return CloudNormals::outward;
  throw InputError("cloud-normals", std::string(text), "expected 'inward' or 'outward'");
}

std::string to_string(CloudNormals normals) {
  switch (normals) {
    case CloudNormals::inward: return "inward";
    case CloudNormals::outward: return "outward";
  }
  return "?";
}

Vec3<Exact> cloud_centroid(const PointCloud& cloud) {
  if (cloud.points.empty()) throw GeometryError("the point cloud is empty: it has no centroid");
  // Exact sum on integers times a common power of two, as for meshes.
  Mesh as_mesh;
  as_mesh.vertices = cloud.points;
  const ScaledIntegerVertices iv = scaled_integer_vertices(as_mesh);
  Vec3<mpz_class> sum{0, 0, 0};
  for (const auto& v : iv.coords)
    for (int k = 0; k < 3; ++k) sum[k] += v[k];
  const Exact count(static_cast<unsigned long>(cloud.points.size()));
  Vec3<Exact> c;
  for (int k = 0; k < 3; ++k) {
    c[k] = times_power_of_two(sum[k], iv.exponent) / count;
    c[k].canonicalize();
  }
  return c;
}

template <class T>
ContactPointSet<T> cloud_contact_points(const PointCloud& cloud, const CloudOptions& options,
                                        std::vector<std::string>* notes) {
  check_cloud(cloud);
  const int k = options.neighbours;
  if (k < 1 || k > 64)
    throw InputError("neighbours", std::to_string(k), "must be in [1, 64]");
  if (static_cast<std::size_t>(k) >= cloud.size())
    throw InputError("neighbours", std::to_string(k),
                     "must be smaller than the number of points (" + std::to_string(cloud.size()) + ")");
  if (options.given != CloudNormals::inward && options.given != CloudNormals::outward)
    throw InputError("cloud-normals", std::to_string(static_cast<int>(options.given)), "invalid value");
  const bool flip = options.given == CloudNormals::outward;

  // Orientation check against the centroid, on the inward normals.
  const Vec3<Exact> c = cloud_centroid(cloud);
  const Vec3<double> cd = vec3_from_exact<double>(c);
  std::size_t away = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    Vec3<double> n = cloud.normals[i];
    if (flip) n = {-n[0], -n[1], -n[2]};
    if (facing_sign(n, cloud.points[i], cd, c) < 0) ++away;
  }
  const std::string counts = std::to_string(away) + " of " + std::to_string(cloud.size());
  if (2 * away > cloud.size()) {
    const CloudNormals other = flip ? CloudNormals::inward : CloudNormals::outward;
    throw GeometryError(
        "the point-cloud normals look reversed (outward taken for inward): " + counts +
        " normals, taken as inward (declared " + to_string(options.given) +
        "), point away from the cloud's centroid; the file's normals seem to be " + to_string(other) +
        ": declare them " + to_string(other));
  }

  ContactPointSet<T> out;
  out.kind = PointKind::cloud;
  out.exact_normals = false;
  out.points.resize(cloud.size());
  out.normals.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    Vec3<double> n = cloud.normals[i];
    if (flip) n = {-n[0], -n[1], -n[2]};
    if constexpr (is_exact_v<T>) {
      out.points[i] = exact_vec(cloud.points[i]);
      out.normals[i] = exact_vec(n);
    } else {
      out.points[i] = cloud.points[i];
      out.normals[i] = n;
    }
  }
  knn_graph(cloud.points, k, out.neighbour_offsets, out.neighbours);

  if (notes) {
    notes->push_back(std::string("point-cloud normals are taken as given (estimates from the file, not exact "
                                 "surface normals)") +
                     (flip ? "; the file's outward normals are negated" : "; the file's normals are inward"));
    if (away > 0)
      notes->push_back(counts + " inward cloud normals point away from the cloud's centroid "
                                "(n . (c - p) < 0; expected where the object is not convex)");
  }
  return out;
}

template ContactPointSet<Exact> cloud_contact_points<Exact>(const PointCloud&, const CloudOptions&,
                                                             std::vector<std::string>*);
template ContactPointSet<double> cloud_contact_points<double>(const PointCloud&, const CloudOptions&,
                                                               std::vector<std::string>*);

}  // namespace certgrasp
