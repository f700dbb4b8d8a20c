// sqrt and reciprocal: correctly rounded by design, so beside the <cmath> comparison the tests
// check exact equality against an independent __int128 reference (host only).
#include <cmath>
#include <cstdint>

#include "accuracy.hpp"
#include "wmm/fixed/math.hpp"

namespace wmm::fx::test {
namespace {

__extension__ typedef __int128 i128;

// Errors of one function against the double value of the exact result (in raw units):
// in lsb, relative (where the format allows 1e-8, i.e. |exact| >= 1e8 lsb), and the required
// criterion error / max(1e-8·|exact|, 1 lsb) <= 1.
struct Errors {
  Worst lsb, relative, criterion;
  void add(double got, double exact, std::int64_t input) {
    const double e = std::fabs(got - exact);
    lsb.add(e, input);
    if (std::fabs(exact) >= 1e8) relative.add(e / std::fabs(exact), input);
    criterion.add(e / std::fmax(1e-8 * std::fabs(exact), 1.0), input);
  }
  void report_and_check(const std::string& name) const {
    lsb.report_and_check((name + " (lsb)").c_str(), 0.5 + 1e-6);  // correctly rounded
    relative.report_and_check((name + " (relative, results >= 1e8 lsb)").c_str(), 1e-8);
    criterion.report_and_check((name + " (error / max(1e-8 |exact|, 1 lsb))").c_str(), 1.0);
  }
};

// round(sqrt(n)) by integer bisection on 128 bits.
std::uint64_t sqrt_reference(std::uint64_t n) {
  std::uint64_t lo = 0, hi = std::uint64_t{1} << 32;  // floor(sqrt) in [lo, hi)
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (static_cast<i128>(mid) * mid <= n) lo = mid; else hi = mid;
  }
  const i128 rest = static_cast<i128>(n) - static_cast<i128>(lo) * lo;  // n nearer lo+1 iff rest > lo
  return rest > static_cast<i128>(lo) ? lo + 1 : lo;
}

// Same, for any uint64 (the root can be 2^32 after rounding).
std::uint64_t sqrt_reference_any(std::uint64_t n) {
  std::uint64_t lo = 0, hi = std::uint64_t{1} << 32;  // floor(sqrt) in [lo, hi)
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (static_cast<i128>(mid) * mid <= n) lo = mid; else hi = mid;
  }
  return static_cast<i128>(n) - static_cast<i128>(lo) * lo > static_cast<i128>(lo) ? lo + 1 : lo;
}

template <int F>
void check_sqrt(Errors& w, Worst& exact_mismatch, std::int32_t raw) {
  Saturation sat;
  const auto r = sqrt(Fixed<F>::from_raw(raw), sat);
  if (raw < 0) {
    EXPECT_EQ(r.raw(), 0);
    EXPECT_EQ(sat.count(), 1u);
    return;
  }
  const std::uint64_t n = static_cast<std::uint64_t>(raw) << F;
  const std::uint64_t ref = sqrt_reference(n);
  const bool saturates = ref > static_cast<std::uint64_t>(INT32_MAX);
  EXPECT_EQ(sat.count(), saturates ? 1u : 0u) << "sqrt raw " << raw;
  if (saturates) return;
  exact_mismatch.add(r.raw() == static_cast<std::int32_t>(ref) ? 0.0 : 1.0, raw);
  const auto exact = static_cast<double>(std::sqrt(static_cast<long double>(n)));  // root·2^F
  w.add(r.raw(), exact, raw);
}

template <int F>
void run_sqrt(const char* name) {
  Errors w;
  Worst mismatch;
  // Perfect squares and the rounding boundaries (r+1/2)² around them, ±1.
  for (std::uint64_t root = 0; root < (std::uint64_t{1} << 31); root = root * 5 / 4 + 1) {
    for (std::uint64_t n : {root * root, root * root + root, root * root + root + 1}) {
      if ((n >> F) << F != n) continue;
      const std::uint64_t raw = n >> F;
      for (std::int64_t d = -1; d <= 1; ++d) {
        const std::int64_t v = static_cast<std::int64_t>(raw) + d;
        if (v >= 0 && v <= INT32_MAX) check_sqrt<F>(w, mismatch, static_cast<std::int32_t>(v));
      }
    }
  }
  for (std::int32_t e : {0, 1, 2, 3, 4, INT32_MAX, INT32_MAX - 1, -1, INT32_MIN}) check_sqrt<F>(w, mismatch, e);
  Rng rng(0x5C27u + F);
  for (int i = 0; i < 700'000; ++i) check_sqrt<F>(w, mismatch, rng.i32() & INT32_MAX);
  for (int i = 0; i < 400'000; ++i) check_sqrt<F>(w, mismatch, rng.i32_any_scale() & INT32_MAX);
  for (int i = 0; i < 1000; ++i) check_sqrt<F>(w, mismatch, rng.i32() | INT32_MIN);
  w.report_and_check(name);
  EXPECT_EQ(mismatch.error, 0.0) << name << " differs from the integer reference at raw " << mismatch.at1;
}

// The integer kernel on every kind of uint64, not only value·2^F: squares and the rounding
// boundaries r² + r, r² + r + 1 across the range (up to the top, where r² + r + 1 wraps).
TEST(Sqrt, KernelMatchesIntegerReference) {
  std::uint64_t points = 0;
  auto check = [&](std::uint64_t n) {
    ++points;
    ASSERT_EQ(detail::isqrt_round(n), sqrt_reference_any(n)) << "isqrt_round(" << n << ")";
  };
  for (std::uint64_t e : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{2}, std::uint64_t{3}, UINT64_MAX,
                          UINT64_MAX - 1, std::uint64_t{1} << 62, (std::uint64_t{1} << 62) - 1}) check(e);
  for (std::uint64_t r = 1; r <= 0xFFFFFFFFu; r += 1 + r / 64) {
    for (std::uint64_t n : {r * r - 1, r * r, r * r + 1, r * r + r, r * r + r + 1, r * r + 2 * r}) check(n);
  }
  Rng rng(0x1500u);
  for (int i = 0; i < 1'000'000; ++i) check(rng.next() >> (rng.next() % 64));
  std::printf("[ worst    ] isqrt_round: exact on all %llu points\n", static_cast<unsigned long long>(points));
}

TEST(Sqrt, Q30) { run_sqrt<30>("sqrt_q30"); }
TEST(Sqrt, Q29) { run_sqrt<29>("sqrt_q29"); }
TEST(Sqrt, Q16) { run_sqrt<16>("sqrt_q16"); }
TEST(Sqrt, Q0) { run_sqrt<0>("sqrt_q0"); }
TEST(Sqrt, Q33Saturates) { run_sqrt<33>("sqrt_q33"); }

// round(2^k / a), ties away from zero, as the contract states.
i128 reciprocal_reference(std::int32_t a, int k) {
  const i128 n = static_cast<i128>(1) << k;
  const i128 mag = a < 0 ? -static_cast<i128>(a) : a;
  const i128 q = (2 * n + mag) / (2 * mag);
  return a < 0 ? -q : q;
}

template <int F, int G>
void check_reciprocal(Errors& w, Worst& mismatch, std::int32_t raw) {
  Saturation sat;
  const auto r = recip_round<Fixed<G, unit::PerMetre>>(Fixed<F, unit::Metre>::from_raw(raw), sat);
  if (raw == 0) {
    EXPECT_EQ(sat.count(), 1u);
    EXPECT_EQ(r.raw(), INT32_MAX);
    return;
  }
  const i128 ref = reciprocal_reference(raw, F + G);
  const bool saturates = ref > INT32_MAX || ref < INT32_MIN;
  ASSERT_EQ(sat.count(), saturates ? 1u : 0u) << "reciprocal raw " << raw;
  if (saturates) {
    ASSERT_EQ(r.raw(), raw < 0 ? INT32_MIN : INT32_MAX);
    return;
  }
  mismatch.add(r.raw() == static_cast<std::int32_t>(ref) ? 0.0 : 1.0, raw);
  const double exact = std::ldexp(1.0, F + G) / static_cast<double>(raw);
  w.add(r.raw(), exact, raw);
}

template <int F, int G>
void run_reciprocal(const char* name) {
  Errors w;
  Worst mismatch;
  // Every seed-table interval edge (normalised m = (256+i)·2^23) ±1, at every normalising shift.
  for (std::uint32_t i = 0; i <= 256; ++i) {
    const std::uint64_t m = (std::uint64_t{256} + i) << 23;
    for (int s = 0; s < 32; ++s) {
      const std::uint64_t mag = m >> s;
      for (std::int64_t d = -1; d <= 1; ++d) {
        const std::int64_t v = static_cast<std::int64_t>(mag) + d;
        if (v > 0 && v <= std::int64_t{1} << 31) {
          if (v <= INT32_MAX) check_reciprocal<F, G>(w, mismatch, static_cast<std::int32_t>(v));
          check_reciprocal<F, G>(w, mismatch, static_cast<std::int32_t>(-v));
        }
      }
    }
  }
  for (std::int32_t e : {0, 1, -1, 2, -2, 3, INT32_MAX, INT32_MIN, INT32_MIN + 1}) check_reciprocal<F, G>(w, mismatch, e);
  Rng rng(0x4EC1u + F * 64 + G);
  for (int i = 0; i < 700'000; ++i) check_reciprocal<F, G>(w, mismatch, rng.i32());
  for (int i = 0; i < 400'000; ++i) check_reciprocal<F, G>(w, mismatch, rng.i32_any_scale());
  w.report_and_check(name);
  EXPECT_EQ(mismatch.error, 0.0) << name << " differs from the integer reference at raw " << mismatch.at1;
}

TEST(Reciprocal, Q29MetreToQ24PerMetre) { run_reciprocal<29, 24>("reciprocal_q29_q24"); }
TEST(Reciprocal, Q24ToQ24) { run_reciprocal<24, 24>("reciprocal_q24_q24"); }
TEST(Reciprocal, Q30ToQ30) { run_reciprocal<30, 30>("reciprocal_q30_q30"); }
TEST(Reciprocal, Q31ToQ30NearTheLimitK61) { run_reciprocal<31, 30>("reciprocal_q31_q30"); }
TEST(Reciprocal, Q31ToQ31LimitK62) { run_reciprocal<31, 31>("reciprocal_q31_q31"); }  // only INT32_MIN fits
TEST(Reciprocal, Q0ToQ0) { run_reciprocal<0, 0>("reciprocal_q0_q0"); }
TEST(Reciprocal, Q16ToQ8) { run_reciprocal<16, 8>("reciprocal_q16_q8"); }

// The Newton kernel itself: never above 2^64/m, at most 2 below, for m across [2^31, 2^32).
TEST(Reciprocal, KernelBound) {
  Rng rng(99);
  std::uint64_t worst_below = 0;
  auto check = [&](std::uint32_t m) {
    const i128 exact = (static_cast<i128>(1) << 64) / m;  // floor
    const i128 got = detail::recip_q64(m);
    ASSERT_LE(got, exact) << "above 2^64/m at m = " << m;
    worst_below = std::max(worst_below, static_cast<std::uint64_t>(exact - got));
  };
  for (std::uint32_t i = 0; i < 256; ++i) {
    const std::uint32_t m = (256u + i) << 23;
    for (std::uint32_t d : {0u, 1u, 2u, (1u << 23) - 1u, (1u << 23) - 2u}) check(m + d);
  }
  check(0xFFFFFFFFu);
  for (int i = 0; i < 1'000'000; ++i) check(static_cast<std::uint32_t>(rng.next()) | 0x80000000u);
  std::printf("[ worst    ] recip_q64 below floor(2^64/m) by %llu\n", static_cast<unsigned long long>(worst_below));
  EXPECT_LE(worst_below, 2u);
}

// All 2^31 m (about 20 s; not part of CI): run with
// fixed_tests --gtest_also_run_disabled_tests --gtest_filter='*Exhaustive*'
TEST(Reciprocal, DISABLED_ExhaustiveKernelBound) {
  std::uint64_t worst_below = 0;
  for (std::uint64_t m = 0x80000000u; m <= 0xFFFFFFFFu; ++m) {
    const i128 exact = (static_cast<i128>(1) << 64) / static_cast<std::uint32_t>(m);
    const i128 got = detail::recip_q64(static_cast<std::uint32_t>(m));
    ASSERT_LE(got, exact) << "above 2^64/m at m = " << m;
    worst_below = std::max(worst_below, static_cast<std::uint64_t>(exact - got));
  }
  std::printf("[ worst    ] recip_q64, all 2^31 m: below floor(2^64/m) by %llu\n",
              static_cast<unsigned long long>(worst_below));
  EXPECT_LE(worst_below, 2u);
}

}  // namespace
}  // namespace wmm::fx::test
