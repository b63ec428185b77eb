#pragma once
// Guards against behaviours of CGAL 5.5's readers that crash, hang or allocate without bound on
// hostile input (each found by fuzzing; tests/robustness/fuzz_regression_test.cpp). They run on
// the bytes before CGAL reads them and refuse with a FileError (internal to the library).
//
// Gated on the CGAL version: the behaviours were found and checked in CGAL 5.5 (the version the
// library is built and fuzzed with) and are assumed in every later release until that release's
// readers have been checked with the fuzz regression tests; then give the guard an upper bound
// (kGuardCgalReaders below, or one bound per guard).

#include <CGAL/config.h>
#include <CGAL/version.h>

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "certgrasp/io/input_limits.hpp"
#include "io/ply_header.hpp"

namespace certgrasp::internal {

/// True when the guards below are needed: CGAL 5.5 and later (not yet checked to be fixed).
inline constexpr bool kGuardCgalReaders = CGAL_VERSION_NR >= CGAL_VERSION_NUMBER(5, 5, 0);

/// Colours of a C-prefixed OFF record (tokens[first..]), as CGAL 5.5 reads them: it indexes a
/// 149-entry colour map with a single value (a negative one read out of bounds: a segfault),
/// casts three or four values to unsigned char (out of range: undefined), and once a record had
/// colours reads three values for every later record (`seen` carries that state). Returns the
/// problem, or an empty string.
std::string off_colour_problem(std::span<const std::string_view> tokens, std::size_t first, bool& seen);

/// Binary OFF: CGAL 5.5 resizes its arrays to the header counts and each polygon to its vertex
/// count as read, and reads the int32 counts without checking the stream (an uninitialised
/// count at the end of a truncated file). Refuses counts the bytes cannot hold, truncated
/// headers and face lists, faces that are not triangles, and binary OFF with per-vertex
/// attributes (whose records cannot be walked safely). Throws FileError(name, 0, ...).
void check_binary_off(const std::string& name, std::string_view text);

/// Binary STL: CGAL 5.5 merges corners in a std::map<Point>; a NaN corner breaks its ordering
/// and was silently merged into another vertex. Throws FileError(name, 0, ...) for a non-finite
/// corner of a file whose size fits its facet count.
void check_binary_stl(const std::string& name, std::string_view text);

/// CGAL 5.5's PLY reader adds each header `property` to m_elements.back(): a property line
/// before any element line is undefined behaviour there (a segfault). Throws
/// FileError(name, line, ...) for such a line.
void check_ply_property_order(const std::string& name, const PlyHeader& header);

/// CGAL 5.5's PLY mesh reader reads the vertex coordinates x y z as float or double whatever
/// their declared type: a vertex property x, y or z of an integer type (or a list) is a null
/// pointer dereference there (a segfault; PLY_element::assign). Throws FileError(name, line, ...)
/// for such a property of a `vertex` / `vertices` element (one of an unknown type CGAL drops).
void check_ply_vertex_coordinate_types(const std::string& name, const PlyHeader& header);

/// CGAL 5.5's PLY mesh reader resizes a buffer to each list length it reads, before reading the
/// items (a 150-byte file declaring a list of 4e9 ints allocated 16 GB), and loops over the count
/// of an element without properties pushing default points (a count of 2^64 - 1: without bound).
/// Walks the records of the ASCII or binary data as CGAL will (dropping properties of unknown
/// types and lists with a non-integer length, as CGAL does) and throws FileError(name, 0, ...)
/// for an element without properties, more records or a list longer than the file can hold,
/// and vertex or face counts beyond the mesh limits. Anything else wrong is left to CGAL and the
/// scanner (the walk just stops).
void check_ply_mesh_lists(const std::string& name, std::string_view text, const PlyHeader& header,
                          const InputLimits& limits);

/// The same CGAL resize in the point-cloud reader, in a binary PLY whose header is well formed
/// (parse_ply_header found no problem), also in the elements the cloud ignores. Throws
/// FileError(name, line, ...) naming the element, record and list, for a list length type that
/// is not an integer type, an element without properties or with more records than the file
/// holds, and a list longer than the rest of the file.
void check_ply_cloud_lists(const std::string& name, std::string_view text, const PlyHeader& header);

}  // namespace certgrasp::internal
