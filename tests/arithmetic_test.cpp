// Tests of include/certgrasp/arithmetic.hpp: exact parsing of decimals and rationals, printing,
// correctly rounded conversion to double (checked against glibc's correctly rounded strtod fed
// with a long decimal expansion computed independently in GMP integers), the certified
// roundings round_up / round_down, exact_from_double and format_double round trips.

#include "certgrasp/arithmetic.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "certgrasp/errors.hpp"

namespace certgrasp {
namespace {

/// p/q in canonical form.
Exact rat(const mpz_class& p, const mpz_class& q) {
  Exact r{p, q};
  r.canonicalize();
  return r;
}

mpz_class pow_z(unsigned long base, unsigned long e) {
  mpz_class r;
  mpz_ui_pow_ui(r.get_mpz_t(), base, e);
  return r;
}

/// 2^e as an exact rational, e of any sign.
Exact pow2(long e) {
  Exact r = 1;
  if (e > 0) mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<unsigned long>(e));
  if (e < 0) mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<unsigned long>(-e));
  return r;
}

/// The exact value of a finite double, built from its bits with integer arithmetic only
/// (independent of mpq_set_d and of the library).
Exact exact_from_bits(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const bool neg = bits >> 63;
  const long biased = static_cast<long>((bits >> 52) & 0x7ff);
  std::uint64_t frac = bits & ((std::uint64_t{1} << 52) - 1);
  mpz_class mant;
  long e;
  if (biased == 0) {
    mant = mpz_class(static_cast<unsigned long>(frac));
    e = -1074;
  } else {
    mant = mpz_class(static_cast<unsigned long>(frac | (std::uint64_t{1} << 52)));
    e = biased - 1075;
  }
  Exact r = Exact(mant) * pow2(e);
  return neg ? Exact(-r) : r;
}

/// A decimal string for q that strtod rounds exactly as q itself must be rounded: the fixed-point
/// expansion with `digits` digits after the point, followed by a sticky '1' when the expansion
/// is inexact. Sound when no rounding boundary (a dyadic midpoint between doubles, denominator at
/// most 2^1075) lies strictly between the truncation and q: for q with denominator below 2^1200
/// a midpoint m != q has |q - m| >= 2^-(1200 + 1075) > 10^-700, far above the truncation error
/// 10^-digits; a q that is itself a midpoint has a finite expansion and is printed exactly.
std::string long_decimal(const Exact& q, unsigned long digits = 1200) {
  const bool neg = sgn(q) < 0;
  const Exact a = abs(q);
  const mpz_class scale = pow_z(10, digits);
  const mpz_class scaled_num = a.get_num() * scale;
  mpz_class t, rem;
  mpz_fdiv_qr(t.get_mpz_t(), rem.get_mpz_t(), scaled_num.get_mpz_t(), a.get_den_mpz_t());
  std::string s = t.get_str();
  if (s.size() <= digits) s = std::string(digits + 1 - s.size(), '0') + s;
  std::string out = (neg ? "-" : "") + s.substr(0, s.size() - digits) + "." + s.substr(s.size() - digits);
  if (rem != 0) out += "1";
  return out;
}

double strtod_of(const std::string& s) {
  errno = 0;
  return std::strtod(s.c_str(), nullptr);
}

bool same_double(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// ------------------------------------------------------------------ parse_rational

TEST(ArithmeticParse, DecimalsAreExact) {
  EXPECT_EQ(parse_rational("0.3"), rat(3, 10));
  EXPECT_NE(parse_rational("0.3"), Exact(0.3));  // not the double 0.3
  EXPECT_EQ(parse_rational("-2.5e-3"), rat(-1, 400));
  EXPECT_EQ(parse_rational("+7"), Exact(7));
  EXPECT_EQ(parse_rational("7"), Exact(7));
  EXPECT_EQ(parse_rational("-0"), Exact(0));
  EXPECT_EQ(parse_rational(".5"), rat(1, 2));
  EXPECT_EQ(parse_rational("5."), Exact(5));
  EXPECT_EQ(parse_rational("1E3"), Exact(1000));
  EXPECT_EQ(parse_rational("1e+3"), Exact(1000));
  EXPECT_EQ(parse_rational("12.50e-1"), rat(5, 4));
  EXPECT_EQ(parse_rational("0.000001"), rat(1, 1000000));
  EXPECT_EQ(parse_rational("  0.25\t"), rat(1, 4));  // surrounding white space is tolerated
}

TEST(ArithmeticParse, HugeAndTinyExponentsAreExact) {
  EXPECT_EQ(parse_rational("1e400"), Exact(pow_z(10, 400)));
  EXPECT_EQ(parse_rational("-3e-400"), rat(-3, pow_z(10, 400)));
  // 0.1 with 60 digits after the point, exactly.
  const std::string s = "0." + std::string(59, '0') + "1";
  EXPECT_EQ(parse_rational(s), rat(1, pow_z(10, 60)));
}

TEST(ArithmeticParse, Rationals) {
  EXPECT_EQ(parse_rational("1/3"), rat(1, 3));
  EXPECT_EQ(parse_rational("-2/4"), rat(-1, 2));
  EXPECT_EQ(parse_rational("+6/3"), Exact(2));
  EXPECT_EQ(parse_rational("0/5"), Exact(0));
  const Exact big = parse_rational("123456789012345678901234567890/7");
  EXPECT_EQ(big, rat(mpz_class("123456789012345678901234567890"), 7));
  // The result is canonical: numerator and denominator coprime.
  const Exact r = parse_rational("10/4");
  EXPECT_EQ(r.get_num(), 5);
  EXPECT_EQ(r.get_den(), 2);
}

TEST(ArithmeticParse, RejectsMalformedInput) {
  for (const char* bad : {"", " ", "nan", "NaN", "inf", "-inf", "infinity", "1/0", "-3/0", "abc",
                          "1.2.3", "1e", "1e+", "--1", "+-1", "1/", "/2", "1/2/3", "1/2.5",
                          "0x10", "1,5", ".", "e5", "1 2", "1e2.5", "5%"}) {
    EXPECT_THROW(parse_rational(bad), InputError) << "'" << bad << "'";
  }
}

TEST(ArithmeticParse, ErrorNamesFieldAndValue) {
  try {
    parse_rational("zz", "mu");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mu");
    EXPECT_EQ(e.value(), "zz");
    EXPECT_NE(std::string(e.what()).find("mu"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("zz"), std::string::npos);
  }
}

TEST(ArithmeticParse, ArithmeticNames) {
  EXPECT_EQ(parse_arithmetic("exact"), Arithmetic::exact);
  EXPECT_EQ(parse_arithmetic("float"), Arithmetic::floating);
  EXPECT_EQ(to_string(Arithmetic::exact), "exact");
  EXPECT_EQ(to_string(Arithmetic::floating), "float");
  EXPECT_THROW(parse_arithmetic("double"), InputError);
  EXPECT_THROW(parse_arithmetic(""), InputError);
}

// ------------------------------------------------------------------ to_string

TEST(ArithmeticPrint, IntegersHaveNoDenominator) {
  EXPECT_EQ(to_string(Exact(0)), "0");
  EXPECT_EQ(to_string(Exact(5)), "5");
  EXPECT_EQ(to_string(Exact(-5)), "-5");
  EXPECT_EQ(to_string(Exact(pow_z(10, 30))), "1" + std::string(30, '0'));
  // A non-canonical 4/2 still prints as "2".
  Exact raw{mpz_class(4), mpz_class(2)};
  EXPECT_EQ(to_string(raw), "2");
}

TEST(ArithmeticPrint, FractionsAndNegatives) {
  EXPECT_EQ(to_string(rat(1, 3)), "1/3");
  EXPECT_EQ(to_string(rat(-3, 2)), "-3/2");
  Exact raw{mpz_class(-6), mpz_class(4)};
  EXPECT_EQ(to_string(raw), "-3/2");
  EXPECT_EQ(to_string(parse_rational("0.3")), "3/10");
}

TEST(ArithmeticPrint, ToStringParsesBack) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 500; ++i) {
    mpz_class p(static_cast<long>(rng() % 2000001) - 1000000);
    mpz_class q(static_cast<long>(rng() % 100000) + 1);
    p *= pow_z(3, rng() % 40);
    const Exact x = rat(p, q);
    EXPECT_EQ(parse_rational(to_string(x)), x) << to_string(x);
  }
}

// ------------------------------------------------------------------ to_double

TEST(ArithmeticToDouble, RandomRationalsMatchStrtod) {
  std::mt19937_64 rng(12345);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    // numerator and denominator below 2^62, a power of two spanning normal and subnormal range
    mpz_class p(static_cast<unsigned long>(rng() >> 2));
    mpz_class q(static_cast<unsigned long>((rng() >> (2 + rng() % 60)) | 1));
    if (rng() % 2) p = -p;
    const long e = static_cast<long>(rng() % 2100) - 1100;  // 2^e in [2^-1100, 2^999]
    const Exact x = rat(p, q) * pow2(e);
    const double expected = strtod_of(long_decimal(x));
    if (!std::isfinite(expected)) continue;
    ++checked;
    const double got = to_double(x);
    // +0 and -0 are compared as equal here (see NegativeUnderflowGivesMinusZero).
    ASSERT_TRUE(expected == 0 ? got == 0 : same_double(got, expected))
        << to_string(x) << ": got " << format_double(got) << ", strtod " << format_double(expected);
  }
  EXPECT_GT(checked, 2500);
}

TEST(ArithmeticToDouble, ShortDecimalsMatchStrtod) {
  // The decimal text itself is the exact value: strtod and to_double(parse_rational) must agree.
  std::mt19937_64 rng(777);
  for (int i = 0; i < 2000; ++i) {
    std::string s = std::to_string(rng() % 100000000) + "." + std::to_string(rng() % 1000000000) +
                    "e" + std::to_string(static_cast<int>(rng() % 640) - 330);
    if (rng() % 2) s = "-" + s;
    const double expected = strtod_of(s);
    ASSERT_TRUE(same_double(to_double(parse_rational(s)), expected)) << s;
  }
}

TEST(ArithmeticToDouble, TiesGoToEven) {
  const Exact one = 1;
  // 1 + 2^-53 is halfway between 1 and 1 + 2^-52: even is 1.
  EXPECT_TRUE(same_double(to_double(one + pow2(-53)), 1.0));
  // 1 + 3 2^-53 is halfway between 1 + 2^-52 and 1 + 2^-51: even is 1 + 2^-51.
  EXPECT_TRUE(same_double(to_double(one + 3 * pow2(-53)), 1.0 + std::ldexp(1.0, -51)));
  EXPECT_TRUE(same_double(to_double(-(one + pow2(-53))), -1.0));
  EXPECT_TRUE(same_double(to_double(-(one + 3 * pow2(-53))), -(1.0 + std::ldexp(1.0, -51))));
  // Just above / below a tie.
  EXPECT_TRUE(same_double(to_double(one + pow2(-53) + pow2(-200)), 1.0 + std::ldexp(1.0, -52)));
  EXPECT_TRUE(same_double(to_double(one + 3 * pow2(-53) - pow2(-200)), 1.0 + std::ldexp(1.0, -52)));
  // Subnormal ties: 2^-1075 (half the smallest subnormal) goes to 0, 3 2^-1075 to 2^-1073.
  EXPECT_TRUE(same_double(to_double(pow2(-1075)), 0.0));
  EXPECT_TRUE(same_double(to_double(3 * pow2(-1075)), std::ldexp(1.0, -1073)));
  EXPECT_TRUE(same_double(to_double(pow2(-1075) + pow2(-1200)), std::ldexp(1.0, -1074)));
  EXPECT_EQ(to_double(-pow2(-1075)), 0.0);
  // The same ties through strtod, as a cross-check of the reference itself.
  EXPECT_TRUE(same_double(strtod_of(long_decimal(one + pow2(-53))), 1.0));
}

TEST(ArithmeticToDouble, ExactValuesAndSimpleFractions) {
  EXPECT_EQ(to_double(Exact(0)), 0.0);
  EXPECT_EQ(to_double(rat(1, 3)), 1.0 / 3.0);  // IEEE division is correctly rounded
  EXPECT_EQ(to_double(rat(-2, 3)), -2.0 / 3.0);
  EXPECT_EQ(to_double(rat(1, 10)), 0.1);
  EXPECT_EQ(to_double(parse_rational("0.3")), 0.3);
  EXPECT_EQ(to_double(Exact(std::numeric_limits<double>::max())), std::numeric_limits<double>::max());
  EXPECT_EQ(to_double(Exact(std::numeric_limits<double>::denorm_min())),
            std::numeric_limits<double>::denorm_min());
}

TEST(ArithmeticToDouble, LargeButFinite) {
  const double dmax = std::numeric_limits<double>::max();
  // DBL_MAX + a quarter ulp (ulp = 2^971) rounds down to DBL_MAX.
  EXPECT_EQ(to_double(Exact(dmax) + pow2(969)), dmax);
  EXPECT_EQ(to_double(-(Exact(dmax) + pow2(969))), -dmax);
}

// IEEE 754 round-to-nearest (and glibc strtod) send every value >= DBL_MAX + ulp/2 = 2^1024 -
// 2^970 to infinity; so must to_double (regression: it used to return DBL_MAX there).
TEST(ArithmeticToDouble, OverflowRoundsToInfinityLikeStrtod) {
  const double dmax = std::numeric_limits<double>::max();
  const Exact just_over = Exact(dmax) + pow2(970) + pow2(900);  // above the half-way point
  EXPECT_TRUE(std::isinf(strtod_of(long_decimal(just_over, 10))));
  EXPECT_TRUE(std::isinf(to_double(just_over))) << format_double(to_double(just_over));
  EXPECT_TRUE(std::isinf(to_double(Exact(pow_z(10, 400)))));
}

// IEEE 754 (and strtod) round a negative value too small for a subnormal to -0 (regression:
// to_double used to give +0).
TEST(ArithmeticToDouble, NegativeUnderflowGivesMinusZero) {
  EXPECT_TRUE(std::signbit(strtod_of(long_decimal(-pow2(-1100)))));
  EXPECT_TRUE(std::signbit(to_double(-pow2(-1100))));
}

// ------------------------------------------------------------------ round_up / round_down

TEST(ArithmeticRounding, BracketTheValue) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 3000; ++i) {
    mpz_class p(static_cast<unsigned long>(rng() >> 1));
    mpz_class q(static_cast<unsigned long>((rng() >> (1 + rng() % 60)) | 1));
    if (rng() % 2) p = -p;
    const Exact x = rat(p, q) * pow2(static_cast<long>(rng() % 2000) - 1100);  // |x| < 2^963
    const double up = round_up(x), down = round_down(x);
    ASSERT_TRUE(std::isfinite(up) && std::isfinite(down)) << to_string(x);
    const Exact eu = exact_from_bits(up), ed = exact_from_bits(down);
    ASSERT_GE(eu, x) << to_string(x);
    ASSERT_LE(ed, x) << to_string(x);
    // Tight: no double strictly between.
    if (eu == x) {
      ASSERT_EQ(up, down);
    } else {
      ASSERT_EQ(std::nextafter(down, HUGE_VAL), up) << to_string(x);
    }
    // One of them is the nearest.
    const double n = to_double(x);
    ASSERT_TRUE(n == up || n == down);
  }
}

TEST(ArithmeticRounding, ExactDoublesAreFixedPoints) {
  for (double d : {0.0, 1.0, -1.0, 0.1, -0.3, 1e300, -1e-300, std::ldexp(1.0, -1074),
                   std::numeric_limits<double>::max()}) {
    EXPECT_EQ(round_up(Exact(d)), d);
    EXPECT_EQ(round_down(Exact(d)), d);
  }
}

TEST(ArithmeticRounding, OneThirdAndTenth) {
  const Exact third = rat(1, 3), tenth = rat(1, 10);
  EXPECT_GT(exact_from_bits(round_up(third)), third);
  EXPECT_LT(exact_from_bits(round_down(third)), third);
  EXPECT_EQ(std::nextafter(round_down(tenth), 1.0), round_up(tenth));
  EXPECT_EQ(round_up(-third), -round_down(third));
}

// round_up / round_down of a value beyond the double range (regression: Exact(inf) used to
// raise SIGFPE inside GMP). Expected: round_down(10^400) = DBL_MAX, round_up(10^400) = +inf.
TEST(ArithmeticRounding, Overflow) {
  const Exact huge = Exact(pow_z(10, 400));
  EXPECT_EQ(round_down(huge), std::numeric_limits<double>::max());
  EXPECT_TRUE(std::isinf(round_up(huge)) && round_up(huge) > 0);
  EXPECT_EQ(round_up(-huge), -std::numeric_limits<double>::max());
}

// ------------------------------------------------------------------ exact_from_double

TEST(ArithmeticExactFromDouble, RoundTripsAndIsExact) {
  std::mt19937_64 rng(4242);
  for (int i = 0; i < 5000; ++i) {
    std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const Exact e = exact_from_double(x);
    ASSERT_EQ(e, exact_from_bits(x)) << format_double(x);
    ASSERT_TRUE(x == 0 ? to_double(e) == 0 : same_double(to_double(e), x)) << format_double(x);
  }
  EXPECT_EQ(exact_from_double(0.1), rat(mpz_class("3602879701896397"), pow_z(2, 55)));
}

TEST(ArithmeticExactFromDouble, RejectsNonFinite) {
  EXPECT_THROW(exact_from_double(std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(exact_from_double(std::numeric_limits<double>::infinity()), InputError);
  EXPECT_THROW(exact_from_double(-std::numeric_limits<double>::infinity()), InputError);
}

// ------------------------------------------------------------------ format_double

TEST(ArithmeticFormatDouble, RoundTripsThroughStrtod) {
  std::mt19937_64 rng(31337);
  std::vector<double> values = {0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 1e308, 5e-324, -2.2250738585072014e-308,
                                std::numeric_limits<double>::max(), 123456789012345678.0};
  for (int i = 0; i < 5000; ++i) {
    std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) values.push_back(x);
  }
  for (double x : values) {
    const std::string s = format_double(x);
    ASSERT_TRUE(same_double(strtod_of(s), x)) << s;
    // 17 significant digits at most
    int digits = 0;  // significant digits: leading zeros do not count
    bool leading = true;
    for (char c : s) {
      if (c == 'e' || c == 'E') break;
      if (c >= '1' && c <= '9') leading = false;
      if (c >= '0' && c <= '9' && !leading) ++digits;
    }
    ASSERT_LE(digits, 17) << s;
  }
}

TEST(ArithmeticFormatDouble, NonFinite) {
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_double(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(ArithmeticFromExact, ConvertsPerScalar) {
  const Exact x = rat(2, 3);
  EXPECT_EQ(from_exact<Exact>(x), x);
  EXPECT_EQ(from_exact<double>(x), 2.0 / 3.0);
  EXPECT_EQ(sign_of(Exact(-3)), -1);
  EXPECT_EQ(sign_of(Exact(0)), 0);
  EXPECT_EQ(sign_of(0.5), 1);
  EXPECT_EQ(sign_of(-0.0), 0);
}

// ---------------------------------------------------------------- directed square roots
// Each certified root is on its proven side and within 2^-51 of the root (the enclosure lemma
// of docs/design.md section 5, P5.6), checked by squaring in rationals on random rationals of
// many sizes, including |N|^2-like values in [1, 3] and ratios of large integers.
TEST(ArithmeticRounding, DirectedRootsBoundAndTight) {
  std::mt19937_64 rng(2024);
  const Exact lo(1 - 0x1p-51), hi(1 + 0x1p-51);
  for (int i = 0; i < 400; ++i) {
    mpz_class a(std::to_string(rng() % 1000000007 + 1) + std::to_string(rng())), b(std::to_string(rng() % 99991 + 1));
    Exact x(a, b);
    x.canonicalize();
    if (i % 4 == 1) x = 1 + Exact(1, static_cast<long>(rng() % 1000 + 2));  // near 1
    if (i % 4 == 2) x = 1 / x;
    const Exact sd = sqrt_down(x), su = sqrt_up(x), id = inv_sqrt_down(x), iu = inv_sqrt_up(x);
    EXPECT_LE(sd * sd, x);
    EXPECT_GT(sd * sd, lo * lo * x);  // sd > sqrt(x) (1 - 2^-51)
    EXPECT_GE(su * su, x);
    EXPECT_LT(su * su, hi * hi * x);
    EXPECT_LE(id * id * x, 1);
    EXPECT_GT(id * id * x, lo * lo);
    EXPECT_GE(iu * iu * x, 1);
    EXPECT_LT(iu * iu * x, hi * hi);
    // Each is a double.
    for (const Exact& d : {sd, su, id, iu}) EXPECT_EQ(Exact(d.get_d()), d);
  }
  EXPECT_EQ(sqrt_down(Exact(4)), 2);
  EXPECT_EQ(sqrt_up(Exact(4)), 2);
  EXPECT_EQ(inv_sqrt_down(Exact(1, 4)), 2);
  EXPECT_EQ(sqrt_down(Exact(0)), 0);
}

}  // namespace
}  // namespace certgrasp
