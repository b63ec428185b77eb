#pragma once
// Point clouds as PLY (ASCII and binary): the vertex element's x y z nx ny nz, parsed by CGAL
// from a stream over the bytes (internal to the library; the format is documented at
// read_point_cloud in certgrasp/mesh/point_cloud.hpp).

#include <string>
#include <string_view>

#include "certgrasp/mesh/point_cloud.hpp"

namespace certgrasp::internal {

/// Reads the cloud in `text`; `path` names it in messages. Throws FileError(path, line, ...)
/// when the header departs from the PLY specification, the vertex element is missing, doubled,
/// lacks x y z or nx ny nz or declares them with a non-float type, an ASCII record is
/// malformed, a list is longer than the file can hold, CGAL cannot parse the data, a value is
/// not finite, a normal is zero, or the cloud is empty or beyond the limits.
PointCloud read_ply_cloud(const std::string& path, std::string_view text, const InputLimits& limits);

}  // namespace certgrasp::internal
