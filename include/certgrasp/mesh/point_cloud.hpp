#pragma once
/// @file
/// Point clouds with normals as grasp objects (the paper's "a cloud or a mesh of points"): reading
/// PLY / XYZ files, the contact points of a cloud with k-nearest-neighbour adjacency, and the
/// cloud's reference point.
///
/// A cloud's normals are taken as given: they are estimates (whatever produced the file), not
/// exact surface normals, and every output that uses them must say so. Coordinates are read as
/// the nearest double (text) or as stored (binary) and are exact rationals from there on, as for
/// meshes (docs/design.md section 1).

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/enum_names.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/mesh/contact_points.hpp"
#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// Points with one normal each, as read from a file (normals in the file's orientation, not
/// normalised).
struct PointCloud {
  std::vector<Vec3<double>> points;   ///< finite coordinates
  std::vector<Vec3<double>> normals;  ///< finite, nonzero; normals.size() == points.size()
  std::vector<std::string> notes;     ///< what the reader did (ignored elements, ...), in order

  std::size_t size() const { return points.size(); }
};

/// Point-cloud file formats.
enum class CloudFormat {
  ply,  ///< .ply: ASCII, binary_little_endian or binary_big_endian
  xyz   ///< .xyz, .txt, .pts: text, six numbers per line
};

/// The format of a point-cloud file by its extension, case-insensitive (.ply; .xyz, .txt,
/// .pts). Throws FileError(path, 0, reason) when the name has no extension or an unknown one.
CloudFormat cloud_format_of(const std::string& path);

/// Reads a point cloud with normals; the format is chosen by the extension, case-insensitive:
///  - .ply (ASCII, binary_little_endian or binary_big_endian; parsing is CGAL's): the `vertex`
///    element must have float or double properties x y z nx ny nz (other properties and
///    elements, e.g. faces, are ignored; a note says so). ASCII values become the nearest double
///    (a property declared `float` the nearest float); binary values are taken as stored.
///  - .xyz, .txt, .pts (text): one point per line, six whitespace-separated numbers
///    x y z nx ny nz, each the nearest double (decimal only: no hex, no nan/inf). '#' starts a
///    comment to the end of the line; blank lines are skipped. A first data line holding a
///    single integer equal to the number of points (the usual .pts count line) is accepted and
///    noted.
/// Throws FileError(path, line, reason) (line 0 when unknown or binary) when the file is missing
/// or unreadable, the extension is unknown, the file holds no point, a line has the wrong number
/// of columns (three columns: "no normals"), a number is malformed, NaN or infinite (or
/// overflows a double), the PLY vertex element lacks nx/ny/nz or x/y/z (or declares them with
/// an integer type), the PLY data ends early, a normal is the zero vector, a text file holds a NUL
/// byte (the message gives its line and column), and beyond `limits` (file_bytes or stream_bytes, line_bytes,
/// cloud_points). A UTF-8 byte order mark at the start is skipped.
PointCloud read_point_cloud(const std::string& path, const InputLimits& limits = InputLimits::from_environment());

/// Reads a point cloud of `format` from the rest of `in` (read to its end once, then parsed as
/// read_point_cloud(path) parses a file's bytes: same result, same errors).
/// `name_for_messages` stands for the file name in errors.
/// Throws FileError(name_for_messages, line, reason) when reading the stream fails, more than
/// limits.stream_bytes bytes are left in it (the reading stops there), and in every case in which read_point_cloud(path)
/// throws for the same bytes.
PointCloud read_point_cloud(std::istream& in, CloudFormat format, const std::string& name_for_messages,
                            const InputLimits& limits = InputLimits::from_environment());

/// How the normals of a cloud file are oriented.
enum class CloudNormals {
  inward,  ///< normals point into the object: used as they are
  outward  ///< normals point out of the object (the usual convention): negated
};

/// Names "inward" and "outward" (to_string(CloudNormals)).
template <>
struct EnumNames<CloudNormals> {
  static constexpr std::string_view field = "cloud-normals";
  static constexpr std::array<EnumName<CloudNormals>, 2> names{{
      {CloudNormals::inward, "inward"}, {CloudNormals::outward, "outward"}}};
};
/// Parses "inward" or "outward"; throws InputError otherwise.
inline CloudNormals parse_cloud_normals(std::string_view text) { return parse_enum<CloudNormals>(text); }

struct CloudOptions {
  int neighbours = 8;                          ///< k of the k-nearest-neighbour graph, [1, 64]
  CloudNormals given = CloudNormals::outward;  ///< orientation of the file's normals
};

/// The contact points of a cloud: kind = PointKind::cloud, points[i] = cloud.points[i] (exactly,
/// for T = Exact), normals[i] = the INWARD normal (cloud.normals[i], negated when
/// options.given == outward), exact_normals = false.
///
/// Neighbours: the symmetric k-nearest-neighbour graph, i ~ j iff j is among the k nearest
/// points of i or i among the k nearest of j (Euclidean distance evaluated in double by CGAL's
/// Orthogonal_k_neighbor_search on a Kd_tree; ties broken arbitrarily but deterministically).
/// A point is never its own neighbour; coincident points (duplicates, distance 0) are ordinary
/// neighbours. Each point has at least k neighbours; lists are ascending, without repetitions.
/// The graph only steers the region growing; no certificate depends on it.
///
/// Orientation check: with c = cloud_centroid(cloud) (exact; signs decided exactly, a double
/// filter with exact fallback), a point is "away" when its inward normal n has n . (c - p) < 0.
/// If more than half of the points are away, throws GeometryError (the normals look like the
/// opposite orientation: give the other CloudNormals value). Otherwise, if some are, a note
/// gives their count (expected on non-convex objects).
///
/// Appends to *notes (when not null) that cloud normals are taken as given (not exact) and the
/// orientation notes; cloud.notes are NOT copied (the caller reports them).
/// Throws InputError when k is outside [1, 64] or k >= the number of points, or when `cloud`
/// is malformed (sizes differ, a non-finite value, a zero normal). Explicitly instantiated for
/// Exact and double.
template <class T>
ContactPointSet<T> cloud_contact_points(const PointCloud& cloud, const CloudOptions& options,
                                        std::vector<std::string>* notes);

/// The exact arithmetic mean of the points: the reference point c for clouds.
///
/// The paper (and docs/design.md section 1, for meshes) uses the object's centre of mass. A cloud has
/// no solid, hence no centre of mass; the mean of the sample points is the substitute (it equals
/// the centre of mass only for suitably uniform samples of suitably symmetric objects). Users
/// who know the centre of mass should give it (ObjectOptions::center). Throws GeometryError for an
/// empty cloud and InputError for a non-finite coordinate.
Vec3<Exact> cloud_centroid(const PointCloud& cloud);

}  // namespace certgrasp
