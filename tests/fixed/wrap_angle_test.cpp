// wrap_angle against a long-double reference (exact input, 64-bit-mantissa 2π): in-range
// inputs come back unchanged, ±π and multiples of 2π ±1 lsb, int64 edges, random sums.
#include <cmath>
#include <cstdint>

#include "accuracy.hpp"
#include "wmm/fixed/math.hpp"

namespace wmm::fx::test {
namespace {

constexpr std::int32_t kPiQ28 = 843314857;  // round(π·2^28)
constexpr long double kTwoPi = 6.283185307179586476925286766559005768L;

// Angular distance between the result and a - 2πn, so that ±π count as one angle.
void check(Worst& w, std::int64_t a) {
  const auto r = wrap_angle(Wide<28>::from_raw(a));
  ASSERT_GT(r.raw(), -kPiQ28) << "outside (−π, π] for " << a;
  ASSERT_LE(r.raw(), kPiQ28) << "outside (−π, π] for " << a;
  const long double exact = std::remainder(std::ldexp(static_cast<long double>(a), -28), kTwoPi);
  long double diff = std::ldexp(static_cast<long double>(r.raw()), -28) - exact;
  diff = std::remainder(diff, kTwoPi);
  w.add(static_cast<double>(std::fabs(diff)), a);
}

// The limb multiply behind wrap_angle and sincos(Wide), against the compiler's __int128.
TEST(WrapAngle, Product128MatchesInt128) {
  __extension__ typedef unsigned __int128 u128;
  Rng rng(0x128u);
  for (int i = 0; i < 300'000; ++i) {
    const std::uint64_t a = rng.next() >> (rng.next() % 64), b = (i == 0) ? UINT64_MAX : rng.next();
    const auto p = detail::mul_u64_full(i == 1 ? UINT64_MAX : a, b);
    const u128 ref = static_cast<u128>(i == 1 ? UINT64_MAX : a) * b;
    ASSERT_EQ(p.hi, static_cast<std::uint64_t>(ref >> 64)) << a << " * " << b;
    ASSERT_EQ(p.lo, static_cast<std::uint64_t>(ref)) << a << " * " << b;
  }
}

TEST(WrapAngle, InRangeIsIdentity) {
  for (std::int32_t raw = -kPiQ28 + 1; raw <= kPiQ28; raw += 9973) {
    EXPECT_EQ(wrap_angle(Fixed<28, unit::Radian>::from_raw(raw)).raw(), raw);
  }
  EXPECT_EQ(wrap_angle(Fixed<28, unit::Radian>::from_raw(kPiQ28)).raw(), kPiQ28);
  // raw −kPiQ28 is −π − 1.7e-9: it wraps to π − 1.7e-9, one lsb below kPiQ28.
  EXPECT_EQ(wrap_angle(Fixed<28, unit::Radian>::from_raw(-kPiQ28)).raw(), kPiQ28 - 1);
  EXPECT_EQ(wrap_angle(Fixed<28, unit::Radian>::from_raw(kPiQ28 + 1)).raw(), -kPiQ28 + 2);
  EXPECT_EQ(wrap_angle(Fixed<28, unit::Radian>::from_raw(-kPiQ28 + 1)).raw(), -kPiQ28 + 1);
}

TEST(WrapAngle, MultiplesOfTwoPiEdgesAndRandom) {
  Worst near, far;  // |a| < 2^40 turns... see the split below
  auto add = [&](std::int64_t a) {
    if (a > -(std::int64_t{1} << 50) && a < (std::int64_t{1} << 50)) check(near, a); else check(far, a);
  };
  for (std::int64_t n = -2000; n <= 2000; ++n) {
    for (long double half : {0.0L, 0.5L}) {
      const auto c = static_cast<std::int64_t>(std::nearbyint(std::ldexp((static_cast<long double>(n) + half) * kTwoPi, 28)));
      for (std::int64_t d = -2; d <= 2; ++d) add(c + d);
    }
  }
  for (std::int64_t e : {INT64_MIN, INT64_MIN + 1, INT64_MAX, INT64_MAX - 1, std::int64_t{0},
                         std::int64_t{INT32_MIN}, std::int64_t{INT32_MAX}}) add(e);
  Rng rng(0x3A9u);
  for (int i = 0; i < 600'000; ++i) {  // sums of a few Q28 angles: the controller's use
    add(std::int64_t{rng.i32()} + rng.i32() + rng.i32());
  }
  for (int i = 0; i < 400'000; ++i) add(static_cast<std::int64_t>(rng.next()) >> (rng.next() % 64));
  near.report_and_check("wrap_angle_below_2^22rad", 2.0e-9);  // 0.5 lsb of Q28 + reference error
  far.report_and_check("wrap_angle_any_int64", 1e-8);
}

TEST(WrapAngle, OtherFormats) {
  // Q29 (±4 rad) and Q0 (whole radians): result within half an lsb of the true remainder.
  const auto r29 = wrap_angle(Wide<29>::from_raw(std::int64_t{7} << 29));  // 7 rad → 7 - 2π
  EXPECT_NEAR(std::ldexp(r29.raw(), -29), 7.0 - 2.0 * 3.14159265358979323846, std::ldexp(1.0, -30));
  const auto r0 = wrap_angle(Wide<0>::from_raw(100));  // 100 rad → 100 - 32π = -0.531
  EXPECT_EQ(r0.raw(), -1);
  EXPECT_EQ(wrap_angle(Wide<0>::from_raw(3)).raw(), 3);  // round(π) = 3 is the top of the range
  EXPECT_EQ(wrap_angle(Wide<0>::from_raw(-3)).raw(), 3);
}

}  // namespace
}  // namespace wmm::fx::test
