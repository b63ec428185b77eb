#pragma once
// Checks and message pieces shared by the point-cloud readers and the contact points of a cloud
// (internal to the library).

#include <cmath>
#include <string>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/vec3.hpp"
#include "io/input_bytes.hpp"

namespace certgrasp::internal {

inline constexpr const char* kNeedColumns = "a point cloud needs six columns x y z nx ny nz";

inline bool finite(const Vec3<double>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

inline bool zero(const Vec3<double>& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

/// "(x, y, z)" with 17 significant digits.
inline std::string format_vec(const Vec3<double>& v) {
  return "(" + format_double(v[0]) + ", " + format_double(v[1]) + ", " + format_double(v[2]) + ")";
}

/// Throws FileError(path, line, ...) when a cloud has more than limits.cloud_points points.
inline void check_cloud_size(const std::string& path, int line, unsigned long long points, const InputLimits& limits) {
  if (points > limits.cloud_points)
    throw FileError(path, line, "the cloud has " + std::to_string(points) + " points, more than " +
                                    limit_text("cloud_points", limits.cloud_points));
}

}  // namespace certgrasp::internal
