#include "io/obj_format.hpp"

#include <algorithm>
#include <iterator>
#include <optional>

#include "io/text_scan.hpp"

namespace certgrasp::internal {

namespace {

// The leading integer of an OBJ face corner "v", "v/vt", "v//vn", "v/vt/vn".
std::optional<long long> obj_corner(std::string_view t) {
  return as_integer(t.substr(0, t.find('/')));
}

}  // namespace

MeshScan scan_obj(std::string_view text) {
  MeshScan s;
  const SplitLines split = split_lines(text, true);
  const std::vector<Line>& lines = split.lines;
  static const char* const ignored[] = {
      "vt", "vn", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp",
      "mtllib", "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat",
      "con", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "surf_1",
      "q0_1", "q1_1", "curv2d_1", "surf_2", "q0_2", "q1_2", "curv2d_2", "bsp", "bzp", "cdc", "cdp",
      "res"};
  std::size_t nv_total = 0;
  for (const Line& l : lines)
    if (l.tokens[0] == "v") ++nv_total;
  std::size_t nv = 0;
  for (const Line& l : lines) {
    std::string_view kw = l.tokens[0];
    if (kw == "v") {
      const std::size_t i = nv++;
      s.vertex_lines.push_back(l.number);
      for (std::size_t k = 1; k <= 3; ++k) {
        if (k >= l.tokens.size()) {
          s.fail(l.number, "vertex " + std::to_string(i) + " has fewer than 3 coordinates");
          break;
        }
        if (!is_number(l.tokens[k])) {
          s.fail(l.number, "vertex " + std::to_string(i) + ": coordinate " + quote(l.tokens[k]) +
                               " is not a finite number");
          break;
        }
      }
    } else if (kw == "f") {
      const std::size_t j = s.face_lines.size();
      s.face_lines.push_back(l.number);
      const long long corners = static_cast<long long>(l.tokens.size()) - 1;
      if (!valid_face_size(corners)) s.fail(l.number, face_size_error(j, corners));
      for (std::size_t k = 1; k < l.tokens.size(); ++k) {
        auto idx = obj_corner(l.tokens[k]);
        if (!idx || *idx == 0) {
          s.fail(l.number, "face " + std::to_string(j) + ": vertex reference " + quote(l.tokens[k]) +
                               " is not a nonzero integer");
        } else if ((*idx > 0 && static_cast<std::size_t>(*idx) > nv_total) ||
                   (*idx < 0 && static_cast<std::size_t>(-*idx) > nv)) {
          s.fail(l.number, index_error(j, *idx, *idx > 0 ? nv_total : nv, true));
        }
      }
    } else if (std::find(std::begin(ignored), std::end(ignored), kw) == std::end(ignored)) {
      s.fail(l.number, "unsupported OBJ statement " + quote(kw));
    }
  }
  if (s.face_lines.empty()) s.fail(0, "no faces");
  return s;
}

}  // namespace certgrasp::internal
