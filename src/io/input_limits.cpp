#include "certgrasp/io/input_limits.hpp"

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <system_error>

#include "certgrasp/errors.hpp"
#include "io/input_bytes.hpp"

namespace certgrasp {

namespace {

// Reads CERTGRASP_MAX_<name> into `field` when it is set.
template <class T>
void from_variable(const char* variable, T& field) {
  const char* text = std::getenv(variable);
  if (!text) return;
  const std::string_view s(text);
  unsigned long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v == 0 ||
      v > static_cast<unsigned long long>(INT64_MAX))
    throw InputError(variable, internal::shown(s), "an input limit must be a positive decimal integer");
  field = static_cast<T>(v);
}

}  // namespace

InputLimits InputLimits::from_environment() {
  InputLimits l;
  from_variable("CERTGRASP_MAX_FILE_BYTES", l.file_bytes);
  from_variable("CERTGRASP_MAX_STREAM_BYTES", l.stream_bytes);
  from_variable("CERTGRASP_MAX_LINE_BYTES", l.line_bytes);
  from_variable("CERTGRASP_MAX_NUMBER_DIGITS", l.number_digits);
  from_variable("CERTGRASP_MAX_MESH_VERTICES", l.mesh_vertices);
  from_variable("CERTGRASP_MAX_MESH_FACES", l.mesh_faces);
  from_variable("CERTGRASP_MAX_CLOUD_POINTS", l.cloud_points);
  from_variable("CERTGRASP_MAX_WRENCHES", l.wrenches);
  from_variable("CERTGRASP_MAX_PRIMITIVES_PER_CONTACT", l.primitives_per_contact);
  from_variable("CERTGRASP_MAX_GRASP_WRENCHES", l.grasp_wrenches);
  return l;
}

void check_grasp_size(std::size_t contacts, std::size_t primitives_per_contact, const InputLimits& limits) {
  if (primitives_per_contact > limits.primitives_per_contact)
    throw InputError("contact model", std::to_string(primitives_per_contact) + " primitives per contact",
                     "more primitive wrenches per contact than " +
                         internal::limit_text("primitives_per_contact", limits.primitives_per_contact));
  if (contacts > 0 && primitives_per_contact > limits.grasp_wrenches / contacts)
    throw InputError("contacts", std::to_string(contacts) + " contacts x " + std::to_string(primitives_per_contact) +
                                     " primitives",
                     "more wrenches in the 6D hull than " + internal::limit_text("grasp_wrenches", limits.grasp_wrenches));
}

namespace internal {

std::string limit_text(std::string_view name, std::uintmax_t value) {
  std::string upper;
  for (char c : name) upper += static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return "the limit " + std::string(name) + " = " + std::to_string(value) + " (set CERTGRASP_MAX_" + upper +
         " to raise it)";
}

std::string shown(std::string_view text) {
  constexpr std::size_t kShown = 40;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kShown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 32 && c < 127) {
      out += static_cast<char>(c);
    } else {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (text.size() > kShown) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

void check_file_size(const std::string& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return;
  if (size > max_bytes)
    throw FileError(path, 0, "the file has " + std::to_string(size) + " bytes, more than " +
                                 limit_text("file_bytes", max_bytes));
}

}  // namespace internal

}  // namespace certgrasp
