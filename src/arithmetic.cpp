#include "certgrasp/arithmetic.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "certgrasp/errors.hpp"
#include "certgrasp/io/input_limits.hpp"
#include "io/input_bytes.hpp"
#include "numeric/mpfr.hpp"

namespace certgrasp {

namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// The digits of the numerator or the denominator of a number, within limits.number_digits.
void check_digits(std::size_t count, std::string_view whole, const std::string& field, const InputLimits& limits) {
  if (count > limits.number_digits)
    throw InputError(field, internal::shown(whole),
                     (count == std::numeric_limits<std::size_t>::max() ? std::string("more than 10^18")
                                                                       : std::to_string(count)) +
                         " digits, more than " + internal::limit_text("number_digits", limits.number_digits));
}

// Exact value of a decimal literal [sign] digits [. digits] [e|E [sign] digits].
Exact parse_decimal(std::string_view s, std::string_view whole, const std::string& field, const InputLimits& limits) {
  auto fail = [&](const char* why) -> Exact { throw InputError(field, internal::shown(whole), why); };
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  std::string_view mantissa = s, exponent;
  if (auto e = s.find_first_of("eE"); e != std::string_view::npos) {
    mantissa = s.substr(0, e);
    exponent = s.substr(e + 1);
    if (exponent.empty()) return fail("exponent has no digits");
  }
  std::string_view int_part = mantissa, frac_part;
  if (auto dot = mantissa.find('.'); dot != std::string_view::npos) {
    int_part = mantissa.substr(0, dot);
    frac_part = mantissa.substr(dot + 1);
  }
  if (int_part.empty() && frac_part.empty()) return fail("not a number");
  if ((!int_part.empty() && !all_digits(int_part)) || (!frac_part.empty() && !all_digits(frac_part)))
    return fail("not a decimal number or rational p/q");
  long exp10 = 0;
  if (!exponent.empty()) {
    bool eneg = false;
    if (exponent[0] == '+' || exponent[0] == '-') {
      eneg = exponent[0] == '-';
      exponent.remove_prefix(1);
    }
    if (!all_digits(exponent)) return fail("exponent malformed");
    while (exponent.size() > 1 && exponent[0] == '0') exponent.remove_prefix(1);
    if (exponent.size() > 18) check_digits(std::numeric_limits<std::size_t>::max(), whole, field, limits);
    exp10 = std::stol(std::string(exponent));
    if (eneg) exp10 = -exp10;
  }
  std::string digits = std::string(int_part) + std::string(frac_part);
  exp10 -= static_cast<long>(frac_part.size());
  // The digits of the numerator and of the denominator of digits * 10^exp10 (before reduction).
  const std::size_t shift = static_cast<std::size_t>(exp10 < 0 ? -exp10 : exp10);
  check_digits(exp10 >= 0 ? digits.size() + shift : std::max(digits.size(), shift + 1), whole, field, limits);
  mpz_class num(digits.empty() ? std::string("0") : digits, 10);
  mpz_class pow10;
  mpz_ui_pow_ui(pow10.get_mpz_t(), 10, static_cast<unsigned long>(exp10 < 0 ? -exp10 : exp10));
  Exact q = exp10 >= 0 ? Exact(num * pow10) : Exact(num, pow10);
  q.canonicalize();
  return negative ? Exact(-q) : q;
}

}  // namespace

Exact parse_rational(std::string_view text, const std::string& field) {
  return parse_rational(text, field, InputLimits::from_environment());
}

Exact parse_rational(std::string_view text, const std::string& field, const InputLimits& limits) {
  std::string_view s = text;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.empty()) throw InputError(field, internal::shown(text), "empty number");
  if (auto slash = s.find('/'); slash != std::string_view::npos) {
    std::string_view p = s.substr(0, slash), q = s.substr(slash + 1);
    std::string_view pd = p;
    if (!pd.empty() && (pd[0] == '-' || pd[0] == '+')) pd.remove_prefix(1);
    if (!all_digits(pd) || !all_digits(q))
      throw InputError(field, internal::shown(text), "a rational must be p/q with integers p and q");
    check_digits(std::max(pd.size(), q.size()), text, field, limits);
    mpz_class den(std::string(q), 10);
    if (den == 0) throw InputError(field, internal::shown(text), "zero denominator");
    std::string pn(p);
    if (!pn.empty() && pn[0] == '+') pn.erase(0, 1);
    Exact r(mpz_class(pn, 10), den);
    r.canonicalize();
    return r;
  }
  return parse_decimal(s, text, field, limits);
}

Exact exact_from_double(double x, const std::string& field) {
  if (!std::isfinite(x)) throw InputError(field, format_double(x), "not a finite number");
  return Exact(x);  // mpq_set_d is exact for finite doubles
}

double to_double(const Exact& q) {
  // mpq_get_d truncates towards zero; pick the nearest of the two candidates, ties to even.
  // Beyond the largest double the result overflows to infinity, as strtod does.
  if (sgn(q) == 0) return 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  const double max = std::numeric_limits<double>::max();
  double d = q.get_d();
  if (std::isinf(d)) return d;
  if (std::fabs(d) == max) {
    // Halfway between DBL_MAX and 2^1024 rounds to infinity.
    const Exact limit = Exact(max) + Exact(std::ldexp(1.0, 970));
    if (abs(q) >= limit) return sgn(q) > 0 ? inf : -inf;
    return d;
  }
  if (Exact(d) == q) return d;
  double away = std::nextafter(d, sgn(q) > 0 ? inf : -inf);
  double result;
  if (std::isinf(away)) {
    result = d;
  } else {
    Exact e1 = abs(q - Exact(d)), e2 = abs(Exact(away) - q);
    if (e1 < e2) {
      result = d;
    } else if (e2 < e1) {
      result = away;
    } else {
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      result = (bits & 1u) ? away : d;
    }
  }
  return result == 0 ? std::copysign(0.0, sgn(q)) : result;
}

// The certified roundings are MPFR operations in the safe direction (numeric/mpfr.hpp). A
// rational enters MPFR through mpfr_set_q, itself rounded: for a root the argument is first
// rounded (to kArgumentBits) in the direction that keeps the bound, then the root is rounded to
// 53 bits in the same sense, so the double is on the proven side and within 2^-52 (one ulp) plus
// 2^-128 of the root. MPFR_DECL_INIT keeps the numbers on the stack (no allocation).
// Measured against the earlier hand-written versions (a double estimate, then ulp steps checked by
// squaring in rationals), one run side by side on 20000 rationals with ~60-digit numerators in
// [1, 2) (ns per call, old -> new): round_down 909 -> 150, round_up 929 -> 202, sqrt_down
// 1329 -> 393, sqrt_up 1469 -> 394, inv_sqrt_down 2650 -> 653, inv_sqrt_up 3131 -> 663; whole
// `certgrasp quality` / `icr` runs on fandisk are unchanged within noise (1.32 s / 0.34 s). So
// nothing stays hand-written here. The MPFR bound is also tighter: the old loop could stop one
// ulp short of the nearest double on the safe side, MPFR does not (up to the 2^-128 argument
// rounding), so certified rationals built from these roots (Q^2 of meshes with oblique normals)
// differ in their last bits from those of earlier versions.
namespace {

constexpr mpfr_prec_t kArgumentBits = 128;

double to_double_rounded(const Exact& q, mpfr_rnd_t dir) {
  MPFR_DECL_INIT(r, 53);
  mpfr_set_q(r, q.get_mpq_t(), dir);
  return mpfr_get_d(r, dir);
}

/// sqrt(x) (or 1/sqrt(x) when inverse) rounded to a double in direction dir.
Exact root_rounded(const Exact& x, bool inverse, mpfr_rnd_t dir) {
  // The argument is rounded so that the root of the rounded argument is on the safe side:
  // sqrt increases with x, 1/sqrt decreases.
  const mpfr_rnd_t arg_dir = (dir == MPFR_RNDD) != inverse ? MPFR_RNDD : MPFR_RNDU;
  MPFR_DECL_INIT(a, kArgumentBits);
  MPFR_DECL_INIT(r, 53);
  mpfr_set_q(a, x.get_mpq_t(), arg_dir);
  if (inverse) {
    mpfr_rec_sqrt(r, a, dir);
  } else {
    mpfr_sqrt(r, a, dir);
  }
  return Exact(mpfr_get_d(r, MPFR_RNDN));  // 53 bits: exact as a double
}

}  // namespace

double round_up(const Exact& q) {
  const double d = to_double_rounded(q, MPFR_RNDU);
  return std::isinf(d) && d < 0 ? -std::numeric_limits<double>::max() : d;
}

double round_down(const Exact& q) {
  const double d = to_double_rounded(q, MPFR_RNDD);
  return std::isinf(d) && d > 0 ? std::numeric_limits<double>::max() : d;
}

Exact sqrt_down(const Exact& x) { return root_rounded(x, false, MPFR_RNDD); }
Exact sqrt_up(const Exact& x) { return root_rounded(x, false, MPFR_RNDU); }
Exact inv_sqrt_down(const Exact& x) { return root_rounded(x, true, MPFR_RNDD); }
Exact inv_sqrt_up(const Exact& x) { return root_rounded(x, true, MPFR_RNDU); }

std::string to_string(const Exact& q) {
  Exact c = q;
  c.canonicalize();
  if (c.get_den() == 1) return c.get_num().get_str();
  return c.get_num().get_str() + "/" + c.get_den().get_str();
}

std::string format_double(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace certgrasp
