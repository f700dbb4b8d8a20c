// fx::quotient: n·2^k/d from normalised mantissas. Against the exact quotient (long double, 64-bit
// mantissa) over operands of every magnitude: relative error below 2^-29 plus half an lsb;
// zero divisors and quotients beyond any format flag overflow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "wmm/fixed/math.hpp"

namespace wmm::fx::test {
namespace {

std::int64_t random_operand(std::mt19937_64& rng) {
  const int bits = static_cast<int>(rng() % 63) + 1;  // 1..63 significant bits
  const auto mag = static_cast<std::int64_t>(rng() >> (64 - bits));
  return (rng() & 1u) != 0 ? -mag : mag;
}

TEST(Quotient, RelativeErrorBelowTwoToMinus29PlusHalfLsb) {
  std::mt19937_64 rng(20261216);
  double worst = 0;      // error / (2^-29·|exact| + 0.5)
  double worst_rel = 0;  // error / |exact| where |exact| >= 2^40 (the rounding negligible)
  int checked = 0;
  while (checked < 400000) {
    const std::int64_t n = random_operand(rng), d = random_operand(rng);
    const int k = static_cast<int>(rng() % 63);
    if (d == 0) continue;
    const long double exact = std::ldexp(static_cast<long double>(n) / static_cast<long double>(d), k);
    if (std::fabs(exact) >= 0x1p59L) continue;  // far beyond any 32-bit format; may flag overflow
    ++checked;
    bool overflow = false;
    const std::int64_t q = detail::quotient_raw(n, d, k, overflow);
    ASSERT_FALSE(overflow) << n << " " << d << " " << k;
    const long double err = std::fabs(static_cast<long double>(q) - exact);
    const double ratio = static_cast<double>(err / (0x1p-29L * std::fabs(exact) + 0.5L));
    worst = std::fmax(worst, ratio);
    if (std::fabs(exact) >= 0x1p40L) worst_rel = std::fmax(worst_rel, static_cast<double>(err / std::fabs(exact)));
    ASSERT_LE(ratio, 1.0) << n << " " << d << " " << k << " got " << q;
  }
  std::printf("quotient: worst error / (2^-29·|exact| + 0.5 lsb) = %.6f, worst relative error %.3g (2^%.2f), %d operand pairs\n",
              worst, worst_rel, std::log2(worst_rel), checked);
}

TEST(Quotient, ZeroDivisorAndHugeQuotientsFlagOverflow) {
  bool overflow = false;
  EXPECT_EQ(detail::quotient_raw(5, 0, 10, overflow), INT64_MAX);
  EXPECT_TRUE(overflow);
  overflow = false;
  EXPECT_EQ(detail::quotient_raw(-5, 0, 10, overflow), -INT64_MAX);
  EXPECT_TRUE(overflow);
  overflow = false;
  EXPECT_EQ(detail::quotient_raw(0, 7, 10, overflow), 0);
  EXPECT_FALSE(overflow);
  EXPECT_EQ(detail::quotient_raw(INT64_MAX, 1, 62, overflow), INT64_MAX);
  EXPECT_TRUE(overflow);
  // Through the template: a zero divisor, or an operand that overflowed, makes narrow() saturate.
  Saturation sat;
  const auto q = quotient<26>(Wide<58>::from_raw(1), Wide<59>::from_raw(0));
  EXPECT_TRUE(q.overflow());
  EXPECT_EQ(narrow<Fixed<26>>(q, sat), Fixed<26>::max());
  EXPECT_EQ(sat.count(), 1u);
  EXPECT_TRUE(quotient<26>(Wide<58>::from_raw(1, true), Wide<59>::from_raw(3)).overflow());
  // An exact case: 3/2 at Q26.
  const auto x = quotient<26>(Wide<58>::from_raw(std::int64_t{3} << 58), Wide<59>::from_raw(std::int64_t{1} << 60));
  EXPECT_EQ(narrow<Fixed<26>>(x, sat).raw(), 3 << 25);
}

// quotient_round<R> against narrow<R>(quotient<R's format>): value and count, for random operands,
// the edges of R (±2^31 lsb), zero and huge quotients, and operands that overflowed.
void check_quotient_round(Wide<55> n, Wide<59> d) {
  Saturation s1, s2;
  const auto fused = quotient_round<Fixed<26>>(n, d, s1);
  const auto ref = narrow<Fixed<26>>(quotient<26>(n, d), s2);
  ASSERT_EQ(fused.raw(), ref.raw()) << n.raw() << " / " << d.raw() << " " << n.overflow() << d.overflow();
  ASSERT_EQ(s1.count(), s2.count()) << n.raw() << " / " << d.raw();
}

TEST(Quotient, NarrowedIsNarrowOfTheQuotient) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 400000; ++i) {
    check_quotient_round(Wide<55>::from_raw(random_operand(rng)), Wide<59>::from_raw(random_operand(rng)));
  }
  const std::int64_t one = std::int64_t{1} << 59;  // 1.0 at Q59: the quotient is n·2^-29 lsb of Q26
  for (const std::int64_t m : {std::int64_t{1} << 31, (std::int64_t{1} << 31) - 1, (std::int64_t{1} << 31) + 1}) {
    for (const std::int64_t sign : {1, -1}) {
      for (const std::int64_t dn : {std::int64_t{0}, std::int64_t{1} << 28, -(std::int64_t{1} << 28)}) {
        check_quotient_round(Wide<55>::from_raw(sign * (m << 29) + dn), Wide<59>::from_raw(one));
        check_quotient_round(Wide<55>::from_raw(sign * (m << 29) + dn), Wide<59>::from_raw(-one));
      }
    }
  }
  for (const bool on : {false, true}) {
    for (const std::int64_t n : {std::int64_t{0}, std::int64_t{5}, std::int64_t{-5}, INT64_MAX, INT64_MIN + 1}) {
      for (const std::int64_t d : {std::int64_t{0}, std::int64_t{3}, std::int64_t{-3}, INT64_MAX, -INT64_MAX}) {
        check_quotient_round(Wide<55>::from_raw(n, on), Wide<59>::from_raw(d));
        check_quotient_round(Wide<55>::from_raw(n), Wide<59>::from_raw(d, on));
      }
    }
  }
}

}  // namespace
}  // namespace wmm::fx::test
