#include "mesh/scaled_integer.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "certgrasp/errors.hpp"

namespace certgrasp {

ScaledIntegerVertices scaled_integer_vertices(const Mesh& mesh) {
  // Each finite nonzero double is m * 2^k with m an odd integer, |m| < 2^53.
  struct Split {
    std::int64_t m;
    long k;
  };
  std::vector<Split> split;
  split.reserve(3 * mesh.vertices.size());
  long min_k = std::numeric_limits<long>::max();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      double x = mesh.vertices[i][c];
      if (!std::isfinite(x))
        throw InputError("mesh", format_double(x),
                         "vertex " + std::to_string(i) + " has a non-finite coordinate");
      if (x == 0) {
        split.push_back({0, 0});
        continue;
      }
      int e;
      double f = std::frexp(x, &e);                                // x = f 2^e, 0.5 <= |f| < 1
      auto m = static_cast<std::int64_t>(std::ldexp(f, 53));    // exact: |m| < 2^53
      long k = static_cast<long>(e) - 53;
      int tz = __builtin_ctzll(static_cast<unsigned long long>(m < 0 ? -m : m));
      m >>= tz;  // arithmetic shift of an exact multiple of 2^tz: exact for negatives too
      k += tz;
      split.push_back({m, k});
      min_k = std::min(min_k, k);
    }
  }
  ScaledIntegerVertices out;
  out.exponent = min_k == std::numeric_limits<long>::max() ? 0 : min_k;
  out.coords.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const Split& s = split[3 * i + static_cast<std::size_t>(c)];
      mpz_class& z = out.coords[i][c];
      z = static_cast<long>(s.m);
      if (s.m != 0) mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<unsigned long>(s.k - out.exponent));
    }
  }
  return out;
}

Exact times_power_of_two(const mpz_class& q, long e) {
  Exact r(q);
  if (e > 0)
    mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<unsigned long>(e));
  else if (e < 0)
    mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<unsigned long>(-e));
  return r;
}

}  // namespace certgrasp
