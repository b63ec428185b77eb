#include "io/stl_format.hpp"

#include <cstdint>
#include <cstring>

#include "io/text_scan.hpp"

namespace certgrasp::internal {

MeshScan scan_stl(std::string_view text) {
  MeshScan s;
  const SplitLines split = split_lines(text, false);
  const std::vector<Line>& lines = split.lines;
  if (lines.empty() || lines[0].tokens[0] != "solid") {
    s.binary = true;
    return s;
  }
  std::size_t corners = 0;
  bool in_facet = false;
  for (const Line& l : lines) {
    for (std::size_t t = 0; t < l.tokens.size(); ++t) {
      const std::string_view w = l.tokens[t];
      if (w == "facet") {
        in_facet = true;
        corners = 0;
        s.face_lines.push_back(l.number);
      } else if (w == "vertex" && in_facet) {
        ++corners;
        for (std::size_t k = 1; k <= 3; ++k)
          if (t + k >= l.tokens.size() || !is_number(l.tokens[t + k]))
            s.fail(l.number, "facet " + std::to_string(s.face_lines.size() - 1) +
                                 ": a vertex needs 3 finite numeric coordinates");
      } else if (w == "endfacet") {
        if (corners != 3)
          s.fail(l.number, "facet " + std::to_string(s.face_lines.size() - 1) + " has " + std::to_string(corners) +
                               " vertices; an STL facet has 3");
        in_facet = false;
      }
    }
  }
  if (in_facet) s.fail(lines.back().number, "the file ends inside a facet");
  return s;
}

std::optional<std::uint32_t> binary_stl_facets(std::string_view text) {
  if (text.size() < 84 || text.compare(0, 5, "solid") == 0) return std::nullopt;
  std::uint32_t n = 0;
  std::memcpy(&n, text.data() + 80, 4);
  return n;
}

}  // namespace certgrasp::internal
