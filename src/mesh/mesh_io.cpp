#include "certgrasp/mesh/mesh_io.hpp"

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/io/input_limits.hpp"

namespace certgrasp {

namespace {

using Point = CGAL::Simple_cartesian<double>::Point_3;
using Polygon = std::vector<std::size_t>;

enum class Format { off, obj, ply, stl };

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Format format_of(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".off") return Format::off;
  if (ext == ".obj") return Format::obj;
  if (ext == ".ply") return Format::ply;
  if (ext == ".stl") return Format::stl;
  throw FileError(path, 0,
                  (ext.empty() ? std::string("the file name has no extension")
                               : "unknown mesh format '" + ext + "'") +
                      " (expected .off, .obj, .ply or .stl, any case)");
}

const char* name_of(Format f) {
  switch (f) {
    case Format::off: return "OFF";
    case Format::obj: return "OBJ";
    case Format::ply: return "PLY";
    case Format::stl: return "STL";
  }
  return "?";
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// Line-oriented scanners for the text formats. CGAL parses; these only locate records (the line
// of vertex i / face j) for error messages and, when CGAL rejects a file, find the first problem.

struct Line {
  int number;                            // 1-based
  std::vector<std::string_view> tokens;  // after removing '#' comments (OFF, OBJ)
};

std::vector<Line> split_lines(std::string_view text, bool strip_hash_comments) {
  std::vector<Line> lines;
  int number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    ++number;
    if (strip_hash_comments) {
      if (auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    }
    Line l{number, {}};
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      std::size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) l.tokens.push_back(line.substr(i, j - i));
      i = j;
    }
    if (!l.tokens.empty()) lines.push_back(std::move(l));
    if (end == text.size()) break;
    pos = end + 1;
  }
  return lines;
}

bool is_number(std::string_view t) {
  if (t.empty()) return false;
  for (char c : t)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
          c == '+' || c == '-'))
      return false;
  std::string s(t);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

std::optional<long long> as_integer(std::string_view t) {
  std::string s(t);
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

std::string quote(std::string_view t) { return "'" + std::string(t.substr(0, 40)) + "'"; }

struct Scan {
  std::vector<int> vertex_lines, face_lines;  // line of vertex i / face j (text formats)
  bool binary = false;                        // no line information
  int error_line = 0;
  std::string error;  // first problem found (empty if none)
  void fail(int line, std::string why) {
    if (error.empty()) {
      error_line = line;
      error = std::move(why);
    }
  }
};

std::string face_size_error(std::size_t face, std::size_t count) {
  return "face " + std::to_string(face) + " has " + std::to_string(count) +
         " vertices; only triangle meshes are supported";
}

std::string index_error(std::size_t face, long long index, std::size_t nv, bool one_based) {
  return "face " + std::to_string(face) + " uses vertex index " + std::to_string(index) +
         ", out of range (the file has " + std::to_string(nv) + " vertices" +
         (one_based ? ", indices start at 1" : ", indices start at 0") + ")";
}

// Colours of a C-prefixed OFF record (tokens[first..]), as CGAL 5.5 will read them: it indexes a
// 149-entry colour map with a single value (a negative one read out of bounds: a segfault found
// by fuzzing), casts three or four values to unsigned char (out of range: undefined),
// and once a record had colours reads three values for every later record. Returns the problem.
std::string colour_problem(const std::vector<std::string_view>& tokens, std::size_t first, bool& seen) {
  const std::size_t n = tokens.size() > first ? tokens.size() - first : 0;
  if (tokens.size() < first) return "too few values";
  std::vector<double> v;
  for (std::size_t i = first; i < tokens.size(); ++i) {
    if (!is_number(tokens[i])) return "colour value " + quote(tokens[i]) + " is not a finite number";
    v.push_back(std::strtod(std::string(tokens[i]).c_str(), nullptr));
  }
  if (n == 0 && !seen) return "";
  seen = true;
  if (n == 1 && v[0] >= 0 && v[0] < 2147483648.0) return "";
  if (n == 3 || n == 4) {
    bool integral = true, bytes = true, unit = true;
    for (int k = 0; k < 3; ++k) {
      integral = integral && std::floor(v[k]) == v[k];
      bytes = bytes && v[k] >= 0 && v[k] <= 255;
      unit = unit && v[k] >= 0 && v[k] <= 1;
    }
    if (integral ? bytes : unit) return "";
  }
  return std::to_string(n) + " colour values; expected none, 1 colour-map index >= 0, or 3-4 components "
         "(integers 0..255 or fractions 0..1), the same way in every record";
}

Scan scan_off(std::string_view text) {
  Scan s;
  std::vector<Line> lines = split_lines(text, true);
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
  std::vector<std::pair<int, std::vector<std::string_view>>> records;
  if (li < lines.size()) {
    const Line& l = lines[li];
    if (ti < l.tokens.size())
      records.emplace_back(l.number, std::vector<std::string_view>(l.tokens.begin() + static_cast<long>(ti), l.tokens.end()));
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
      std::vector<std::string_view> t(tokens.begin(), tokens.end() - static_cast<long>(std::min(texture, tokens.size())));
      if (auto why = colour_problem(t, colour_at, vertex_colours); !why.empty())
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
    if (*k != 3) s.fail(number, face_size_error(j, static_cast<std::size_t>(*k)));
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
      if (auto why = colour_problem(tokens, static_cast<std::size_t>(*k) + 1, face_colours); !why.empty())
        s.fail(number, "face " + std::to_string(j) + ": " + why);
  }
  return s;
}

// The leading integer of an OBJ face corner "v", "v/vt", "v//vn", "v/vt/vn".
std::optional<long long> obj_corner(std::string_view t) {
  return as_integer(t.substr(0, t.find('/')));
}

Scan scan_obj(std::string_view text) {
  Scan s;
  std::vector<Line> lines = split_lines(text, true);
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
      if (l.tokens.size() != 4) s.fail(l.number, face_size_error(j, l.tokens.size() - 1));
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

Scan scan_ply(std::string_view text) {
  Scan s;
  std::vector<Line> lines = split_lines(text, false);
  if (lines.empty() || lines[0].tokens[0] != "ply") {
    s.fail(lines.empty() ? 0 : lines[0].number, "missing 'ply' signature");
    return s;
  }
  struct Element {
    std::string name;
    long long count;
  };
  std::vector<Element> elements;
  std::size_t li = 1;
  bool ended = false;
  for (; li < lines.size(); ++li) {
    const Line& l = lines[li];
    if (l.tokens[0] == "format") {
      if (l.tokens.size() < 2 || l.tokens[1] != "ascii") s.binary = true;
      if (l.tokens.size() >= 2 && l.tokens[1] != "ascii" && l.tokens[1] != "binary_little_endian" &&
          l.tokens[1] != "binary_big_endian")
        s.fail(l.number, "unknown PLY format " + quote(l.tokens[1]));
    } else if (l.tokens[0] == "element") {
      std::optional<long long> n;
      if (l.tokens.size() >= 3) n = as_integer(l.tokens[2]);
      if (!n || *n < 0) {
        s.fail(l.number, "malformed element line");
        return s;
      }
      elements.push_back({std::string(l.tokens[1]), *n});
    } else if (l.tokens[0] == "end_header") {
      ended = true;
      ++li;
      break;
    }
  }
  if (!ended) {
    s.fail(lines.back().number, "the PLY header has no end_header line");
    return s;
  }
  if (s.binary) return s;
  for (const Element& e : elements) {
    const bool is_v = e.name == "vertex" || e.name == "vertices";
    const bool is_f = e.name == "face" || e.name == "faces";
    for (long long k = 0; k < e.count; ++k, ++li) {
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

Scan scan_stl(std::string_view text) {
  Scan s;
  std::vector<Line> lines = split_lines(text, false);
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
        if (corners != 3) s.fail(l.number, face_size_error(s.face_lines.size() - 1, corners));
        in_facet = false;
      }
    }
  }
  if (in_facet) s.fail(lines.back().number, "the file ends inside a facet");
  return s;
}

Scan scan(Format f, const std::string& path) {
  const std::string text = read_all(path);
  switch (f) {
    case Format::off: return scan_off(text);
    case Format::obj: return scan_obj(text);
    case Format::ply: return scan_ply(text);
    case Format::stl: return scan_stl(text);
  }
  return {};
}

int line_of(const std::vector<int>& lines, std::size_t i) {
  return i < lines.size() ? lines[i] : 0;
}

// ---------------------------------------------------------------------------------------------

bool cgal_read(Format f, const std::string& path, std::vector<Point>& points,
               std::vector<Polygon>& polygons) {
  const auto np = CGAL::parameters::verbose(false);
  switch (f) {
    case Format::off: return CGAL::IO::read_OFF(path, points, polygons, np);
    case Format::obj: return CGAL::IO::read_OBJ(path, points, polygons, np);
    case Format::ply: return CGAL::IO::read_PLY(path, points, polygons, np);
    case Format::stl: return CGAL::IO::read_STL(path, points, polygons, np);
  }
  return false;
}

void check_readable(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw FileError(path, 0, "no such file");
  if (std::filesystem::is_directory(status)) throw FileError(path, 0, "is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  limits::check_file_size(path);
}

// Refuses a mesh larger than the documented limits (input_limits.hpp), before CGAL reads it
// where the file announces its counts, after reading otherwise (then the file size bounds it).
void check_mesh_counts(const std::string& path, unsigned long long vertices, unsigned long long faces) {
  if (vertices > limits::kMaxMeshVertices || faces > limits::kMaxMeshFaces)
    throw FileError(path, 0, "the mesh has " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
                                 " faces; the limit is " + std::to_string(limits::kMaxMeshVertices) + " vertices and " +
                                 std::to_string(limits::kMaxMeshFaces) + " faces (certgrasp::limits)");
}

// Vertex and face records of a text OBJ or STL file, counted without parsing them: lines whose
// first token is "v" / "f" (OBJ) or "facet" (STL faces; its merged vertices are checked after
// reading).
std::pair<unsigned long long, unsigned long long> count_text_records(const std::string& text, bool obj) {
  unsigned long long v = 0, f = 0;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t end = text.find('\n', i);
    if (end == std::string::npos) end = text.size();
    std::size_t a = i;
    while (a < end && (text[a] == ' ' || text[a] == '\t')) ++a;
    std::size_t b = a;
    while (b < end && !std::isspace(static_cast<unsigned char>(text[b]))) ++b;
    const std::string_view tok(text.data() + a, b - a);
    if (obj) {
      v += tok == "v";
      f += tok == "f";
    } else if (tok == "facet") {
      ++f;
    }
    i = end + 1;
  }
  return {v, f};
}

// CGAL 5.5's PLY reader adds each header `property` to m_elements.back(): a property line before
// any element line is undefined behaviour there (a segfault; found by fuzzing).
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  bool element = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::istringstream fields(line);
    std::string keyword;
    if (!(fields >> keyword)) continue;
    if (keyword == "end_header") return;
    if (keyword == "element") element = true;
    if (keyword == "property" && !element) throw FileError(path, number, "property line before any element line");
  }
}

// CGAL 5.5's PLY reader resizes a buffer to each list length it reads, before reading the items:
// a 150-byte file declaring a list of 4e9 ints allocates 16 GB (found by fuzzing).
// Walks the records as CGAL will and refuses a list longer than the rest of the file can hold.
// Anything else wrong is left to CGAL and the scanner (the walk just stops).
void check_ply_lists(const std::string& path) {
  const std::string text = read_all(path);
  auto size_of = [](const std::string& t) -> int {
    if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
    if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
    if (t == "int" || t == "int32" || t == "uint" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  struct Property { std::string count_type; int size; };  // count_type empty: a scalar
  std::vector<std::pair<unsigned long long, std::vector<Property>>> elements;
  std::vector<std::string> names;
  std::istringstream in(text);
  std::string format;
  bool ended = false;
  for (std::string line; !ended && std::getline(in, line);) {
    std::istringstream f(line);
    std::string kw, a, b, c;
    f >> kw;
    if (kw == "format") f >> format;
    if (kw == "element") {
      unsigned long long n = 0;
      f >> a >> n;
      elements.push_back({n, {}});
      names.push_back(a);
    }
    // As CGAL: a property of an unknown type is dropped, a list needs an integer length type.
    if (kw == "property" && !elements.empty() && f >> a >> b) {
      if (a == "list" && f >> c && size_of(c) && size_of(b) && b.find("float") == std::string::npos && b != "double")
        elements.back().second.push_back({b, size_of(c)});
      else if (a != "list" && size_of(a))
        elements.back().second.push_back({"", size_of(a)});
    }
    ended = kw == "end_header";
  }
  // An element without properties costs CGAL nothing per record, so it loops over the count
  // pushing default points, with or without end_header: "element vertex -1" (read as 2^64 - 1)
  // grew to 12 GB in two minutes.
  for (const auto& [count, props] : elements)
    if ((count > 0 && props.empty()) || count > text.size())
      throw FileError(path, 0, "a PLY element declares " + std::to_string(count) + " records" +
                                   (props.empty() ? " and no properties" : ", more than the file can hold"));
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (names[e] == "vertex") check_mesh_counts(path, elements[e].first, 0);
    if (names[e] == "face") check_mesh_counts(path, 0, elements[e].first);
  }
  if (!ended) return;
  const std::size_t data = static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg()));
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  std::size_t pos = data;
  std::istringstream tokens(ascii ? text.substr(std::min(data, text.size())) : std::string());
  // The next number of type t (as a double), or nothing at the end of the data.
  auto next = [&](const std::string& t) -> std::optional<double> {
    if (ascii) {
      std::string tok;
      if (!(tokens >> tok)) return std::nullopt;
      return std::strtod(tok.c_str(), nullptr);
    }
    const int n = size_of(t);
    if (n == 0 || pos + static_cast<std::size_t>(n) > text.size()) return std::nullopt;
    unsigned char b[8];
    for (int i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(text[pos + static_cast<std::size_t>(big ? n - 1 - i : i)]);
    pos += static_cast<std::size_t>(n);
    std::uint64_t u = 0;
    std::memcpy(&u, b, static_cast<std::size_t>(n));
    if (t == "float" || t == "float32") { float x; std::memcpy(&x, b, 4); return x; }
    if (t == "double" || t == "float64") { double x; std::memcpy(&x, b, 8); return x; }
    const bool is_signed = t[0] != 'u';
    if (is_signed && n < 8 && (u >> (8 * n - 1))) return -1.0;  // negative
    return static_cast<double>(u);
  };
  // Skips k items of `size` bytes (binary) or k tokens (ASCII); false at the end of the data.
  auto skip = [&](double k, int size) {
    if (!ascii) {
      if (size == 0) return false;
      pos += static_cast<std::size_t>(k) * static_cast<std::size_t>(size);
      return pos <= text.size();
    }
    for (double i = 0; i < k; ++i)
      if (!next("")) return false;
    return true;
  };
  for (const auto& [count, props] : elements)
    for (unsigned long long r = 0; r < count; ++r)
      for (const Property& p : props) {
        if (p.count_type.empty()) {
          if (!skip(1, p.size)) return;
          continue;
        }
        const std::optional<double> n = next(p.count_type);
        if (!n) return;
        const double room = static_cast<double>(text.size() - std::min(pos, text.size()));
        if (!(*n >= 0) || *n > room)
          throw FileError(path, 0, "a '" + p.count_type + "' list length of " + format_double(*n) +
                                       " items: negative, not a number, or more than the file can hold");
        if (!skip(*n, p.size)) return;
      }
}

// Binary OFF (big-endian int32 counts, float32 coordinates): CGAL 5.5 resizes its arrays to the
// header counts and each polygon to its vertex count as read; 150 bytes asked for 8 GB (found
// by fuzzing). Refuses counts the file cannot hold and, for plain "OFF BINARY" (whose
// records can be walked), faces that are not triangles, before CGAL allocates.
void check_binary_off(const std::string& path, const std::string& text) {
  // The header line: the first line with a token outside comments, "KEYWORD BINARY".
  std::string keyword;
  std::size_t eol = 0;
  for (std::size_t start = 0; keyword.empty(); start = eol + 1) {
    eol = text.find('\n', start);
    if (eol == std::string::npos) return;
    const auto lines = split_lines(std::string_view(text).substr(start, eol - start), true);
    if (!lines.empty()) keyword = std::string(lines[0].tokens[0]);
  }

  std::size_t pos = eol + 1;
  auto i32 = [&](long long& v) {
    if (pos + 4 > text.size()) return false;
    std::uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u = (u << 8) | static_cast<unsigned char>(text[pos++]);
    v = static_cast<std::int32_t>(u);
    return true;
  };
  // CGAL reads past the end without noticing: an int32 it does not get is uninitialised, and
  // it then resizes to it. A truncated header or face list is therefore refused here.
  long long nv = 0, nf = 0, ne = 0;
  if (!i32(nv) || !i32(nf) || !i32(ne)) throw FileError(path, 0, "the binary OFF header is truncated");
  const auto room = static_cast<long long>(text.size() - pos);
  if (nv < 0 || nf < 0 || nv * 12 + nf * 8 > room)
    throw FileError(path, 0, "the binary header announces " + std::to_string(nv) + " vertices and " +
                                 std::to_string(nf) + " faces, more than the " + std::to_string(room) +
                                 " bytes that follow can hold");
  // With per-vertex attributes CGAL's record layout cannot be walked safely here (and a
  // truncated file would reach the uninitialised reads above): refused, as a clear limitation.
  if (keyword != "OFF")
    throw FileError(path, 0, "binary " + keyword + " (per-vertex attributes) is not supported; use plain "
                             "OFF BINARY or an ASCII file");
  pos += static_cast<std::size_t>(nv) * 12;
  // Faces as CGAL 5.5's polygon-soup reader reads them: a count and the indices (it does not
  // consume the per-face colour count of the OFF specification, so it misreads every face after
  // the first of such files; they are refused below or after CGAL, never accepted wrongly).
  if (pos > text.size()) throw FileError(path, 0, "the file ends inside the " + std::to_string(nv) + " vertices");
  for (long long j = 0; j < nf; ++j) {
    long long k = 0;
    if (!i32(k) || pos + 12 > text.size())
      throw FileError(path, 0, "the file ends after " + std::to_string(j) + " of " + std::to_string(nf) + " faces");
    if (k != 3)
      throw FileError(path, 0, "face " + std::to_string(j) + " has " + std::to_string(k) +
                                   " vertices; only triangle meshes are supported");
    pos += 12;
  }
}

// Binary STL: CGAL 5.5 merges corners in a std::map<Point>; a NaN corner breaks its ordering and
// was silently merged into another vertex (found by the hostile-mesh tests). Checks the
// corners of a file whose size fits its facet count (an ASCII file would need 26 GB to fit).
void check_binary_stl(const std::string& path, const std::string& text) {
  if (text.size() < 84) return;
  std::uint32_t n = 0;
  std::memcpy(&n, text.data() + 80, 4);  // native order, as CGAL reads it
  if (84 + 50ull * n > text.size()) return;
  for (std::uint32_t i = 0; i < n; ++i)
    for (int k = 0; k < 9; ++k) {
      float x;
      std::memcpy(&x, text.data() + 84 + 50ull * i + 12 + 4 * k, 4);
      if (!std::isfinite(x))
        throw FileError(path, 0, "facet " + std::to_string(i) + " has a non-finite vertex coordinate");
    }
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  const Format format = format_of(path);
  check_readable(path);

  // Refuse absurd OFF counts before CGAL allocates them (a vertex needs at least 6 bytes, a face
  // 8; the slack leaves small truncated files to the scanner's more precise message).
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(path, ec);
  if (format == Format::off && !ec) {
    std::ifstream in(path);
    std::string kw;
    long long nv = -1, nf = -1;
    char c;
    // Skip comment lines before the keyword.
    while (in >> std::ws && in.peek() == '#') in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    in >> kw;
    if (kw.size() >= 3 && kw.substr(kw.size() - 3) == "OFF" && in >> std::ws && in.get(c)) {
      in.unget();
      if (std::isdigit(static_cast<unsigned char>(c)) && (in >> nv >> nf)) {
        if (nv >= 0 && nf >= 0) check_mesh_counts(path, static_cast<unsigned long long>(nv), static_cast<unsigned long long>(nf));
        const auto bytes = static_cast<long double>(file_size);
        if (nv * 6.0L + nf * 8.0L > bytes + (1 << 20))
          throw FileError(path, 0, "the header announces " + std::to_string(nv) + " vertices and " +
                                       std::to_string(nf) + " faces, more than a " +
                                       std::to_string(file_size) + "-byte file can hold");
      }
    }
  }

  if (format == Format::ply) {
    check_ply_header(path);
    check_ply_lists(path);
  }
  // CGAL resizes each ASCII polygon to its vertex count too (a face "2000000000 0 1 2" took
  // 16 GB): the scanner checks every OFF record before CGAL reads it.
  if (format == Format::off) {
    const std::string text = read_all(path);
    const Scan s = scan_off(text);
    if (!s.error.empty()) throw FileError(path, s.error_line, s.error);
    if (s.binary) check_binary_off(path, text);
  }
  if (format == Format::stl || format == Format::obj) {
    const std::string text = read_all(path);
    if (format == Format::stl) check_binary_stl(path, text);
    const bool binary_stl = format == Format::stl && text.size() >= 84 && text.compare(0, 5, "solid") != 0;
    if (binary_stl) {
      std::uint32_t n = 0;
      std::memcpy(&n, text.data() + 80, 4);
      check_mesh_counts(path, 0, n);  // corners are merged: vertices are checked after reading
    } else {
      const auto [v, f] = count_text_records(text, format == Format::obj);
      check_mesh_counts(path, v, f);
    }
  }

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  std::string cgal_error;
  try {
    ok = cgal_read(format, path, points, polygons);
  } catch (const std::exception& e) {
    ok = false;
    cgal_error = e.what();
  }
  if (!ok) {
    Scan s = scan(format, path);
    if (!s.error.empty()) throw FileError(path, s.error_line, s.error);
    std::string why = std::string("cannot parse the file as ") + name_of(format);
    if (s.binary) why += " (binary)";
    if (!cgal_error.empty()) why += ": " + cgal_error;
    throw FileError(path, 0, why);
  }
  if (polygons.empty()) throw FileError(path, 0, "the mesh has no faces");

  // A validation failure: prefer the scanner's first problem (file order, with its line), else
  // report `why` at the line of vertex / face i.
  auto reject = [&](bool vertex, std::size_t i, const std::string& why) {
    Scan s = scan(format, path);
    if (!s.error.empty()) throw FileError(path, s.error_line, s.error);
    const int line = (vertex && format == Format::stl) ? 0 : line_of(vertex ? s.vertex_lines : s.face_lines, i);
    throw FileError(path, line, why);
  };

  check_mesh_counts(path, points.size(), polygons.size());
  Mesh mesh;
  if (points.size() > static_cast<std::size_t>(INT_MAX) || polygons.size() > static_cast<std::size_t>(INT_MAX) / 3)
    throw FileError(path, 0, "the mesh is too large (more than 2^31 vertices or faces)");
  mesh.vertices.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    Vec3<double> v{p.x(), p.y(), p.z()};
    for (double x : v)
      if (!std::isfinite(x))
        reject(true, i, "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                            format_double(v[0]) + ", " + format_double(v[1]) + ", " +
                            format_double(v[2]) + ")");
    mesh.vertices.push_back(v);
  }
  mesh.faces.reserve(polygons.size());
  for (std::size_t j = 0; j < polygons.size(); ++j) {
    const Polygon& poly = polygons[j];
    if (poly.size() != 3) reject(false, j, face_size_error(j, poly.size()));
    std::array<int, 3> f{};
    for (int k = 0; k < 3; ++k) {
      if (poly[k] >= points.size()) {
        // CGAL stores OBJ's 1-based and relative indices 0-based; report the stored value.
        reject(false, j, index_error(j, static_cast<long long>(poly[k]), points.size(), false));
      }
      f[k] = static_cast<int>(poly[k]);
    }
    mesh.faces.push_back(f);
  }
  if (format == Format::stl)
    mesh.notes.push_back("STL: " + std::to_string(3 * mesh.faces.size()) +
                         " facet corners merged into " + std::to_string(mesh.vertices.size()) +
                         " vertices by exact coordinate equality");
  return mesh;
}

namespace {

// Writes `out` whole or not at all (io/atomic_file.hpp: a temporary file next to path, renamed
// over it; removed again if the process is ended by a signal in the CLI).
void write_text_atomically(const std::string& path, const std::string& out) {
  write_file_atomically(path, [&](std::ostream& o) { o.write(out.data(), static_cast<std::streamsize>(out.size())); });
}

void append_point(std::string& out, const Vec3<double>& v) {
  out += format_double(v[0]);
  out += ' ';
  out += format_double(v[1]);
  out += ' ';
  out += format_double(v[2]);
}

void append_color(std::string& out, const std::array<unsigned char, 3>& c) {
  out += ' ' + std::to_string(c[0]) + ' ' + std::to_string(c[1]) + ' ' + std::to_string(c[2]);
}

constexpr const char* kColorProperties = "property uchar red\nproperty uchar green\nproperty uchar blue\n";

}  // namespace

void write_ply(const std::string& path, const Mesh& mesh,
               const std::vector<std::array<unsigned char, 3>>* face_colors,
               const std::vector<std::array<unsigned char, 3>>* vertex_colors) {
  CERTGRASP_ASSERT(face_colors == nullptr || face_colors->size() == mesh.faces.size(),
                   "write_ply: one colour per face required");
  CERTGRASP_ASSERT(vertex_colors == nullptr || vertex_colors->size() == mesh.vertices.size(),
                   "write_ply: one colour per vertex required");
  std::string out;
  out.reserve(64 * (mesh.vertices.size() + mesh.faces.size()) + 512);
  out += "ply\nformat ascii 1.0\ncomment written by certgrasp\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (vertex_colors) out += kColorProperties;
  out += "element face " + std::to_string(mesh.faces.size()) + "\n";
  out += "property list uchar int vertex_indices\n";
  if (face_colors) out += kColorProperties;
  out += "end_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    append_point(out, mesh.vertices[i]);
    if (vertex_colors) append_color(out, (*vertex_colors)[i]);
    out += '\n';
  }
  for (std::size_t j = 0; j < mesh.faces.size(); ++j) {
    const auto& f = mesh.faces[j];
    out += "3 " + std::to_string(f[0]) + ' ' + std::to_string(f[1]) + ' ' + std::to_string(f[2]);
    if (face_colors) append_color(out, (*face_colors)[j]);
    out += '\n';
  }
  write_text_atomically(path, out);
}

void write_points_ply(const std::string& path, const std::vector<Vec3<double>>& points,
                      const std::vector<std::array<unsigned char, 3>>& colors) {
  CERTGRASP_ASSERT(colors.empty() || colors.size() == points.size(),
                   "write_points_ply: one colour per point (or none) required");
  const bool with_colors = !colors.empty();
  std::string out;
  out.reserve(64 * points.size() + 256);
  out += "ply\nformat ascii 1.0\ncomment written by certgrasp\n";
  out += "element vertex " + std::to_string(points.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (with_colors) out += kColorProperties;
  out += "end_header\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    append_point(out, points[i]);
    if (with_colors) append_color(out, colors[i]);
    out += '\n';
  }
  write_text_atomically(path, out);
}

}  // namespace certgrasp
