#include "certgrasp/mesh/point_cloud.hpp"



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
#include "mesh/neighbour_graph.hpp"
#include "mesh/scaled_integer.hpp"

namespace certgrasp {

namespace {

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

PointCloud read_cloud_bytes(const std::string& name, CloudFormat format, std::string_view bytes,
                            const InputLimits& limits) {
  bytes = internal::skip_bom(bytes);
  if (format == CloudFormat::xyz) internal::check_text_lines(name, bytes, limits);
  PointCloud cloud = format == CloudFormat::ply ? internal::read_ply_cloud(name, bytes, limits)
                                                : internal::read_xyz_cloud(name, bytes, limits);
  internal::check_cloud_size(name, 0, cloud.points.size(), limits);
  return cloud;
}

}  // namespace

PointCloud read_point_cloud(const std::string& path, const InputLimits& limits) {
  const CloudFormat format = cloud_format_of(path);
  return read_cloud_bytes(path, format, internal::read_input_file(path, "point-cloud", limits, true), limits);
}

PointCloud read_point_cloud(std::istream& in, CloudFormat format, const std::string& name_for_messages,
                            const InputLimits& limits) {
  return read_cloud_bytes(name_for_messages, format, internal::read_input_stream(in, name_for_messages, limits, true, true),
                          limits);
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
  internal::knn_graph(cloud.points, k, out.neighbour_offsets, out.neighbours);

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
