#include "io/cgal_guards.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"
#include "io/buffer_stream.hpp"
#include "io/mesh_scan.hpp"
#include "io/text_scan.hpp"

namespace certgrasp::internal {

std::string off_colour_problem(std::span<const std::string_view> tokens, std::size_t first, bool& seen) {
  if constexpr (!kGuardCgalReaders) return "";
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

void check_binary_off(const std::string& name, std::string_view text) {
  if constexpr (!kGuardCgalReaders) return;
  // The header line: the first line with a token outside comments, "KEYWORD BINARY".
  std::string keyword;
  std::size_t eol = 0;
  for (std::size_t start = 0; keyword.empty(); start = eol + 1) {
    eol = text.find('\n', start);
    if (eol == std::string_view::npos) return;
    const SplitLines split = split_lines(text.substr(start, eol - start), true);
    if (!split.lines.empty()) keyword = std::string(split.lines[0].tokens[0]);
  }

  std::size_t pos = eol + 1;
  auto i32 = [&](long long& v) {
    if (pos + 4 > text.size()) return false;
    std::uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u = (u << 8) | static_cast<unsigned char>(text[pos++]);
    v = static_cast<std::int32_t>(u);
    return true;
  };
  long long nv = 0, nf = 0, ne = 0;
  if (!i32(nv) || !i32(nf) || !i32(ne)) throw FileError(name, 0, "the binary OFF header is truncated");
  const auto room = static_cast<long long>(text.size() - pos);
  if (nv < 0 || nf < 0 || nv * 12 + nf * 8 > room)
    throw FileError(name, 0, "the binary header announces " + std::to_string(nv) + " vertices and " +
                                 std::to_string(nf) + " faces, more than the " + std::to_string(room) +
                                 " bytes that follow can hold");
  if (keyword != "OFF")
    throw FileError(name, 0, "binary " + keyword + " (per-vertex attributes) is not supported; use plain "
                             "OFF BINARY or an ASCII file");
  pos += static_cast<std::size_t>(nv) * 12;
  // Faces as CGAL 5.5's polygon-soup reader reads them: a count and the indices (it does not
  // consume the per-face colour count of the OFF specification, so it misreads every face after
  // the first of such files; they are refused below or after CGAL, never accepted wrongly).
  if (pos > text.size()) throw FileError(name, 0, "the file ends inside the " + std::to_string(nv) + " vertices");
  for (long long j = 0; j < nf; ++j) {
    long long k = 0;
    if (!i32(k))
      throw FileError(name, 0, "the file ends after " + std::to_string(j) + " of " + std::to_string(nf) + " faces");
    if (!valid_face_size(k))
      throw FileError(name, 0, face_size_error(static_cast<std::size_t>(j), k));
    if (static_cast<unsigned long long>(k) * 4 > text.size() - pos)
      throw FileError(name, 0, "the file ends after " + std::to_string(j) + " of " + std::to_string(nf) + " faces");
    pos += static_cast<std::size_t>(k) * 4;
  }
}

void check_binary_stl(const std::string& name, std::string_view text) {
  if constexpr (!kGuardCgalReaders) return;
  if (text.size() < 84) return;
  std::uint32_t n = 0;
  std::memcpy(&n, text.data() + 80, 4);  // native order, as CGAL reads it
  if (84 + 50ull * n > text.size()) return;
  for (std::uint32_t i = 0; i < n; ++i)
    for (int k = 0; k < 9; ++k) {
      float x;
      std::memcpy(&x, text.data() + 84 + 50ull * i + 12 + 4 * k, 4);
      if (!std::isfinite(x))
        throw FileError(name, 0, "facet " + std::to_string(i) + " has a non-finite vertex coordinate");
    }
}

void check_ply_property_order(const std::string& name, const PlyHeader& header) {
  if constexpr (!kGuardCgalReaders) return;
  if (header.orphan_property_line)
    throw FileError(name, header.orphan_property_line, "property line before any element line");
}

void check_ply_vertex_coordinate_types(const std::string& name, const PlyHeader& header) {
  if constexpr (!kGuardCgalReaders) return;
  // CGAL fails before it reads a vertex without end_header or a known format on line 2.
  const bool known = header.format == "ascii" || header.format == "binary_little_endian" ||
                     header.format == "binary_big_endian";
  if (!header.ended || header.format_line != 2 || !known) return;
  for (const PlyElement& e : header.elements) {
    if (!is_vertex_element(e.name)) continue;
    for (const PlyProperty& p : e.properties)
      // Properties of unknown types are dropped by CGAL (and harmless); the others are kept.
      if ((p.name == "x" || p.name == "y" || p.name == "z") && ply_type_size(p.type) &&
          (p.list ? ply_type_size(p.count_type) != 0 : !is_float_type(p.type)))
        throw FileError(name, p.line, "vertex property '" + p.name + "' is declared " +
                                          (p.list ? std::string("a list") : "'" + p.type + "'") +
                                          "; vertex coordinates must be float or double");
  }
}

namespace {

// The binary value of `type` at pos (advanced past it) as a double (a negative integer as -1),
// or nothing for an unknown type or at the end of the data.
std::optional<double> binary_value(std::string_view text, std::size_t& pos, std::string_view type, bool big) {
  const auto n = static_cast<std::size_t>(ply_type_size(type));
  if (n == 0 || pos + n > text.size()) return std::nullopt;
  unsigned char b[8] = {};
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(text[pos + (big ? n - 1 - i : i)]);
  pos += n;
  if (type == "float" || type == "float32") {
    float x;
    std::memcpy(&x, b, 4);
    return x;
  }
  if (type == "double" || type == "float64") {
    double x;
    std::memcpy(&x, b, 8);
    return x;
  }
  std::uint64_t u = 0;
  std::memcpy(&u, b, n);
  if (type[0] != 'u' && (u >> (8 * n - 1))) return -1.0;  // negative
  return static_cast<double>(u);
}

}  // namespace

void check_ply_mesh_lists(const std::string& name, std::string_view text, const PlyHeader& header,
                          const InputLimits& limits) {
  if constexpr (!kGuardCgalReaders) return;
  struct Property {
    std::string count_type;  // empty: a scalar
    int size;
  };
  // The properties as CGAL keeps them: a property of an unknown type is dropped, a list needs
  // an integer length type.
  std::vector<std::pair<unsigned long long, std::vector<Property>>> elements;
  for (const PlyElement& e : header.elements) {
    std::vector<Property> props;
    for (const PlyProperty& p : e.properties) {
      if (p.list && !p.type.empty() && ply_type_size(p.type) && ply_type_size(p.count_type) &&
          !is_float_type(p.count_type))
        props.push_back({p.count_type, ply_type_size(p.type)});
      else if (!p.list && ply_type_size(p.type))
        props.push_back({"", ply_type_size(p.type)});
    }
    elements.emplace_back(e.count, std::move(props));
  }
  for (const auto& [count, props] : elements)
    if ((count > 0 && props.empty()) || count > text.size())
      throw FileError(name, 0, "a PLY element declares " + std::to_string(count) + " records" +
                                   (props.empty() ? " and no properties" : ", more than the file can hold"));
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") check_mesh_counts(name, e.count, 0, limits);
    if (e.name == "face") check_mesh_counts(name, 0, e.count, limits);
  }
  if (!header.ended) return;
  // The format as the last format line with a word gives it.
  std::string format;
  for (const auto& [line, word] : header.format_lines)
    if (!word.empty()) format = word;
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  std::size_t pos = header.data_offset;
  BufferStream tokens(ascii ? text.substr(pos) : std::string_view());
  // The next number of type t (as a double), or nothing at the end of the data.
  auto next = [&](const std::string& t) -> std::optional<double> {
    if (!ascii) return binary_value(text, pos, t, big);
    std::string tok;
    if (!(tokens >> tok)) return std::nullopt;
    return std::strtod(tok.c_str(), nullptr);
  };
  // Skips k items of `size` bytes (binary) or k tokens (ASCII); false at the end of the data.
  auto skip = [&](double k, int size) {
    if (!ascii) {
      if (size == 0) return false;
      pos += static_cast<std::size_t>(k) * static_cast<std::size_t>(size);
      return pos <= text.size();
    }
    std::string tok;
    for (double i = 0; i < k; ++i)
      if (!(tokens >> tok)) return false;
    return true;
  };
  // Binary data that ends inside a record is refused here: CGAL 5.5's binary reader does not
  // check its reads, so past the end it would take an uninitialised list length (up to 2^32
  // items) before failing. ASCII data that ends early is left to CGAL, whose reads fail cleanly.
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& [count, props] = elements[e];
    const auto ended = [&, count = count](unsigned long long r) {
      if (ascii) return;
      const PlyElement& element = header.elements[e];
      throw FileError(name, element.line,
                      "the binary PLY data ends inside record " + std::to_string(r) + " of element '" + element.name +
                          "' (it declares " + std::to_string(count) + ")");
    };
    for (unsigned long long r = 0; r < count; ++r)
      for (const Property& p : props) {
        if (p.count_type.empty()) {
          if (!skip(1, p.size)) return ended(r);
          continue;
        }
        const std::optional<double> n = next(p.count_type);
        if (!n) return ended(r);
        const double room = static_cast<double>(text.size() - std::min(pos, text.size()));
        if (!(*n >= 0) || *n > room)
          throw FileError(name, 0, "a '" + p.count_type + "' list length of " + format_double(*n) +
                                       " items: negative, not a number, or more than the file can hold");
        if (!skip(*n, p.size)) return ended(r);
      }
  }
}

void check_ply_cloud_lists(const std::string& name, std::string_view text, const PlyHeader& header) {
  if constexpr (!kGuardCgalReaders) return;
  const bool big = header.format == "binary_big_endian";
  std::size_t pos = header.data_offset;
  // CGAL drops a list whose length type is not an integer type, and loops over the count of an
  // element without properties doing nothing ("element face 1000000000000000000": a hang).
  for (const PlyElement& e : header.elements) {
    for (const PlyProperty& p : e.properties)
      if (p.list && is_float_type(p.count_type))
        throw FileError(name, p.line, "list '" + p.name + "': the length type must be an integer type");
    if ((e.count > 0 && e.properties.empty()) || e.count > text.size())
      throw FileError(name, e.line, "element '" + e.name + "' declares " + std::to_string(e.count) + " records" +
                                        (e.properties.empty() ? " and no properties" : ", more than the file holds"));
  }
  for (const PlyElement& e : header.elements)
    for (unsigned long long r = 0; r < e.count; ++r)
      for (const PlyProperty& p : e.properties) {
        const auto item = static_cast<std::size_t>(ply_type_size(p.type));
        // Data that ends inside a record is refused here (see check_ply_mesh_lists).
        const auto ended = [&] {
          return FileError(name, e.line, "the binary PLY data ends inside record " + std::to_string(r) +
                                             " of element '" + e.name + "' (it declares " + std::to_string(e.count) +
                                             ")");
        };
        if (!p.list) {
          pos += item;
          if (pos > text.size()) throw ended();
          continue;
        }
        const std::optional<double> length = binary_value(text, pos, p.count_type, big);
        if (!length) throw ended();
        const double room = static_cast<double>(text.size() - pos);
        if (!(*length >= 0) || *length * static_cast<double>(item) > room)
          throw FileError(name, p.line, "'" + e.name + "' record " + std::to_string(r) + ": list '" + p.name +
                                            "' of length " + format_double(*length) +
                                            ": negative, not a number, or more than the file holds");
        pos += static_cast<std::size_t>(*length) * item;
      }
}

}  // namespace certgrasp::internal
