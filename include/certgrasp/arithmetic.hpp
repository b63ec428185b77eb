#pragma once
/// @file
/// The closed set of arithmetic modes (docs/design.md section 5) and exact rational parsing/printing
/// (docs/design.md section 8).
///
///   Exact = mpq_class  every decision in GMP rationals; the certified path, no tolerance.
///   Float = double     the same algorithms in double; qhull-class speed, no certificate.
/// The `filtered` mode computes Exact values: each sign is first evaluated in double with a
/// proven error bound and only decided in rationals when that bound does not settle it.
///
/// Algorithms are templates over the scalar type T with explicit instantiations for both in src/.

#include <gmpxx.h>

#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>

#include "certgrasp/enum_names.hpp"

namespace certgrasp {

struct InputLimits;

using Exact = mpq_class;
using Float = double;

enum class Arithmetic { exact, filtered, floating };

/// Names "exact", "filtered" and "float" (to_string(Arithmetic)).
template <>
struct EnumNames<Arithmetic> {
  static constexpr std::string_view field = "arith";
  static constexpr std::array<EnumName<Arithmetic>, 3> names{{
      {Arithmetic::exact, "exact"}, {Arithmetic::filtered, "filtered"}, {Arithmetic::floating, "float"}}};
};
/// Parses "exact", "filtered" or "float"; throws InputError otherwise.
inline Arithmetic parse_arithmetic(std::string_view text) { return parse_enum<Arithmetic>(text); }
/// True for the modes whose answers are certified (exact and filtered: Exact values).
inline bool is_certified(Arithmetic a) { return a != Arithmetic::floating; }

template <class T>
inline constexpr bool is_exact_v = std::is_same_v<T, Exact>;

/// Parses a decimal ("0.3", "-1.5e-3", "7") or a rational "p/q" exactly: "0.3" is 3/10.
/// Throws InputError(field, text, reason) on anything else (empty, nan, inf, junk, q = 0) and
/// beyond the limit number_digits of InputLimits::from_environment()
/// (certgrasp/io/input_limits.hpp; the text in the error is cut to its first 40 bytes).
Exact parse_rational(std::string_view text, const std::string& field = "number");
/// Same, within `limits` (number_digits).
Exact parse_rational(std::string_view text, const std::string& field, const InputLimits& limits);

/// The exact rational value of a finite double. Throws InputError for NaN or infinity.
Exact exact_from_double(double x, const std::string& field = "number");

/// The double nearest to q (correctly rounded).
double to_double(const Exact& q);
inline double to_double(double x) { return x; }

/// "p/q", or "p" when q = 1 (docs/design.md section 8).
std::string to_string(const Exact& q);
/// 17 significant digits, enough to round-trip any double.
std::string format_double(double x);

/// Converts an exact value to the scalar type T (rounds to nearest for double).
template <class T>
T from_exact(const Exact& q) {
  if constexpr (is_exact_v<T>) {
    return q;
  } else {
    return static_cast<T>(to_double(q));
  }
}

/// Sign of a scalar: -1, 0 or +1.
inline int sign_of(const Exact& q) { return sgn(q); }
inline int sign_of(double x) { return (x > 0) - (x < 0); }

/// The smallest double >= q (a certified upper rounding; MPFR_RNDU).
double round_up(const Exact& q);
/// The largest double <= q (a certified lower rounding; MPFR_RNDD).
double round_down(const Exact& q);

/// Certified roundings of square roots, x > 0 (x >= 0 for the first two), as doubles (exact):
/// a double d with d^2 <= x (sqrt_down), d^2 >= x (sqrt_up), d^2 x <= 1 (inv_sqrt_down) or
/// d^2 x >= 1 (inv_sqrt_up), each within one ulp plus 2^-128 relatively of the root, so within
/// 2^-51 (MPFR, directed rounding; docs/design.md section 2.1). For values well inside the double range.
Exact sqrt_down(const Exact& x);
Exact sqrt_up(const Exact& x);
Exact inv_sqrt_down(const Exact& x);
Exact inv_sqrt_up(const Exact& x);

}  // namespace certgrasp
