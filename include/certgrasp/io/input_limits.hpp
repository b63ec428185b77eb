#pragma once
/// @file
/// Input size limits: an input beyond them is refused with a clear one-line error
/// (FileError or InputError; CLI exit code 2) before memory is allocated for it, instead of
/// running out of memory. The values are far above what an exact grasp analysis can use (its
/// cost is in the hull), and far below what fits in memory: an object keeps exact rational
/// points and normals per face, about 1 KB per face. Table: docs/robustness.md.

#include <cstddef>
#include <cstdint>
#include <string>

namespace certgrasp::limits {

/// Largest input file (mesh, point cloud, wrench file); readers hold two to three copies.
inline constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;  // 1 GiB
/// Largest mesh: vertices and faces (polygons, before triangle checks).
inline constexpr std::size_t kMaxMeshVertices = 2'000'000;
inline constexpr std::size_t kMaxMeshFaces = 2'000'000;
/// Largest point cloud.
inline constexpr std::size_t kMaxCloudPoints = 2'000'000;
/// Largest wrench file (wrenches, one per line).
inline constexpr std::size_t kMaxWrenches = 100'000;
/// Most primitive wrenches per contact of an SFE model ((2K - 1) J + 2): the CLI refuses larger
/// --J / --K (each is bounded on its own too: J <= 4096, K <= 512; --edges <= 4096).
inline constexpr long kMaxPrimitivesPerContact = 4096;

/// Throws FileError if the file at `path` is larger than kMaxFileBytes (a file whose size cannot
/// be read is left to the reader's own error).
void check_file_size(const std::string& path);

}  // namespace certgrasp::limits
