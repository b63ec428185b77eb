#include "io/ply_header.hpp"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <sstream>
#include <system_error>

#include "io/text_scan.hpp"

namespace certgrasp::internal {

bool known_ply_type(std::string_view t) { return ply_type_size(t) != 0; }

bool is_float_type(std::string_view t) {
  return t == "float" || t == "double" || t == "float32" || t == "float64";
}

bool is_double_type(std::string_view t) { return t == "double" || t == "float64"; }

bool is_vertex_element(std::string_view name) { return name == "vertex" || name == "vertices"; }

int ply_type_size(std::string_view t) {
  if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  if (t == "int" || t == "int32" || t == "uint" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

namespace {

// The count of an element line as CGAL reads it: `stream >> std::size_t`.
unsigned long long stream_count(std::string_view token) {
  unsigned long long n = 0;
  std::istringstream(std::string(token)) >> n;
  return n;
}

bool decimal_count(std::string_view token) {
  long long n = -1;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), n);
  return r.ec == std::errc() && r.ptr == token.data() + token.size() && n >= 0;
}

}  // namespace

PlyHeader parse_ply_header(std::string_view text) {
  PlyHeader h;
  auto problem = [&](int line, std::string message) {
    if (!h.problem) h.problem = PlyProblem{line, std::move(message)};
  };
  std::vector<std::string_view> tokens;
  std::size_t pos = 0;
  for_each_line(text, [&](int number, std::string_view line) {
    pos += line.size() + 1;
    h.header_lines = number;
    tokenize(line, tokens);
    if (number == 1 && (tokens.size() != 1 || tokens[0] != "ply"))
      problem(1, "missing 'ply' signature on the first line");
    if (number == 2) {
      // CGAL's reader requires the format on the second line, as the specification does.
      if (tokens.size() != 3 || tokens[0] != "format")
        problem(2, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0' on the second line");
      else if (tokens[1] != "ascii" && tokens[1] != "binary_little_endian" && tokens[1] != "binary_big_endian")
        problem(2, "unknown PLY format " + quote_marked(tokens[1]));
    }
    if (tokens.empty()) {
      if (number > 2) problem(number, "blank line in the PLY header");
      return true;
    }
    const std::string_view kw = tokens[0];
    if (kw == "format") {
      if (number > 2) problem(number, "unknown PLY header keyword " + quote_marked(kw));
      h.format_lines.emplace_back(number, tokens.size() >= 2 ? std::string(tokens[1]) : std::string());
      if (!h.format_line) {
        h.format = tokens.size() >= 2 ? std::string(tokens[1]) : std::string();
        h.format_line = number;
      }
    } else if (kw == "end_header") {
      if (tokens.size() != 1) problem(number, "malformed end_header line");
      h.ended = true;
      return false;
    } else if (kw == "element") {
      PlyElement e;
      e.line = number;
      if (tokens.size() >= 2) e.name = std::string(tokens[1]);
      if (tokens.size() >= 3) {
        e.count_text = std::string(tokens[2]);
        e.count = stream_count(tokens[2]);
      }
      if (tokens.size() != 3 || !decimal_count(tokens[2])) problem(number, "malformed element line (expected 'element NAME COUNT')");
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) {
        if (!h.orphan_property_line) h.orphan_property_line = number;
        problem(number, "property line before any element line");
        return true;
      }
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() != 5)
          problem(number, "malformed list property (expected 'property list COUNT_TYPE ITEM_TYPE NAME')");
        else if (!known_ply_type(tokens[2]) || !known_ply_type(tokens[3]))
          problem(number, "unknown PLY type in " + quote_marked(line));
      } else if (tokens.size() != 3) {
        problem(number, "malformed property line (expected 'property TYPE NAME')");
      } else if (!known_ply_type(tokens[1])) {
        problem(number, "unknown PLY type " + quote_marked(tokens[1]));
      }
      if (tokens.size() < 3) return true;
      PlyProperty p;
      p.line = number;
      p.list = tokens[1] == "list";
      if (p.list) {
        p.count_type = std::string(tokens[2]);
        if (tokens.size() >= 4) p.type = std::string(tokens[3]);
        if (tokens.size() >= 5) p.name = std::string(tokens[4]);
      } else {
        p.type = std::string(tokens[1]);
        p.name = std::string(tokens[2]);
      }
      h.elements.back().properties.push_back(std::move(p));
    } else if (number > 2 && kw != "comment" && kw != "obj_info") {
      problem(number, "unknown PLY header keyword " + quote_marked(kw));
    }
    return true;
  });
  if (!h.ended) problem(h.header_lines, "the PLY header has no end_header line");
  h.data_offset = std::min(pos, text.size());
  return h;
}

}  // namespace certgrasp::internal
