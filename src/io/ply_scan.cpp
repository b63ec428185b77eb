#include "io/ply_scan.hpp"

#include <charconv>
#include <cmath>
#include <system_error>
#include <utility>

#include "certgrasp/errors.hpp"
#include "io/text_scan.hpp"

namespace certgrasp::internal {

MeshScan scan_ply_mesh(std::string_view text, const PlyHeader& h) {
  MeshScan s;
  const SplitLines split = split_lines(text, false);
  const std::vector<Line>& lines = split.lines;
  if (lines.empty() || lines[0].tokens[0] != "ply") {
    s.fail(lines.empty() ? 0 : lines[0].number, "missing 'ply' signature");
    return s;
  }
  // In line order: the first unknown format (any format line), the first malformed element line.
  int unknown_format = 0, malformed_element = 0;
  std::string unknown;
  for (const auto& [line, word] : h.format_lines) {
    s.binary = s.binary || word != "ascii";
    if (!unknown_format && !word.empty() && word != "ascii" && word != "binary_little_endian" &&
        word != "binary_big_endian") {
      unknown_format = line;
      unknown = word;
    }
  }
  for (const PlyElement& e : h.elements)
    if (const auto n = as_integer(e.count_text); !malformed_element && (!n || *n < 0)) malformed_element = e.line;
  if (unknown_format && (!malformed_element || unknown_format < malformed_element))
    s.fail(unknown_format, "unknown PLY format " + quote(unknown));
  if (malformed_element) {
    s.fail(malformed_element, "malformed element line");
    return s;
  }
  if (!h.ended) {
    s.fail(lines.back().number, "the PLY header has no end_header line");
    return s;
  }
  if (s.binary) return s;
  // The records: one non-blank line each after the header.
  std::size_t li = 0;
  while (li < lines.size() && lines[li].number <= h.header_lines) ++li;
  for (const PlyElement& e : h.elements) {
    const bool is_v = is_vertex_element(e.name);
    const bool is_f = e.name == "face" || e.name == "faces";
    for (unsigned long long k = 0; k < e.count; ++k, ++li) {
      if (li >= lines.size()) {
        s.fail(lines.back().number, "the file ends after " + std::to_string(k) + " of " +
                                        std::to_string(e.count) + " '" + e.name + "' records");
        return s;
      }
      if (is_v) s.vertex_lines.push_back(lines[li].number);
      if (is_f) s.face_lines.push_back(lines[li].number);
    }
  }
  return s;
}

std::vector<int> scan_ply_cloud_records(const std::string& path, std::string_view text, const PlyHeader& h) {
  std::vector<int> vertex_lines;
  std::vector<std::pair<int, std::string_view>> lines;  // non-blank data lines
  int number = h.header_lines;
  for_each_line(text.substr(h.data_offset), [&](int n, std::string_view line) {
    number = h.header_lines + n;
    for (char c : line)
      if (!is_blank(c)) {
        lines.emplace_back(number, line);
        break;
      }
    return true;
  });
  std::size_t li = 0;
  std::vector<std::string_view> tokens;
  for (const PlyElement& e : h.elements) {
    const bool is_v = is_vertex_element(e.name);
    std::vector<int> wanted;  // property index -> 0..5 for x y z nx ny nz, else -1
    if (is_v) {
      static const char* const names[] = {"x", "y", "z", "nx", "ny", "nz"};
      for (const PlyProperty& p : e.properties) {
        int w = -1;
        for (int k = 0; k < 6; ++k)
          if (p.name == names[k]) w = k;
        wanted.push_back(w);
      }
    }
    for (unsigned long long r = 0; r < e.count; ++r, ++li) {
      if (li >= lines.size())
        throw FileError(path, number, "the file ends after " + std::to_string(r) + " of " +
                                          std::to_string(e.count) + " '" + e.name + "' records");
      const auto& [line_number, line] = lines[li];
      tokenize(line, tokens);
      std::size_t t = 0;
      auto record_error = [&, ln = line_number](const std::string& why) {
        throw FileError(path, ln, "'" + e.name + "' record " + std::to_string(r) + ": " + why +
                                      " (ASCII PLY: one record per line)");
      };
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.list) {
          if (t >= tokens.size()) record_error("too few values");
          long long n = -1;
          const auto res = std::from_chars(tokens[t].data(), tokens[t].data() + tokens[t].size(), n);
          if (res.ec != std::errc() || res.ptr != tokens[t].data() + tokens[t].size() || n < 0)
            record_error("list length " + quote_marked(tokens[t]) + " is not a non-negative integer");
          t += 1 + static_cast<std::size_t>(n);
          if (t > tokens.size()) record_error("too few values");
        } else {
          if (t >= tokens.size()) record_error("too few values");
          if (is_v && wanted[k] >= 0) {
            double v;
            if (auto err = parse_double(tokens[t], v)) record_error("property " + p.name + ": " + *err);
            if (!is_double_type(p.type) && std::fabs(v) > 1) {
              // Declared float: CGAL reads the nearest float, which must be finite too.
              float f;
              std::string_view tok = tokens[t];
              if (tok.size() > 1 && tok[0] == '+') tok.remove_prefix(1);
              const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), f);
              if (res.ec == std::errc::result_out_of_range || !std::isfinite(f))
                record_error("property " + p.name + ": " + quote_marked(tokens[t]) + " overflows a float (declared '" +
                             p.type + "')");
            }
          }
          ++t;
        }
      }
      if (t != tokens.size())
        record_error(std::to_string(tokens.size()) + " values, more than the header declares");
      if (is_v) vertex_lines.push_back(line_number);
    }
  }
  return vertex_lines;
}

}  // namespace certgrasp::internal
