#pragma once
// Vertices as integers times one power of two: the exact integer form behind the fast mpz sums of
// mass properties, contact normals and point-cloud centres (internal to the library).

#include <vector>

#include <gmpxx.h>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/vec3.hpp"

namespace certgrasp {

/// The vertices as integers times one common power of two: vertex i is exactly
/// coords[i] * 2^exponent. `exponent` is the largest one for which all coordinates are integers
/// (0 for an all-zero mesh). Used for fast exact sums (volumes, normals) in mpz arithmetic.
struct ScaledIntegerVertices {
  std::vector<Vec3<mpz_class>> coords;
  long exponent = 0;
};

/// Exact conversion; throws InputError if a coordinate is NaN or infinite.
ScaledIntegerVertices scaled_integer_vertices(const Mesh& mesh);

/// q * 2^e exactly, as a canonical rational.
Exact times_power_of_two(const mpz_class& q, long e);

}  // namespace certgrasp
