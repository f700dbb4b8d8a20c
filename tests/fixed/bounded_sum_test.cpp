// fx::BoundedSum (bounded_sum.hpp): sums formed without run-time overflow checks equal the exact
// (__int128) sums of the same aligned terms at the operands' extremes, and the bound its type
// states for a sine or cosine holds for sincos's outputs.
#include <gtest/gtest.h>

#include <cstdint>

#include "accuracy.hpp"
#include "wmm/fixed/bounded_sum.hpp"
#include "wmm/fixed/math.hpp"

namespace wmm::fx::test {
namespace {

using A = Fixed<28, unit::One>;
using B = Fixed<30, unit::One>;
using C = Fixed<24, unit::One>;
using D = Fixed<33, unit::One>;

__extension__ typedef __int128 i128;

// floor(a·b·2^s) exactly, for either sign of s.
i128 aligned_product(std::int32_t a, std::int32_t b, int s) {
  const i128 p = static_cast<i128>(a) * b;
  return s >= 0 ? p * (static_cast<i128>(1) << s) : p >> -s;  // >> of a negative floors (GCC, Clang)
}

// The bounds the types carry, worked out by hand.
static_assert(decltype(bounded<58>(A{}, B{}))::kBound == (std::uint64_t{1} << 62));
static_assert(decltype(bounded<57>(A{}, B{}))::kBound == (std::uint64_t{1} << 61) + 1u);
static_assert(decltype(bounded<59, kAnyRaw, kTrigRaw>(A{}, B{}))::kBound == kTrigRaw << 32);
static_assert(decltype(bounded<52>(C{}))::kBound == std::uint64_t{1} << 59);
static_assert(decltype(bounded<57>(A{}, B{}) + bounded<57>(C{}, D{}))::kBound == (std::uint64_t{1} << 62) + (std::uint64_t{1} << 61) + 1u);

TEST(BoundedSum, SumsAtTheExtremesEqualTheExactSums) {
  // u of the torch command: Speed·Trig (Q58 → 57), Gain·SeamError (Q57), Rate·SeamError (Q59 → 57).
  Rng rng(0xB0D);
  const std::int32_t extremes[] = {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX};
  const std::int32_t trig_extremes[] = {-(1 << 30) - 16, -(1 << 30), 0, 1 << 30, (1 << 30) + 16};
  int checked = 0;
  for (int n = 0; n < 200'000; ++n) {
    const auto pick = [&](const auto& set, bool random) {
      return random ? rng.i32() : set[rng.next() % (sizeof(set) / sizeof(set[0]))];
    };
    const bool random = n % 2 == 0;
    const std::int32_t v = pick(extremes, random), k = pick(extremes, random), e1 = pick(extremes, random),
                       w = pick(extremes, random), e2 = pick(extremes, random);
    const std::int32_t c = random ? static_cast<std::int32_t>(rng.i32() >> 1) : pick(trig_extremes, false);
    const auto sum = bounded<57, kAnyRaw, kTrigRaw>(A::from_raw(v), B::from_raw(c)) +
                     bounded<57>(C::from_raw(k), D::from_raw(e1)) - bounded<57>(Fixed<26, unit::One>::from_raw(w), D::from_raw(e2));
    const i128 want = aligned_product(v, c, -1) + aligned_product(k, e1, 0) - aligned_product(w, e2, -2);
    ASSERT_EQ(static_cast<i128>(sum.raw()), want) << v << " " << c << " " << k << " " << e1 << " " << w << " " << e2;
    // coarser() floors the whole sum.
    ASSERT_EQ(static_cast<i128>(sum.coarser<3>().raw()), want >> 3);
    ++checked;
  }
  EXPECT_EQ(checked, 200'000);
}

TEST(BoundedSum, ValuesUpShiftExactly) {
  for (const std::int32_t r : {INT32_MIN, -12345, 0, 777, INT32_MAX}) {
    EXPECT_EQ(bounded<52>(Fixed<26, unit::One>::from_raw(r)).raw(), static_cast<std::int64_t>(r) * (std::int64_t{1} << 26));
  }
}

// fx::add and fx::sub: what narrow() of the exact Wide sum gives, and the same saturation count.
TEST(SaturatingAddSub, EqualNarrowOfTheExactSum) {
  using R = Fixed<26, unit::RadianPerSecond>;
  Rng rng(0xADD5);
  const std::int32_t edges[] = {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX};
  for (int n = 0; n < 100'000; ++n) {
    const bool random = n % 2 == 0;
    const R a = R::from_raw(random ? rng.i32() : edges[rng.next() % 7]);
    const R b = R::from_raw(random ? rng.i32() : edges[rng.next() % 7]);
    Saturation s1, s2, s3, s4;
    ASSERT_EQ(fx::add(a, b, s1), narrow<R>(a + b, s2)) << a.raw() << " + " << b.raw();
    ASSERT_EQ(s1.count(), s2.count());
    ASSERT_EQ(fx::sub(a, b, s3), narrow<R>(a - b, s4)) << a.raw() << " - " << b.raw();
    ASSERT_EQ(s3.count(), s4.count());
  }
}

TEST(BoundedSum, SinCosStaysWithinTheTrigBound) {
  Rng rng(0x7216);
  std::int64_t worst = 0;
  const auto check = [&worst](SinCos s) {
    for (const std::int64_t r : {std::int64_t{s.sin.raw()}, std::int64_t{s.cos.raw()}}) worst = std::max(worst, r < 0 ? -r : r);
  };
  for (int n = 0; n < 1'000'000; ++n) {
    check(sincos(Fixed<28, unit::Radian>::from_raw(rng.i32())));
    check(sincos(Fixed<30, unit::Radian>::from_raw(rng.i32())));
  }
  // Around ±π/2 and 0, π, where |sin| or |cos| is 1 (Q28 raws of the multiples of π/2, ±4 lsb).
  for (int m = -5; m <= 5; ++m) {
    const auto centre = static_cast<std::int32_t>(m * 421657428.2);  // m·π/2·2^28
    for (int d = -4; d <= 4; ++d) check(sincos(Fixed<28, unit::Radian>::from_raw(centre + d)));
  }
  EXPECT_LE(static_cast<std::uint64_t>(worst), kTrigRaw);
  EXPECT_GE(worst, std::int64_t{1} << 30) << "the test should reach |sin| = 1";
}

}  // namespace
}  // namespace wmm::fx::test
