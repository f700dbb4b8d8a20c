// sincos against <cmath> on the exact value of the quantised angle: every knot of the
// 1024-per-turn table over the whole ±8 rad range of Q28, the points half-way between knots
// (where the Taylor step is longest), ±1 lsb around both, the edges, and 2·10^6 random angles.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "accuracy.hpp"
#include "wmm/fixed/math.hpp"

namespace wmm::fx::test {
namespace {

constexpr double kLimit = 1e-8;

template <int F>
std::vector<std::int32_t> knot_inputs() {
  std::vector<std::int32_t> raws;
  const double scale = std::ldexp(1.0, F);
  const double range = std::fmin(std::ldexp(1.0, 31 - F), 512.0);  // knots up to ±512 rad
  const double step = 2.0 * std::numbers::pi / 1024.0;
  for (double half = 0.0; half <= 0.5; half += 0.5) {
    for (long k = -static_cast<long>(range / step) - 1; k <= static_cast<long>(range / step) + 1; ++k) {
      const double raw = std::nearbyint((static_cast<double>(k) + half) * step * scale);
      for (double d = -1.0; d <= 1.0; d += 1.0) {
        const double v = raw + d;
        if (v >= -2147483648.0 && v <= 2147483647.0) raws.push_back(static_cast<std::int32_t>(v));
      }
    }
  }
  for (std::int32_t e : {INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 1, 0, 1, -1, 2, -2}) raws.push_back(e);
  for (double m : {0.5, 1.0, 1.5, 2.0, -0.5, -1.0, -1.5, -2.0}) {  // ±π/2, ±π, ±3π/2, ±2π
    const double raw = std::nearbyint(m * std::numbers::pi * scale);
    for (double d = -1.0; d <= 1.0; d += 1.0) {
      if (std::fabs(raw + d) < 2147483647.0) raws.push_back(static_cast<std::int32_t>(raw + d));
    }
  }
  return raws;
}

template <int F>
void check_sincos(Worst& ws, Worst& wc, std::int32_t raw) {
  const SinCos r = sincos(Fixed<F, unit::Radian>::from_raw(raw));
  const double angle = std::ldexp(static_cast<double>(raw), -F);  // exact
  ws.add(std::fabs(std::ldexp(r.sin.raw(), -30) - std::sin(angle)), raw);
  wc.add(std::fabs(std::ldexp(r.cos.raw(), -30) - std::cos(angle)), raw);
}

template <int F>
void run(const char* sin_name, const char* cos_name, int random_points) {
  Worst ws, wc;
  for (std::int32_t raw : knot_inputs<F>()) check_sincos<F>(ws, wc, raw);
  Rng rng(0x5EED0000u + F);
  for (int i = 0; i < random_points; ++i) check_sincos<F>(ws, wc, rng.i32());
  for (int i = 0; i < random_points / 4; ++i) check_sincos<F>(ws, wc, rng.i32_any_scale());
  ws.report_and_check(sin_name, kLimit);
  wc.report_and_check(cos_name, kLimit);
}

TEST(SinCos, Q28KnotsEdgesAndRandom) { run<28>("sin_q28", "cos_q28", 2'000'000); }
TEST(SinCos, Q30) { run<30>("sin_q30", "cos_q30", 300'000); }
TEST(SinCos, Q32) { run<32>("sin_q32", "cos_q32", 300'000); }
TEST(SinCos, Q16LargeAngles) { run<16>("sin_q16", "cos_q16", 300'000); }
TEST(SinCos, Q0HugeAngles) { run<0>("sin_q0", "cos_q0", 300'000); }

// The Wide overload: identical to the Fixed one on int32 values, accurate on sums beyond them.
TEST(SinCos, WideAngles) {
  Rng rng(0x3DE);
  for (int i = 0; i < 200'000; ++i) {
    const std::int32_t raw = rng.i32();
    const SinCos a = sincos(Fixed<28, unit::Radian>::from_raw(raw));
    const SinCos b = sincos(Wide<28>::from_raw(raw));
    ASSERT_EQ(a.sin, b.sin) << raw;
    ASSERT_EQ(a.cos, b.cos) << raw;
    const SinCos c = sincos(Fixed<0, unit::Radian>::from_raw(raw));
    const SinCos d = sincos(Wide<0>::from_raw(raw));
    ASSERT_EQ(c.sin, d.sin) << raw;
    ASSERT_EQ(c.cos, d.cos) << raw;
    const SinCos e = sincos(Fixed<32, unit::Radian>::from_raw(raw));
    const SinCos f = sincos(Wide<32>::from_raw(raw));
    ASSERT_EQ(e.sin, f.sin) << raw;
    ASSERT_EQ(e.cos, f.cos) << raw;
  }
  Worst ws, wc, ws_far, wc_far;  // |angle| below / above 4096 rad
  for (int i = 0; i < 1'000'000; ++i) {
    // Sums of three Q28 angles (±24 rad) and arbitrary int64 raws up to ±2^35 rad.
    const std::int64_t raw = (i % 2 == 0) ? std::int64_t{rng.i32()} + rng.i32() + rng.i32()
                                          : static_cast<std::int64_t>(rng.next()) >> (rng.next() % 64);
    const SinCos r = sincos(Wide<28>::from_raw(raw));
    const long double angle = std::ldexp(static_cast<long double>(raw), -28);  // exact
    const bool far = raw >= (std::int64_t{1} << 40) || raw <= -(std::int64_t{1} << 40);
    (far ? ws_far : ws).add(static_cast<double>(std::fabs(std::ldexp(static_cast<long double>(r.sin.raw()), -30) - std::sin(angle))), raw);
    (far ? wc_far : wc).add(static_cast<double>(std::fabs(std::ldexp(static_cast<long double>(r.cos.raw()), -30) - std::cos(angle))), raw);
  }
  ws.report_and_check("sin_wide_q28_below_4096rad", kLimit);
  wc.report_and_check("cos_wide_q28_below_4096rad", kLimit);
  ws_far.report_and_check("sin_wide_q28_any_int64", kLimit);  // 1/(2π) to 2^-64 limits it here
  wc_far.report_and_check("cos_wide_q28_any_int64", kLimit);
}

// Wide formats finer than any Fixed one: int32 raws take the two-product reduction (its
// constant 2^(73-F)/(2π) shrinks to a few hundred at F = 62), int64 raws the 128-bit one.
template <int F>
void run_wide(const char* sin_name, const char* cos_name) {
  Rng rng(0x51DE0000u + F);
  Worst ws, wc;
  for (int i = 0; i < 200'000; ++i) {
    const std::int64_t raw = (i % 2 == 0) ? std::int64_t{rng.i32_any_scale()}
                                          : static_cast<std::int64_t>(rng.next()) >> (rng.next() % 64);
    const SinCos r = sincos(Wide<F>::from_raw(raw));
    const long double angle = std::ldexp(static_cast<long double>(raw), -F);  // exact
    ws.add(static_cast<double>(std::fabs(std::ldexp(static_cast<long double>(r.sin.raw()), -30) - std::sin(angle))), raw);
    wc.add(static_cast<double>(std::fabs(std::ldexp(static_cast<long double>(r.cos.raw()), -30) - std::cos(angle))), raw);
  }
  ws.report_and_check(sin_name, kLimit);
  wc.report_and_check(cos_name, kLimit);
}
TEST(SinCos, WideFineFormats) {
  run_wide<40>("sin_wide_q40", "cos_wide_q40");
  run_wide<62>("sin_wide_q62", "cos_wide_q62");
}

TEST(SinCos, ExactAtZeroAndSymmetric) {
  const SinCos z = sincos(Fixed<28, unit::Radian>::zero());
  EXPECT_EQ(z.sin.raw(), 0);
  EXPECT_EQ(z.cos.raw(), 1 << 30);
  // sin² + cos² = 1 within rounding for a sweep (a property, independent of <cmath>).
  Rng rng(7);
  for (int i = 0; i < 100'000; ++i) {
    const SinCos r = sincos(Fixed<28, unit::Radian>::from_raw(rng.i32()));
    const std::int64_t s = r.sin.raw(), c = r.cos.raw();
    const std::int64_t norm = s * s + c * c - (std::int64_t{1} << 60);
    ASSERT_LT(std::llabs(norm), std::int64_t{4} << 30) << "at sample " << i;
  }
}

// Every one of the 2^32 Q28 angles (a few minutes; not part of CI): run with
// fixed_tests --gtest_also_run_disabled_tests --gtest_filter='*Exhaustive*'
TEST(SinCos, DISABLED_ExhaustiveQ28) {
  Worst ws, wc;
  for (std::int64_t raw = INT32_MIN; raw <= INT32_MAX; ++raw) check_sincos<28>(ws, wc, static_cast<std::int32_t>(raw));
  ws.report_and_check("sin_q28_all_2^32", kLimit);
  wc.report_and_check("cos_q28_all_2^32", kLimit);
}

}  // namespace
}  // namespace wmm::fx::test
