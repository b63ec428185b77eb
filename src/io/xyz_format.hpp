#pragma once
// Point clouds as text (.xyz, .txt, .pts): six numbers x y z nx ny nz per line (internal to the
// library; the format is documented at read_point_cloud in certgrasp/mesh/point_cloud.hpp).

#include <string>
#include <string_view>

#include "certgrasp/mesh/point_cloud.hpp"

namespace certgrasp::internal {

/// Reads the cloud in `text`; `path` names it in messages. Throws FileError(path, line, ...)
/// for a wrong number of columns, a malformed, NaN or infinite number, a zero normal, a wrong
/// leading count line, too many points, or no point at all.
PointCloud read_xyz_cloud(const std::string& path, std::string_view text, const InputLimits& limits);

}  // namespace certgrasp::internal
