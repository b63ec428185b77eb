#include "certgrasp/arithmetic.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "certgrasp/errors.hpp"

namespace certgrasp {

namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// Exact value of a decimal literal [sign] digits [. digits] [e|E [sign] digits].
Exact parse_decimal(std::string_view s, std::string_view whole, const std::string& field) {
  auto fail = [&](const char* why) -> Exact { throw InputError(field, std::string(whole), why); };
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
    if (!all_digits(exponent) || exponent.size() > 6) return fail("exponent malformed or too large");
    exp10 = std::stol(std::string(exponent));
    if (eneg) exp10 = -exp10;
  }
  std::string digits = std::string(int_part) + std::string(frac_part);
  exp10 -= static_cast<long>(frac_part.size());
  if (exp10 > 100000 || exp10 < -100000) return fail("exponent too large");
  mpz_class num(digits.empty() ? std::string("0") : digits, 10);
  mpz_class pow10;
  mpz_ui_pow_ui(pow10.get_mpz_t(), 10, static_cast<unsigned long>(exp10 < 0 ? -exp10 : exp10));
  Exact q = exp10 >= 0 ? Exact(num * pow10) : Exact(num, pow10);
  q.canonicalize();
  return negative ? Exact(-q) : q;
}

}  // namespace

Exact parse_rational(std::string_view text, const std::string& field) {
  std::string_view s = text;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.empty()) throw InputError(field, std::string(text), "empty number");
  if (auto slash = s.find('/'); slash != std::string_view::npos) {
    std::string_view p = s.substr(0, slash), q = s.substr(slash + 1);
    std::string_view pd = p;
    if (!pd.empty() && (pd[0] == '-' || pd[0] == '+')) pd.remove_prefix(1);
    if (!all_digits(pd) || !all_digits(q))
      throw InputError(field, std::string(text), "a rational must be p/q with integers p and q");
    mpz_class den(std::string(q), 10);
    if (den == 0) throw InputError(field, std::string(text), "zero denominator");
    std::string pn(p);
    if (!pn.empty() && pn[0] == '+') pn.erase(0, 1);
    Exact r(mpz_class(pn, 10), den);
    r.canonicalize();
    return r;
  }
  return parse_decimal(s, text, field);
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

double round_up(const Exact& q) {
  double d = to_double(q);
  if (std::isinf(d)) return d > 0 ? d : -std::numeric_limits<double>::max();
  if (Exact(d) < q) d = std::nextafter(d, std::numeric_limits<double>::infinity());
  return d;
}

double round_down(const Exact& q) {
  double d = to_double(q);
  if (std::isinf(d)) return d < 0 ? d : std::numeric_limits<double>::max();
  if (Exact(d) > q) d = std::nextafter(d, -std::numeric_limits<double>::infinity());
  return d;
}

Exact sqrt_down(const Exact& x) {
  double d = std::sqrt(to_double(x));
  while (Exact(d) * Exact(d) > x) d = std::nextafter(d, 0.0);
  return Exact(d);
}

Exact sqrt_up(const Exact& x) {
  double d = std::sqrt(to_double(x));
  while (Exact(d) * Exact(d) < x) d = std::nextafter(d, std::numeric_limits<double>::infinity());
  return Exact(d);
}

Exact inv_sqrt_down(const Exact& x) {
  double d = 1.0 / std::sqrt(to_double(x));
  while (Exact(d) * Exact(d) * x > 1) d = std::nextafter(d, 0.0);
  return Exact(d);
}

Exact inv_sqrt_up(const Exact& x) {
  double d = 1.0 / std::sqrt(to_double(x));
  while (Exact(d) * Exact(d) * x < 1) d = std::nextafter(d, std::numeric_limits<double>::infinity());
  return Exact(d);
}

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
