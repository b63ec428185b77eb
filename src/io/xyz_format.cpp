#include "io/xyz_format.hpp"

#include <charconv>
#include <climits>
#include <optional>
#include <system_error>
#include <utility>

#include "certgrasp/errors.hpp"
#include "io/cloud_values.hpp"
#include "io/text_scan.hpp"

namespace certgrasp::internal {

PointCloud read_xyz_cloud(const std::string& path, std::string_view text, const InputLimits& limits) {
  PointCloud cloud;
  std::vector<std::string_view> tokens;
  std::optional<std::pair<int, long long>> count_line;  // (line, value) of a leading count line
  bool first = true;
  for_each_line(text, [&](int number, std::string_view line) {
    if (auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    tokenize(line, tokens);
    if (tokens.empty()) return true;
    const bool was_first = first;
    first = false;
    if (was_first && tokens.size() == 1) {
      long long n = -1;
      const auto r = std::from_chars(tokens[0].data(), tokens[0].data() + tokens[0].size(), n);
      if (r.ec == std::errc() && r.ptr == tokens[0].data() + tokens[0].size() && n >= 0) {
        count_line = {number, n};
        return true;
      }
    }
    if (tokens.size() != 6) {
      if (tokens.size() == 3)
        throw FileError(path, number, "3 columns (x y z): the point has no normal; " +
                                          std::string(kNeedColumns));
      throw FileError(path, number, "expected 6 columns x y z nx ny nz, got " +
                                        std::to_string(tokens.size()));
    }
    Vec3<double> p{}, n{};
    for (int k = 0; k < 6; ++k) {
      double& dst = k < 3 ? p[k] : n[k - 3];
      if (auto err = parse_double(tokens[k], dst)) {
        static const char* const names[] = {"x", "y", "z", "nx", "ny", "nz"};
        throw FileError(path, number, std::string("column ") + std::to_string(k + 1) + " (" +
                                          names[k] + "): " + *err);
      }
    }
    if (zero(n)) throw FileError(path, number, "the normal " + format_vec(n) + " is the zero vector");
    if (cloud.points.size() >= static_cast<std::size_t>(INT_MAX))
      throw FileError(path, number, "too many points (more than 2^31 - 1)");
    check_cloud_size(path, number, cloud.points.size() + 1, limits);
    cloud.points.push_back(p);
    cloud.normals.push_back(n);
    return true;
  });
  if (count_line) {
    if (static_cast<unsigned long long>(count_line->second) != cloud.points.size())
      throw FileError(path, count_line->first,
                      "expected 6 columns x y z nx ny nz, got 1 (read as a point count, it says " +
                          std::to_string(count_line->second) + " but the file has " +
                          std::to_string(cloud.points.size()) + " points)");
    cloud.notes.push_back("line " + std::to_string(count_line->first) + " is a point count (" +
                          std::to_string(count_line->second) + "), as in .pts files");
  }
  if (cloud.points.empty()) throw FileError(path, 0, "the file holds no points");
  return cloud;
}

}  // namespace certgrasp::internal
