#include "certgrasp/report/region_ply.hpp"

#include "certgrasp/errors.hpp"
#include "certgrasp/mesh/mesh_io.hpp"

namespace certgrasp::report {

const std::vector<Rgb>& region_palette() {
  static const std::vector<Rgb> palette{{228, 26, 28},  {55, 126, 184}, {77, 175, 74},   {152, 78, 163},
                                        {255, 127, 0},  {166, 86, 40},  {247, 129, 191}, {0, 170, 170}};
  return palette;
}

std::vector<Rgb> region_colors(const GraspObject& object, const std::vector<std::vector<int>>& regions,
                               const std::vector<int>& contacts) {
  const std::size_t n = object.num_points();
  auto check = [&](int p, const char* what) {
    if (p < 0 || static_cast<std::size_t>(p) >= n)
      throw InputError(what, std::to_string(p), "is not a point of the object (" + std::to_string(n) + " points)");
    return static_cast<std::size_t>(p);
  };
  std::vector<Rgb> colors(n, kBackgroundColor);
  const auto& palette = region_palette();
  for (std::size_t i = 0; i < regions.size(); ++i)
    for (int p : regions[i]) colors[check(p, "regions")] = palette[i % palette.size()];
  for (int p : contacts) colors[check(p, "contacts")] = kContactColor;
  return colors;
}

void write_region_ply(const std::string& path, const GraspObject& object,
                      const std::vector<std::vector<int>>& regions, const std::vector<int>& contacts) {
  const std::vector<Rgb> colors = region_colors(object, regions, contacts);
  const Mesh& mesh = object.mesh();
  switch (object.point_kind()) {
    case PointKind::faces: write_ply(path, mesh, &colors); break;
    case PointKind::vertices: write_ply(path, mesh, nullptr, &colors); break;
    case PointKind::cloud: write_points_ply(path, mesh.vertices, colors); break;
  }
}

}  // namespace certgrasp::report
