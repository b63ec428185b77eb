#include "certgrasp/mesh/point_cloud.hpp"

#include <CGAL/IO/read_ply_points.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "mesh/scaled_integer.hpp"

namespace certgrasp {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;

// ---------------------------------------------------------------------------------------------
// Files

enum class CloudFormat { ply, text };

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

CloudFormat cloud_format_of(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".ply") return CloudFormat::ply;
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts") return CloudFormat::text;
  throw FileError(path, 0,
                  (ext.empty() ? std::string("the file name has no extension")
                               : "unknown point-cloud format '" + ext + "'") +
                      " (expected .ply, .xyz, .txt or .pts, any case)");
}

void check_readable(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw FileError(path, 0, "no such file");
  if (std::filesystem::is_directory(status))
    throw FileError(path, 0, "is a directory, not a point-cloud file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  limits::check_file_size(path);
}

void check_cloud_size(const std::string& path, int line, unsigned long long points) {
  if (points > limits::kMaxCloudPoints)
    throw FileError(path, line, "the cloud has " + std::to_string(points) + " points; the limit is " +
                                    std::to_string(limits::kMaxCloudPoints) + " (certgrasp::limits::kMaxCloudPoints)");
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw FileError(path, 0, "cannot read the file");
  return ss.str();
}

std::string quote(std::string_view t) {
  std::string s(t.substr(0, 40));
  if (t.size() > 40) s += "...";
  return "'" + s + "'";
}

std::string format_vec(const Vec3<double>& v) {
  return "(" + format_double(v[0]) + ", " + format_double(v[1]) + ", " + format_double(v[2]) + ")";
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Whitespace-separated tokens of one line.
void tokenize(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
}

// Calls f(line_number, line) for every line of `text` (without the '\n'), 1-based.
template <class F>
void for_each_line(std::string_view text, F&& f) {
  int number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    if (!f(number, text.substr(pos, end - pos))) return;
    pos = end + 1;
  }
}

// A decimal number as the nearest double. Returns an error text, or nothing on success.
std::optional<std::string> parse_double(std::string_view t, double& out) {
  std::string_view s = t;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const std::string l = lower(std::string(s));
  const std::string_view body = std::string_view(l).substr(!l.empty() && l[0] == '-' ? 1 : 0);
  if (body.substr(0, 3) == "nan") return quote(t) + " is not a number (NaN)";
  if (body == "inf" || body == "infinity") return quote(t) + " is infinite";
  for (char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
          c == '+' || c == '-'))
      return "malformed number " + quote(t);
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ptr != s.data() + s.size() || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
    return "malformed number " + quote(t);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves v untouched; strtod gives the nearest double (0 or a subnormal on
    // underflow, infinity on overflow).
    const std::string copy(s);
    char* end = nullptr;
    v = std::strtod(copy.c_str(), &end);
    if (end != copy.c_str() + copy.size()) return "malformed number " + quote(t);
  }
  if (!std::isfinite(v)) return quote(t) + " overflows a double";
  out = v;
  return std::nullopt;
}

bool finite(const Vec3<double>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
bool zero(const Vec3<double>& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

constexpr const char* kNeedColumns = "a point cloud needs six columns x y z nx ny nz";

// ---------------------------------------------------------------------------------------------
// Text: .xyz / .txt / .pts

PointCloud read_text_cloud(const std::string& path) {
  const std::string text = read_all(path);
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

// ---------------------------------------------------------------------------------------------
// PLY

struct PlyProperty {
  std::string name, type;  // type: scalar type, or the item type of a list
  bool list = false;
  int line = 0;
  std::string count_type;  // lists: the type of the length
};

struct PlyElement {
  std::string name;
  long long count = 0;
  int line = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;  // ascii, binary_little_endian, binary_big_endian
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // byte offset of the first byte after the end_header line
  int header_lines = 0;
};

bool known_ply_type(const std::string& t) {
  static const char* const types[] = {"char",   "uchar", "short",  "ushort", "int",    "uint",
                                      "float",  "double", "int8",  "uint8",  "int16",  "uint16",
                                      "int32",  "uint32", "float32", "float64"};
  return std::find(std::begin(types), std::end(types), t) != std::end(types);
}

bool is_float_type(const std::string& t) {
  return t == "float" || t == "double" || t == "float32" || t == "float64";
}

bool is_double_type(const std::string& t) { return t == "double" || t == "float64"; }

bool is_vertex_element(const std::string& name) { return name == "vertex" || name == "vertices"; }

PlyHeader parse_ply_header(const std::string& path, std::string_view text) {
  PlyHeader h;
  bool ended = false;
  std::vector<std::string_view> tokens;
  int last = 0;
  std::size_t pos = 0;
  int number = 0;
  while (pos < text.size() && !ended) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    last = ++number;
    tokenize(line, tokens);
    if (number == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply")
        throw FileError(path, 1, "missing 'ply' signature on the first line");
      continue;
    }
    if (number == 2) {
      // CGAL's reader requires the format on the second line, as the PLY specification does.
      if (tokens.size() != 3 || tokens[0] != "format")
        throw FileError(path, 2, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0' "
                                 "on the second line");
      h.format = std::string(tokens[1]);
      if (h.format != "ascii" && h.format != "binary_little_endian" && h.format != "binary_big_endian")
        throw FileError(path, 2, "unknown PLY format " + quote(tokens[1]));
      continue;
    }
    if (tokens.empty()) throw FileError(path, number, "blank line in the PLY header");
    const std::string_view kw = tokens[0];
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "end_header") {
      if (tokens.size() != 1) throw FileError(path, number, "malformed end_header line");
      ended = true;
    } else if (kw == "element") {
      long long n = -1;
      if (tokens.size() == 3) {
        const auto r = std::from_chars(tokens[2].data(), tokens[2].data() + tokens[2].size(), n);
        if (r.ec != std::errc() || r.ptr != tokens[2].data() + tokens[2].size()) n = -1;
      }
      if (n < 0) throw FileError(path, number, "malformed element line (expected 'element NAME COUNT')");
      h.elements.push_back({std::string(tokens[1]), n, number, {}});
    } else if (kw == "property") {
      if (h.elements.empty()) throw FileError(path, number, "property line before any element line");
      PlyProperty p;
      p.line = number;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() != 5)
          throw FileError(path, number, "malformed list property (expected 'property list COUNT_TYPE ITEM_TYPE NAME')");
        if (!known_ply_type(std::string(tokens[2])) || !known_ply_type(std::string(tokens[3])))
          throw FileError(path, number, "unknown PLY type in " + quote(line));
        p.list = true;
        p.count_type = std::string(tokens[2]);
        p.type = std::string(tokens[3]);
        p.name = std::string(tokens[4]);
      } else {
        if (tokens.size() != 3) throw FileError(path, number, "malformed property line (expected 'property TYPE NAME')");
        if (!known_ply_type(std::string(tokens[1])))
          throw FileError(path, number, "unknown PLY type " + quote(tokens[1]));
        p.type = std::string(tokens[1]);
        p.name = std::string(tokens[2]);
      }
      h.elements.back().properties.push_back(p);
    } else {
      throw FileError(path, number, "unknown PLY header keyword " + quote(kw));
    }
  }
  if (!ended) throw FileError(path, last, "the PLY header has no end_header line");
  h.data_offset = std::min(pos, text.size());
  h.header_lines = number;
  return h;
}

// Checks an ASCII PLY body record by record (one record per line): token counts, list lengths,
// and the vertex numbers. Returns the line of every vertex record.
std::vector<int> scan_ascii_ply(const std::string& path, std::string_view text, const PlyHeader& h) {
  std::vector<int> vertex_lines;
  std::vector<std::pair<int, std::string_view>> lines;  // non-blank data lines
  int number = h.header_lines;
  for_each_line(text.substr(h.data_offset), [&](int n, std::string_view line) {
    number = h.header_lines + n;
    for (char c : line)
      if (!is_space(c)) {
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
    for (long long r = 0; r < e.count; ++r, ++li) {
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
            record_error("list length " + quote(tokens[t]) + " is not a non-negative integer");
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
                record_error("property " + p.name + ": " + quote(tokens[t]) + " overflows a float (declared '" +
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

// Binary PLY: CGAL 5.5 resizes a buffer to each list length it reads (also in the elements it
// ignores) before reading the items; a 150-byte file declaring a face list of 2e9 ints took 8 GB
// (found by fuzzing). Walks the records and refuses a list the file cannot hold.
void check_binary_ply_lists(const std::string& path, std::string_view text, const PlyHeader& h) {
  auto size_of = [](const std::string& t) -> std::size_t {
    if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
    if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
    if (t == "double" || t == "float64") return 8;
    return 4;  // known_ply_type() allows only these
  };
  const bool big = h.format == "binary_big_endian";
  std::size_t pos = h.data_offset;
  // CGAL drops a list whose length type is not an integer type, and loops over the count of an
  // element without properties doing nothing ("element face 1000000000000000000": a hang).
  for (const PlyElement& e : h.elements) {
    for (const PlyProperty& p : e.properties)
      if (p.list && is_float_type(p.count_type))
        throw FileError(path, p.line, "list '" + p.name + "': the length type must be an integer type");
    if ((e.count > 0 && e.properties.empty()) || static_cast<unsigned long long>(e.count) > text.size())
      throw FileError(path, e.line, "element '" + e.name + "' declares " + std::to_string(e.count) + " records" +
                                        (e.properties.empty() ? " and no properties" : ", more than the file holds"));
  }
  for (const PlyElement& e : h.elements)
    for (long long r = 0; r < e.count; ++r)
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          pos += size_of(p.type);
          if (pos > text.size()) return;  // ends early: CGAL's read reports it
          continue;
        }
        const std::size_t n = size_of(p.count_type);
        if (pos + n > text.size()) return;
        unsigned char b[8] = {};
        for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(text[pos + (big ? n - 1 - i : i)]);
        pos += n;
        double length;
        std::uint64_t u = 0;
        std::memcpy(&u, b, n);
        if (p.count_type == "float" || p.count_type == "float32") {
          float f;
          std::memcpy(&f, b, 4);
          length = f;
        } else if (p.count_type == "double" || p.count_type == "float64") {
          std::memcpy(&length, b, 8);
        } else {
          length = (p.count_type[0] != 'u' && (u >> (8 * n - 1))) ? -1.0 : static_cast<double>(u);
        }
        const double room = static_cast<double>(text.size() - pos);
        if (!(length >= 0) || length * static_cast<double>(size_of(p.type)) > room)
          throw FileError(path, p.line, "'" + e.name + "' record " + std::to_string(r) + ": list '" + p.name +
                                            "' of length " + format_double(length) +
                                            ": negative, not a number, or more than the file holds");
        pos += static_cast<std::size_t>(length) * size_of(p.type);
      }
}

PointCloud read_ply_cloud(const std::string& path) {
  PointCloud cloud;
  const std::string text = read_all(path);
  const PlyHeader h = parse_ply_header(path, text);

  // The vertex element and its properties.
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : h.elements) {
    if (!is_vertex_element(e.name)) continue;
    if (vertex) throw FileError(path, e.line, "more than one vertex element");
    vertex = &e;
  }
  if (!vertex) throw FileError(path, 0, "the PLY file has no vertex element");
  const PlyProperty* found[6] = {};
  static const char* const names[] = {"x", "y", "z", "nx", "ny", "nz"};
  std::vector<std::string> ignored_properties;
  for (const PlyProperty& p : vertex->properties) {
    bool used = false;
    for (int k = 0; k < 6; ++k)
      if (p.name == names[k]) {
        if (found[k]) throw FileError(path, p.line, "vertex property '" + p.name + "' declared twice");
        found[k] = &p;
        used = true;
      }
    if (!used) ignored_properties.push_back(p.name);
  }
  for (int k = 0; k < 3; ++k)
    if (!found[k]) throw FileError(path, vertex->line, std::string("the vertex element has no '") + names[k] + "' property");
  if (!found[3] || !found[4] || !found[5])
    throw FileError(path, vertex->line, "no normals: the vertex element lacks nx ny nz properties; " +
                                            std::string(kNeedColumns) + " (x y z nx ny nz)");
  for (const PlyProperty* p : found)
    if (p->list || !is_float_type(p->type))
      throw FileError(path, p->line, "vertex property '" + p->name + "' is declared " +
                                         (p->list ? "a list" : "'" + p->type + "'") +
                                         "; point coordinates and normals must be float or double");
  if (vertex->count == 0) throw FileError(path, vertex->line, "the file holds no points");
  if (vertex->count >= INT_MAX) throw FileError(path, vertex->line, "too many points (more than 2^31 - 1)");
  check_cloud_size(path, vertex->line, static_cast<unsigned long long>(vertex->count));

  const bool ascii = h.format == "ascii";
  std::vector<int> vertex_lines;
  if (ascii) vertex_lines = scan_ascii_ply(path, text, h);
  else check_binary_ply_lists(path, text, h);

  using PV = std::pair<Point, Vector>;
  std::vector<PV> read;
  read.reserve(static_cast<std::size_t>(std::min<long long>(vertex->count, 1 << 24)));
  bool ok = false;
  std::string cgal_error;
  try {
    ok = CGAL::IO::read_PLY(path, std::back_inserter(read),
                            CGAL::parameters::point_map(CGAL::First_of_pair_property_map<PV>())
                                .normal_map(CGAL::Second_of_pair_property_map<PV>()));
  } catch (const std::exception& e) {
    cgal_error = e.what();
  }
  if (!ok || read.size() != static_cast<std::size_t>(vertex->count))
    throw FileError(path, 0, "cannot parse the file as PLY (" + h.format + ")" +
                                 (cgal_error.empty() ? std::string(": the data ends early or is malformed")
                                                     : ": " + cgal_error));
  auto where = [&](std::size_t i) { return ascii && i < vertex_lines.size() ? vertex_lines[i] : 0; };
  cloud.points.reserve(read.size());
  cloud.normals.reserve(read.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    const Vec3<double> p{read[i].first.x(), read[i].first.y(), read[i].first.z()};
    const Vec3<double> n{read[i].second.x(), read[i].second.y(), read[i].second.z()};
    if (!finite(p) || !finite(n))
      throw FileError(path, where(i), "vertex " + std::to_string(i) + " has a non-finite value: point " +
                                          format_vec(p) + ", normal " + format_vec(n));
    if (zero(n)) throw FileError(path, where(i), "vertex " + std::to_string(i) + ": the normal is the zero vector");
    cloud.points.push_back(p);
    cloud.normals.push_back(n);
  }
  for (const PlyElement& e : h.elements)
    if (&e != vertex)
      cloud.notes.push_back("PLY: ignored the '" + e.name + "' element (" + std::to_string(e.count) +
                            " records); only the vertices are read as a point cloud");
  if (!ignored_properties.empty()) {
    std::string list;
    for (const auto& n : ignored_properties) list += (list.empty() ? "" : " ") + n;
    cloud.notes.push_back("PLY: ignored the vertex properties " + list);
  }
  return cloud;
}

// ---------------------------------------------------------------------------------------------
// Clouds as contact points

void check_cloud(const PointCloud& cloud) {
  if (cloud.normals.size() != cloud.points.size())
    throw InputError("cloud", "", "the cloud has " + std::to_string(cloud.points.size()) + " points but " +
                                      std::to_string(cloud.normals.size()) + " normals");
  if (cloud.points.size() >= static_cast<std::size_t>(INT_MAX))
    throw InputError("cloud", "", "too many points (more than 2^31 - 1)");
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!finite(cloud.points[i]) || !finite(cloud.normals[i]))
      throw InputError("cloud", std::to_string(i), "point has a non-finite coordinate or normal");
    if (zero(cloud.normals[i])) throw InputError("cloud", std::to_string(i), "point has a zero normal");
  }
}

// Symmetric k-nearest-neighbour graph as sorted CSR.
void knn_graph(const std::vector<Vec3<double>>& pts, int k, std::vector<int>& offsets,
               std::vector<int>& adjacency) {
  using Base = CGAL::Search_traits_3<Kernel>;
  using Pmap = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, Pmap, Base>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  using Tree = Search::Tree;
  using Distance = Search::Distance;

  const std::size_t n = pts.size();
  std::vector<Point> points;
  points.reserve(n);
  for (const auto& p : pts) points.emplace_back(p[0], p[1], p[2]);
  Pmap pmap = CGAL::make_property_map(points);
  Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(n),
            Tree::Splitter(), Traits(pmap));
  tree.build();
  const Distance distance(pmap);

  // Directed k nearest of every point.
  const auto ku = static_cast<std::size_t>(k);
  std::vector<int> nearest(n * ku);
  for (std::size_t i = 0; i < n; ++i) {
    // k + 1 nearest, exact search (eps = 0), sorted by distance; then drop i itself, or the
    // farthest when i is hidden among more than k coincident points.
    Search search(tree, points[i], static_cast<unsigned int>(k + 1), 0.0, true, distance);
    std::size_t taken = 0;
    for (auto it = search.begin(); it != search.end() && taken < ku; ++it) {
      const std::size_t j = it->first;
      if (j == i) continue;
      nearest[i * ku + taken++] = static_cast<int>(j);
    }
    CERTGRASP_ASSERT(taken == ku, "k-nearest-neighbour search returned too few points");
  }
  // Symmetric closure: row i holds its own k nearest and every j that chose i; then each row is
  // sorted and deduplicated in place and the rows are compacted.
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    start[i + 1] += ku;
    for (std::size_t t = 0; t < ku; ++t) ++start[static_cast<std::size_t>(nearest[i * ku + t]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<int> rows(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t t = 0; t < ku; ++t) {
      const auto j = static_cast<std::size_t>(nearest[i * ku + t]);
      rows[fill[i]++] = static_cast<int>(j);
      rows[fill[j]++] = static_cast<int>(i);
    }
  offsets.assign(n + 1, 0);
  adjacency.clear();
  adjacency.reserve(rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    auto b = rows.begin() + static_cast<std::ptrdiff_t>(start[i]);
    auto e = rows.begin() + static_cast<std::ptrdiff_t>(start[i + 1]);
    std::sort(b, e);
    adjacency.insert(adjacency.end(), b, std::unique(b, e));
    offsets[i + 1] = static_cast<int>(adjacency.size());
  }
}

Vec3<Exact> exact_vec(const Vec3<double>& v) {
  return {exact_from_double(v[0], "cloud"), exact_from_double(v[1], "cloud"), exact_from_double(v[2], "cloud")};
}

// Sign of n . (c - p), exactly: a double evaluation with a generous error bound, exact otherwise.
int facing_sign(const Vec3<double>& n, const Vec3<double>& p, const Vec3<double>& cd, const Vec3<Exact>& c) {
  double s = 0, m = 0;
  for (int k = 0; k < 3; ++k) {
    s += n[k] * (cd[k] - p[k]);
    m += std::fabs(n[k]) * (std::fabs(cd[k]) + std::fabs(p[k]));
  }
  // The rounding error of s (c rounded to cd included) is below 8 u m plus underflow terms far
  // below 1e-300; 1e-10 m is a wide margin.
  if (std::isfinite(s) && std::isfinite(m) && m > 1e-200 && std::fabs(s) > 1e-10 * m)
    return s > 0 ? 1 : -1;
  const Vec3<Exact> en = exact_vec(n), ep = exact_vec(p);
  return sgn(dot(en, c - ep));
}

}  // namespace

// ---------------------------------------------------------------------------------------------

PointCloud read_point_cloud(const std::string& path) {
  const CloudFormat format = cloud_format_of(path);
  check_readable(path);
  PointCloud cloud = format == CloudFormat::ply ? read_ply_cloud(path) : read_text_cloud(path);
  check_cloud_size(path, 0, cloud.points.size());
  return cloud;
}

Vec3<Exact> cloud_centroid(const PointCloud& cloud) {
  if (cloud.points.empty()) throw GeometryError("the point cloud is empty: it has no centroid");
  // Exact sum on integers times a common power of two, as for meshes.
  Mesh as_mesh;
  as_mesh.vertices = cloud.points;
  const ScaledIntegerVertices iv = scaled_integer_vertices(as_mesh);
  Vec3<mpz_class> sum{0, 0, 0};
  for (const auto& v : iv.coords)
    for (int k = 0; k < 3; ++k) sum[k] += v[k];
  const Exact count(static_cast<unsigned long>(cloud.points.size()));
  Vec3<Exact> c;
  for (int k = 0; k < 3; ++k) {
    c[k] = times_power_of_two(sum[k], iv.exponent) / count;
    c[k].canonicalize();
  }
  return c;
}

template <class T>
ContactPointSet<T> cloud_contact_points(const PointCloud& cloud, const CloudOptions& options,
                                        std::vector<std::string>* notes) {
  check_cloud(cloud);
  const int k = options.neighbours;
  if (k < 1 || k > 64)
    throw InputError("neighbours", std::to_string(k), "must be in [1, 64]");
  if (static_cast<std::size_t>(k) >= cloud.size())
    throw InputError("neighbours", std::to_string(k),
                     "must be smaller than the number of points (" + std::to_string(cloud.size()) + ")");
  if (options.given != CloudNormals::inward && options.given != CloudNormals::outward)
    throw InputError("cloud-normals", std::to_string(static_cast<int>(options.given)), "invalid value");
  const bool flip = options.given == CloudNormals::outward;

  // Orientation check against the centroid, on the inward normals.
  const Vec3<Exact> c = cloud_centroid(cloud);
  const Vec3<double> cd = vec3_from_exact<double>(c);
  std::size_t away = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    Vec3<double> n = cloud.normals[i];
    if (flip) n = {-n[0], -n[1], -n[2]};
    if (facing_sign(n, cloud.points[i], cd, c) < 0) ++away;
  }
  const std::string counts = std::to_string(away) + " of " + std::to_string(cloud.size());
  if (2 * away > cloud.size()) {
    const CloudNormals other = flip ? CloudNormals::inward : CloudNormals::outward;
    throw GeometryError(
        "the point-cloud normals look reversed (outward taken for inward): " + counts +
        " normals, taken as inward (declared " + to_string(options.given) +
        "), point away from the cloud's centroid; the file's normals seem to be " + to_string(other) +
        ": declare them " + to_string(other));
  }

  ContactPointSet<T> out;
  out.kind = PointKind::cloud;
  out.exact_normals = false;
  out.points.resize(cloud.size());
  out.normals.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    Vec3<double> n = cloud.normals[i];
    if (flip) n = {-n[0], -n[1], -n[2]};
    if constexpr (is_exact_v<T>) {
      out.points[i] = exact_vec(cloud.points[i]);
      out.normals[i] = exact_vec(n);
    } else {
      out.points[i] = cloud.points[i];
      out.normals[i] = n;
    }
  }
  knn_graph(cloud.points, k, out.neighbour_offsets, out.neighbours);

  if (notes) {
    notes->push_back(std::string("point-cloud normals are taken as given (estimates from the file, not exact "
                                 "surface normals)") +
                     (flip ? "; the file's outward normals are negated" : "; the file's normals are inward"));
    if (away > 0)
      notes->push_back(counts + " inward cloud normals point away from the cloud's centroid "
                                "(n . (c - p) < 0; expected where the object is not convex)");
  }
  return out;
}

template ContactPointSet<Exact> cloud_contact_points<Exact>(const PointCloud&, const CloudOptions&,
                                                             std::vector<std::string>*);
template ContactPointSet<double> cloud_contact_points<double>(const PointCloud&, const CloudOptions&,
                                                               std::vector<std::string>*);

}  // namespace certgrasp
