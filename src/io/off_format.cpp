#include "io/off_format.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include "certgrasp/errors.hpp"
#include "io/buffer_stream.hpp"
#include "io/cgal_guards.hpp"
#include "io/text_scan.hpp"

namespace certgrasp::internal {

MeshScan scan_off(std::string_view text) {
  MeshScan s;
  const SplitLines split = split_lines(text, true);
  const std::vector<Line>& lines = split.lines;
  if (lines.empty()) {
    s.fail(0, "empty file");
    return s;
  }
  std::size_t li = 0;
  const Line& head = lines[0];
  std::string_view kw = head.tokens[0];
  if (kw.size() < 3 || kw.substr(kw.size() - 3) != "OFF") {
    s.fail(head.number, "missing OFF header (got " + quote(kw) + ")");
    return s;
  }
  const bool homogeneous = kw.find('4') != std::string_view::npos;
  const std::string_view prefix = kw.substr(0, kw.size() - 3);
  const bool colours = prefix.find('C') != std::string_view::npos;
  const std::size_t h = homogeneous ? 1 : 0;
  // Where CGAL expects the colours of a vertex: after the coordinates and the normals; the two
  // texture coordinates of ST files are not separated from them here (as in CGAL).
  const std::size_t colour_at = 3 + h + (prefix.find('N') != std::string_view::npos ? 3 + h : 0);
  const std::size_t texture = prefix.find("ST") != std::string_view::npos ? 2 + h : 0;
  bool vertex_colours = false, face_colours = false;
  std::size_t ti = 1;
  if (head.tokens.size() > 1 && head.tokens[1] == "BINARY") {
    s.binary = true;
    return s;
  }
  // Three counts (vertices, faces, edges), possibly over several lines.
  std::vector<long long> counts;
  int count_line = head.number;
  while (counts.size() < 3 && li < lines.size()) {
    const Line& l = lines[li];
    while (ti < l.tokens.size() && counts.size() < 3) {
      auto v = as_integer(l.tokens[ti]);
      if (!v || *v < 0) {
        s.fail(l.number, "expected the vertex, face and edge counts, got " + quote(l.tokens[ti]));
        return s;
      }
      counts.push_back(*v);
      count_line = l.number;
      ++ti;
    }
    if (counts.size() < 3) {
      ++li;
      ti = 0;
    }
  }
  if (counts.size() < 2) {
    s.fail(count_line, "missing the vertex and face counts after the OFF keyword");
    return s;
  }
  const auto nv = static_cast<std::size_t>(counts[0]), nf = static_cast<std::size_t>(counts[1]);
  // Records: the rest of the count line (if any), then one line each.
  std::vector<std::pair<int, std::span<const std::string_view>>> records;
  if (li < lines.size()) {
    const Line& l = lines[li];
    if (ti < l.tokens.size())
      records.emplace_back(l.number, l.tokens.subspan(ti));
    ++li;
  }
  for (; li < lines.size() && records.size() < nv + nf; ++li)
    records.emplace_back(lines[li].number, lines[li].tokens);
  const std::size_t need = homogeneous ? 4 : 3;
  for (std::size_t i = 0; i < nv; ++i) {
    if (i >= records.size()) {
      s.fail(lines.back().number, "the file ends after " + std::to_string(i) + " of " +
                                      std::to_string(nv) + " vertices");
      return s;
    }
    const auto& [number, tokens] = records[i];
    s.vertex_lines.push_back(number);
    for (std::size_t k = 0; k < need; ++k) {
      if (k >= tokens.size()) {
        s.fail(number, "vertex " + std::to_string(i) + " has fewer than " + std::to_string(need) +
                           " coordinates");
        break;
      }
      if (!is_number(tokens[k])) {
        s.fail(number, "vertex " + std::to_string(i) + ": coordinate " + quote(tokens[k]) +
                           " is not a finite number");
        break;
      }
    }
    if (colours) {
      const auto t = tokens.first(tokens.size() - std::min(texture, tokens.size()));
      if (auto why = off_colour_problem(t, colour_at, vertex_colours); !why.empty())
        s.fail(number, "vertex " + std::to_string(i) + ": " + why);
    }
  }
  for (std::size_t j = 0; j < nf; ++j) {
    if (nv + j >= records.size()) {
      s.fail(lines.back().number, "the file ends after " + std::to_string(j) + " of " +
                                      std::to_string(nf) + " faces");
      return s;
    }
    const auto& [number, tokens] = records[nv + j];
    s.face_lines.push_back(number);
    auto k = as_integer(tokens[0]);
    if (!k || *k < 0) {
      s.fail(number, "face " + std::to_string(j) + ": expected a vertex count, got " + quote(tokens[0]));
      continue;
    }
    if (!valid_face_size(*k)) {
      s.fail(number, face_size_error(j, *k));
      continue;
    }
    if (tokens.size() < static_cast<std::size_t>(*k) + 1) {
      s.fail(number, "face " + std::to_string(j) + " lists fewer than " + std::to_string(*k) +
                         " vertex indices");
      continue;
    }
    for (long long m = 1; m <= *k; ++m) {
      auto idx = as_integer(tokens[static_cast<std::size_t>(m)]);
      if (!idx) {
        s.fail(number, "face " + std::to_string(j) + ": vertex index " +
                           quote(tokens[static_cast<std::size_t>(m)]) + " is not an integer");
      } else if (*idx < 0 || static_cast<std::size_t>(*idx) >= nv) {
        s.fail(number, index_error(j, *idx, nv, false));
      }
    }
    if (colours)
      if (auto why = off_colour_problem(tokens, static_cast<std::size_t>(*k) + 1, face_colours); !why.empty())
        s.fail(number, "face " + std::to_string(j) + ": " + why);
  }
  return s;
}

void check_off_counts(const std::string& name, std::string_view text, const InputLimits& limits) {
  BufferStream in(text);
  std::string kw;
  long long nv = -1, nf = -1;
  char c;
  // Skip comment lines before the keyword.
  while (in >> std::ws && in.peek() == '#') in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  in >> kw;
  if (kw.size() >= 3 && kw.substr(kw.size() - 3) == "OFF" && in >> std::ws && in.get(c)) {
    in.unget();
    if (std::isdigit(static_cast<unsigned char>(c)) && (in >> nv >> nf)) {
      if (nv >= 0 && nf >= 0) check_mesh_counts(name, static_cast<unsigned long long>(nv), static_cast<unsigned long long>(nf), limits);
      const auto bytes = static_cast<long double>(text.size());
      if (nv * 6.0L + nf * 8.0L > bytes + (1 << 20))
        throw FileError(name, 0, "the header announces " + std::to_string(nv) + " vertices and " +
                                     std::to_string(nf) + " faces, more than a " +
                                     std::to_string(text.size()) + "-byte file can hold");
    }
  }
}

}  // namespace certgrasp::internal
