// atan2 against std::atan2 on the exact raw values (the common scale cancels): every knot
// t = k/256 of the first-octant table and ±1 lsb around it, in all eight octants and at
// several magnitudes, the axes, the ±π cut, the int32 edges, tiny values, 2·10^6 random pairs.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "accuracy.hpp"
#include "wmm/fixed/math.hpp"

namespace wmm::fx::test {
namespace {

constexpr double kLimit = 1e-8;
constexpr std::int32_t kPiQ28 = 843314857;  // round(π·2^28)

void check(Worst& w, std::int32_t y, std::int32_t x) {
  const auto r = atan2(Fixed<20, unit::Metre>::from_raw(y), Fixed<20, unit::Metre>::from_raw(x));
  ASSERT_GT(r.raw(), -kPiQ28) << "outside (−π, π] at " << y << ", " << x;
  ASSERT_LE(r.raw(), kPiQ28) << "outside (−π, π] at " << y << ", " << x;
  const double exact = (y == 0 && x == 0) ? 0.0 : std::atan2(static_cast<double>(y), static_cast<double>(x));
  w.add(std::fabs(std::ldexp(r.raw(), -28) - exact), y, x);
}

// (a, b) placed in all eight octants: (±a, ±b) and (±b, ±a).
void check_octants(Worst& w, std::int64_t a, std::int64_t b) {
  auto fits = [](std::int64_t v) { return v >= INT32_MIN && v <= INT32_MAX; };
  for (int sy = -1; sy <= 1; sy += 2) {
    for (int sx = -1; sx <= 1; sx += 2) {
      const std::int64_t y1 = sy * a, x1 = sx * b, y2 = sy * b, x2 = sx * a;
      if (fits(y1) && fits(x1)) check(w, static_cast<std::int32_t>(y1), static_cast<std::int32_t>(x1));
      if (fits(y2) && fits(x2)) check(w, static_cast<std::int32_t>(y2), static_cast<std::int32_t>(x2));
    }
  }
}

TEST(Atan2, KnotsOctantsEdgesAndRandom) {
  Worst w;
  for (std::int64_t mx : {std::int64_t{256}, std::int64_t{1} << 12, std::int64_t{1} << 20, std::int64_t{1000003},
                          std::int64_t{1} << 30, std::int64_t{2147483647}, std::int64_t{2147483648}}) {
    for (std::int64_t k = 0; k <= 256; ++k) {
      const std::int64_t mn = (k * mx + 128) / 256;
      for (std::int64_t d = -1; d <= 1; ++d) {
        if (mn + d >= 0 && mn + d <= mx) check_octants(w, mn + d, mx);
      }
    }
  }
  for (std::int32_t a : {0, 1, -1, 2, INT32_MAX, INT32_MIN, INT32_MIN + 1, 12345, -12345}) {
    for (std::int32_t b : {0, 1, -1, 2, INT32_MAX, INT32_MIN, INT32_MIN + 1, 12345, -12345}) check(w, a, b);
  }
  Rng rng(0xA7A2u);
  for (int i = 0; i < 2'000'000; ++i) check(w, rng.i32(), rng.i32());
  for (int i = 0; i < 1'000'000; ++i) check(w, rng.i32_any_scale(), rng.i32_any_scale());
  w.report_and_check("atan2", kLimit);
}

TEST(Atan2, SpecialValues) {
  auto a = [](std::int32_t y, std::int32_t x) {
    return atan2(Fixed<29, unit::Metre>::from_raw(y), Fixed<29, unit::Metre>::from_raw(x)).raw();
  };
  EXPECT_EQ(a(0, 0), 0);
  EXPECT_EQ(a(0, 5), 0);
  EXPECT_EQ(a(0, -5), kPiQ28);  // π, not −π
  EXPECT_EQ(a(0, INT32_MIN), kPiQ28);
  EXPECT_EQ(a(7, 0), 421657428);   // round(π/2·2^28)
  EXPECT_EQ(a(-7, 0), -421657428);
  EXPECT_EQ(a(9, 9), 210828714);   // round(π/4·2^28)
  EXPECT_EQ(a(INT32_MIN, INT32_MIN), -632486142);  // −3π/4
  EXPECT_EQ(a(-1, INT32_MIN), -kPiQ28 + 1);  // just above −π
}

}  // namespace
}  // namespace wmm::fx::test
