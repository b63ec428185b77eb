// The common scaling of the semi-static filters (src/numeric/scaled_double.hpp), checked in
// rationals: every converted entry within its stated error of the exact scaled value, at bit
// lengths far beyond the double range.
#include <gtest/gtest.h>

#include <array>

#include "numeric/scaled_double.hpp"

namespace certgrasp::internal {
namespace {

Exact times_power_of_two(const mpz_class& v, long e) {
  Exact q(v);
  if (e > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<unsigned long>(e));
  if (e < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<unsigned long>(-e));
  return q;
}

mpz_class power_of_two(unsigned long e) {
  mpz_class r;
  mpz_ui_pow_ui(r.get_mpz_t(), 2, e);
  return r;
}

TEST(ScaledDouble, EntriesWithinTheirBoundAtAnyBitLength) {
  for (unsigned long big : {10ul, 899ul, 900ul, 3000ul, 20000ul}) {
    const mpz_class top = power_of_two(big) * 3 + 1;  // bit length big + 2
    const std::array<mpz_class, 6> a{top, -(top / 7), mpz_class(1), mpz_class(0), -(top / 3) + 1, power_of_two(big / 2)};
    const ScaledVector<6> s(a);
    EXPECT_EQ(s.bits, static_cast<long>(big) + 2);
    EXPECT_GE(std::abs(s.value[0]), 0.5);
    EXPECT_LT(std::abs(s.value[0]), 1.0);
    for (int i = 0; i < 6; ++i) {
      const Exact exact = times_power_of_two(a[i], -s.bits);
      const Exact bound = Exact(kScaledRelative) * abs(exact) + Exact(kScaledFlush);
      EXPECT_LE(abs(Exact(s.value[i]) - exact), bound) << "bits " << big << " entry " << i;
      if (abs(exact) >= Exact(kScaledFlush)) {
        EXPECT_LE(abs(Exact(s.value[i]) - exact), Exact(kScaledRelative) * abs(exact));
        EXPECT_EQ(sgn(Exact(s.value[i])), sgn(exact));
      }
    }
  }
}

TEST(ScaledDouble, OutsideTheRangeIsRefusedNotRounded) {
  const mpz_class v = power_of_two(5000) + 1;
  // 2^5000 scaled by 2^-4700 is 2^300: inside the degree-1 range; by 2^-4500, 2^500: outside.
  ASSERT_TRUE(scaled_double(v.get_mpz_t(), 4700).has_value());
  EXPECT_LE(abs(Exact(*scaled_double(v.get_mpz_t(), 4700)) - times_power_of_two(v, -4700)),
            Exact(kScaledRelative) * times_power_of_two(v, -4700));
  EXPECT_FALSE(scaled_double(v.get_mpz_t(), 4500).has_value());
  EXPECT_FALSE(scaled_double(v.get_mpz_t(), 5500).has_value());
  // Degree 2 doubles the range: 2^500 is a usable squared quantity.
  EXPECT_TRUE(scaled_double(v.get_mpz_t(), 4500, 2).has_value());
  const Exact q = Exact(v, mpz_class(3));
  ASSERT_TRUE(scaled_double(q, 4800).has_value());
  const Exact exact = q / times_power_of_two(mpz_class(1), 4800);
  EXPECT_LE(abs(Exact(*scaled_double(q, 4800)) - exact), Exact(kScaledRelative) * exact);
  EXPECT_FALSE(scaled_double(q, 3000).has_value());
  EXPECT_EQ(*scaled_double(Exact(0), 123456), 0.0);
}

}  // namespace
}  // namespace certgrasp::internal
