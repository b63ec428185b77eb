#pragma once
/// @file
/// Input limits: an input beyond them is refused at once with a clear one-line error (FileError
/// or InputError; CLI exit code 2) naming the limit and its environment variable, checked while
/// reading (before memory or time is spent on it), instead of running out of memory or
/// computing for hours. The defaults are far above what an exact grasp analysis can use (its cost
/// is in the 6D hull) and far below what fits in memory: an object keeps exact rational points
/// and normals per face, about 1 KB per face. Table and measurements: docs/robustness.md,
/// section "Input size limits".
///
/// Every reader takes an optional InputLimits; by default InputLimits::from_environment(), that
/// is the defaults below unless a CERTGRASP_MAX_* variable raises or lowers one of them.

#include <cstddef>
#include <cstdint>
#include <string>

namespace certgrasp {

/// The limits of one read (a value type: no global state). Each field has an environment
/// variable CERTGRASP_MAX_<FIELD IN UPPER CASE> (e.g. CERTGRASP_MAX_FILE_BYTES) read by
/// from_environment().
struct InputLimits {
  /// Bytes of one input file (mesh, point cloud, wrench file), by its size before reading.
  std::uintmax_t file_bytes = std::uintmax_t{1} << 30;  // 1 GiB
  /// Bytes read from a stream, a pipe or a device (whose size is not known): the reading stops
  /// at the limit.
  std::uintmax_t stream_bytes = std::uintmax_t{1} << 28;  // 256 MiB
  /// Bytes of one line of a text input (wrench file, OFF, OBJ, ASCII STL, ASCII PLY, XYZ).
  std::size_t line_bytes = std::size_t{1} << 20;  // 1 MiB
  /// Decimal digits of the numerator and of the denominator of one exact number, as written
  /// ("p/q") or as a decimal denotes it (the digits of 1.5e3 = 1500 are 4, of 1e-3 = 1/1000 are
  /// 1 and 4), checked on the text before the number is built: 4096 digits are 13,600 bits.
  /// Every number read within the limit is written back (to_string) within it.
  std::size_t number_digits = 4096;
  /// Mesh vertices and faces (polygons, before the triangle checks).
  std::size_t mesh_vertices = 2'000'000;
  std::size_t mesh_faces = 2'000'000;
  /// Points of a point cloud.
  std::size_t cloud_points = 2'000'000;
  /// Wrenches of a wrench file (one per line).
  std::size_t wrenches = 100'000;
  /// Primitive wrenches per contact of a contact model (m, m + 2 or (2K - 1) J + 2).
  std::size_t primitives_per_contact = 4096;
  /// Wrenches entering the 6D hull of one grasp: contacts x primitives per contact. 4 x 256
  /// (a fine research model) is the largest product kept; the hull's time grows steeply with it
  /// (measurements: docs/robustness.md), so 400 x 8 or 4 x 4096 are refused at once.
  std::size_t grasp_wrenches = 1024;

  /// The defaults, each replaced by its CERTGRASP_MAX_* environment variable when set.
  /// Throws InputError(variable, value, ...) when a set variable is not a positive decimal
  /// integer (at most 2^63 - 1).
  static InputLimits from_environment();
};

/// Throws InputError("contact model", ...) when `primitives_per_contact` exceeds
/// limits.primitives_per_contact, and InputError("contacts", ...) when `contacts` x
/// `primitives_per_contact` exceeds limits.grasp_wrenches (contacts = 0 checks the model only).
void check_grasp_size(std::size_t contacts, std::size_t primitives_per_contact,
                      const InputLimits& limits = InputLimits::from_environment());

}  // namespace certgrasp
