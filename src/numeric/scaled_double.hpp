#pragma once
// Integers (and rationals) to double under a common power-of-two scale: the one idiom of the
// semi-static filters (docs/design.md section 5, P5.2, P5.4, P5.5, P5.6).
//
// A facet normal a of integers can have thousands of bits, far outside the double range, but a
// sign or a ratio is unchanged when every term is scaled by the same 2^-bits. With bits the bit
// length of the largest |a_i|, the largest scaled entry lies in [1/2, 1). Each entry is
// converted by mpz_get_d_2exp (the 53 leading bits, truncated, and the exponent apart, so no
// intermediate overflows at any bit length) and placed with ldexp.
//
// Range policy (the same for every filter): a scaled quantity of degree k in the scale (k = 1
// for entries and offsets, k = 2 for squared quantities such as Q_r^2 |a|^2) is used only with
// magnitude in [2^-400 k, 2^400 k]. Inside, the double is the truncation of the scaled value:
// relative error below kScaledRelative = 2^-52 = 2u, and squares and products of a few such
// values stay in the normal range, far from overflow. Outside:
//   - a normal entry below 2^-400 (relative to the largest) is flushed to 0: absolute error at
//     most kScaledFlush = 2^-400, which every filter adds to its error bound (times the sum of
//     the magnitudes it is multiplied with);
//   - any other scaled quantity (an offset, a threshold) outside the range makes the filter
//     refuse: it is decided exactly.
// So large bit lengths never disable a filter by themselves; only extreme ratios between the
// quantities of one test do, and those go exact.

#include <gmpxx.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/errors.hpp"

namespace certgrasp::internal {

/// Relative error of a scaled double inside the range (truncation to 53 bits).
inline constexpr double kScaledRelative = 0x1p-52;
/// Absolute error of a flushed normal entry.
inline constexpr double kScaledFlush = 0x1p-400;
/// Exponent range of a degree-1 scaled quantity.
inline constexpr long kScaledRange = 400;

inline mpz_srcptr integer_of(const mpz_class& v) { return v.get_mpz_t(); }
inline mpz_srcptr integer_of(const Exact& q) {
  CERTGRASP_ASSERT(q.get_den() == 1, "scaled doubles take integers");
  return q.get_num_mpz_t();
}

/// v 2^-shift truncated to double when its magnitude is in [2^-400 degree, 2^400 degree]; 0 for
/// v = 0; nothing outside the range.
inline std::optional<double> scaled_double(mpz_srcptr v, long shift, int degree = 1) {
  if (mpz_sgn(v) == 0) return 0.0;
  long e = 0;
  const double m = mpz_get_d_2exp(&e, v);  // v = m 2^e, 1/2 <= |m| < 1, truncated
  const long x = e - shift;                // |v 2^-shift| in [2^(x-1), 2^x)
  if (x - 1 < -kScaledRange * degree || x > kScaledRange * degree) return std::nullopt;
  return std::ldexp(m, static_cast<int>(x));
}

/// q 2^-shift for a rational q, truncated, under the same range rule.
inline std::optional<double> scaled_double(const Exact& q, long shift, int degree = 1) {
  if (sgn(q) == 0) return 0.0;
  const long x = static_cast<long>(mpz_sizeinbase(q.get_num_mpz_t(), 2)) -
                 static_cast<long>(mpz_sizeinbase(q.get_den_mpz_t(), 2)) - shift;  // |q 2^-shift| in (2^(x-1), 2^(x+1))
  if (x - 1 < -kScaledRange * degree || x + 1 > kScaledRange * degree) return std::nullopt;
  Exact s = q;
  if (shift > 0) mpq_div_2exp(s.get_mpq_t(), s.get_mpq_t(), static_cast<unsigned long>(shift));
  if (shift < 0) mpq_mul_2exp(s.get_mpq_t(), s.get_mpq_t(), static_cast<unsigned long>(-shift));
  return s.get_d();  // truncated (mpq_get_d), in the normal range
}

/// A vector of integers scaled by 2^-bits, bits the bit length of its largest entry.
/// value[i] is within kScaledRelative |a_i 2^-bits| + kScaledFlush of a_i 2^-bits.
template <std::size_t N>
struct ScaledVector {
  long bits = 0;
  std::array<double, N> value{};

  template <class Int>
  explicit ScaledVector(const std::array<Int, N>& a) {
    for (const auto& x : a) bits = std::max<long>(bits, static_cast<long>(mpz_sizeinbase(integer_of(x), 2)));
    for (std::size_t i = 0; i < N; ++i) value[i] = scaled_double(integer_of(a[i]), bits).value_or(0.0);
  }
};

/// Relative slack that covers the error of approximate_quality_squared in both directions: far
/// above (1 + 32 u)^2.
inline constexpr double kQualitySquaredSlack = 1 + 0x1p-40;

/// b^2 / |a|^2 for an integer hyperplane a.x = b, in double, within 32 u relatively (a and b
/// scaled by the bit length of a: truncations, squares, a 6-term sum and one division; normal
/// entries flushed below 2^-400 change |a|^2 >= 1/4 by less than 2^-796 relatively), or NaN when b
/// is outside the scaled range (then it is decided exactly).
template <class Int>
double approximate_quality_squared(const std::array<Int, 6>& normal, const Int& offset) {
  const ScaledVector<6> a(normal);
  const std::optional<double> b = scaled_double(integer_of(offset), a.bits);
  if (!b) return std::nan("");
  double n2 = 0;
  for (double x : a.value) n2 += x * x;
  return *b * *b / n2;
}

}  // namespace certgrasp::internal
