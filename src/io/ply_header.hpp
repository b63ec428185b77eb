#pragma once
// The one PLY header parser of the library, shared by the mesh reader (its CGAL guards and its
// record scanner) and the point-cloud reader (internal to the library).

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace certgrasp::internal {

struct PlyProperty {
  std::string name;        ///< empty when the line ends early
  std::string type;        ///< scalar type, or the item type of a list (empty when missing)
  bool list = false;
  std::string count_type;  ///< lists: the type of the length
  int line = 0;
};

struct PlyElement {
  std::string name;
  /// The count as CGAL 5.5 reads it (an unsigned stream extraction: "-1" is 2^64 - 1, a
  /// missing or non-numeric count 0).
  unsigned long long count = 0;
  std::string count_text;  ///< the word after the name (empty when missing)
  int line = 0;
  std::vector<PlyProperty> properties;
};

/// A departure from the PLY specification: where and what.
struct PlyProblem {
  int line = 0;
  std::string message;
};

struct PlyHeader {
  std::string format;  ///< the word after the first `format` keyword (ascii, binary_...), or empty
  int format_line = 0; ///< the line of the first `format` keyword, or 0
  /// Every `format` line: its number and the word after the keyword (empty when missing).
  std::vector<std::pair<int, std::string>> format_lines;
  /// Every element line; the property lines after an element line belong to it.
  std::vector<PlyElement> elements;
  bool ended = false;            ///< an end_header line was found
  std::size_t data_offset = 0;   ///< byte offset of the first byte after the end_header line
  int header_lines = 0;          ///< the line number of end_header (of the last line if none)
  int orphan_property_line = 0;  ///< the first property line before any element line, or 0
  /// The first departure from the specification in line order, worded for messages: the
  /// signature and format lines, blank lines, malformed or unknown lines, unknown types, a
  /// property before any element, a missing end_header.
  std::optional<PlyProblem> problem;
};

/// Parses the header of a PLY file (the lines up to the first `end_header` keyword, or all of
/// `text`). Never throws: lines the specification does not allow are recorded in `problem` and
/// read as CGAL 5.5's reader reads them (the element and property lines by their leading words).
PlyHeader parse_ply_header(std::string_view text);

/// True for the scalar types of the PLY specification (char ... double, int8 ... float64).
bool known_ply_type(std::string_view t);
/// True for float, double, float32, float64.
bool is_float_type(std::string_view t);
/// True for double, float64.
bool is_double_type(std::string_view t);
/// True for the element names "vertex" and "vertices".
bool is_vertex_element(std::string_view name);
/// Bytes of a binary value of type t; 0 for an unknown type.
int ply_type_size(std::string_view t);

}  // namespace certgrasp::internal
