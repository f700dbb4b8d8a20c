// fixed.hpp: rounding and saturation of narrow / align / div / convert / mul and the Wide
// overflow flag, at the int32 and int64 edges and on random values, against __int128 references.
#include <cstdint>

#include "accuracy.hpp"
#include "wmm/fixed/fixed.hpp"

namespace wmm::fx::test {
namespace {

__extension__ typedef __int128 i128;

// floor(v / 2^s + 1/2): round to nearest, ties towards +inf (narrow's rule).
i128 round_half_up(i128 v, int s) {
  if (s == 0) return v;
  const i128 d = static_cast<i128>(1) << s;
  i128 q = v / d, r = v % d;
  if (r < 0) { q -= 1; r += d; }  // floor division
  return 2 * r >= d ? q + 1 : q;
}

struct Narrowed {
  std::int32_t raw;
  bool saturated;
};
Narrowed narrow_reference(i128 v, int s) {
  const i128 q = round_half_up(v, s);
  if (q > INT32_MAX) return {INT32_MAX, true};
  if (q < INT32_MIN) return {INT32_MIN, true};
  return {static_cast<std::int32_t>(q), false};
}

template <int F, int G>
void check_narrow(std::int64_t raw) {
  Saturation sat;
  const auto r = narrow<Fixed<G>>(Wide<F>::from_raw(raw), sat);
  const Narrowed ref = narrow_reference(raw, F - G);
  ASSERT_EQ(r.raw(), ref.raw) << "narrow Q" << F << "→Q" << G << " of " << raw;
  ASSERT_EQ(sat.count(), ref.saturated ? 1u : 0u) << "narrow Q" << F << "→Q" << G << " of " << raw;
  if constexpr (F - G >= 1 && F - G <= 31) {  // narrow_to: the same value and count, and says so
    Saturation sat_to;
    Fixed<G> r_to;
    const bool saturated = narrow_to(Wide<F>::from_raw(raw), r_to, sat_to);
    ASSERT_EQ(r_to.raw(), ref.raw) << "narrow_to Q" << F << "→Q" << G << " of " << raw;
    ASSERT_EQ(saturated, ref.saturated) << "narrow_to Q" << F << "→Q" << G << " of " << raw;
    ASSERT_EQ(sat_to.count(), sat.count()) << "narrow_to Q" << F << "→Q" << G << " of " << raw;
  }
}

template <int F, int G>
void narrow_suite() {
  constexpr int s = F - G;
  std::vector<std::int64_t> v = {0, 1, -1, INT64_MAX, INT64_MIN, INT64_MAX - 1, INT64_MIN + 1};
  for (std::int64_t edge : {std::int64_t{INT32_MAX}, std::int64_t{INT32_MIN}, std::int64_t{0}}) {
    for (std::int64_t half : {std::int64_t{0}, std::int64_t{1}}) {
      // edge·2^s ± half an lsb ± 1: the exact tie, both sides of it, at the saturation limits.
      const i128 c = static_cast<i128>(edge) * (static_cast<i128>(1) << s) +
                     (s > 0 ? half * (static_cast<i128>(1) << (s - 1)) : 0);
      for (int d = -2; d <= 2; ++d) {
        const i128 x = c + d;
        if (x >= INT64_MIN && x <= INT64_MAX) v.push_back(static_cast<std::int64_t>(x));
      }
    }
  }
  for (std::int64_t x : v) check_narrow<F, G>(x);
  Rng rng(F * 100 + G);
  for (int i = 0; i < 200'000; ++i) check_narrow<F, G>(static_cast<std::int64_t>(rng.next()) >> (rng.next() % 64));
}

TEST(Narrow, RoundsHalfUpAndSaturates) {
  narrow_suite<30, 30>();
  narrow_suite<31, 30>();
  narrow_suite<58, 28>();
  narrow_suite<60, 29>();
  narrow_suite<62, 0>();
  narrow_suite<33, 1>();
}

TEST(Narrow, ToReportsAnOverflowedWideAsSaturated) {
  Saturation sat;
  Fixed<29> r;
  EXPECT_TRUE(narrow_to(Wide<59>::from_raw(5, true), r, sat));
  EXPECT_EQ(r, Fixed<29>::max());
  EXPECT_EQ(sat.count(), 1u);
}

TEST(Narrow, TiesGoTowardsPlusInfinity) {
  Saturation sat;
  EXPECT_EQ((narrow<Fixed<0>>(Wide<1>::from_raw(1), sat).raw()), 1);    // 0.5 → 1
  EXPECT_EQ((narrow<Fixed<0>>(Wide<1>::from_raw(-1), sat).raw()), 0);   // −0.5 → 0
  EXPECT_EQ((narrow<Fixed<0>>(Wide<1>::from_raw(-3), sat).raw()), -1);  // −1.5 → −1
  EXPECT_EQ((narrow<Fixed<0>>(Wide<1>::from_raw(3), sat).raw()), 2);    // 1.5 → 2
  EXPECT_FALSE(sat.any());
}

TEST(Align, DownRoundsExactlyAtInt64Edges) {
  // The largest values round up without a false overflow (an add of half would overflow).
  const auto top = Wide<10>::from_raw(INT64_MAX).align<0>();
  EXPECT_EQ(top.raw(), (INT64_MAX >> 10) + 1);
  EXPECT_FALSE(top.overflow());
  const auto bottom = Wide<10>::from_raw(INT64_MIN).align<0>();
  EXPECT_EQ(bottom.raw(), INT64_MIN >> 10);
  EXPECT_FALSE(bottom.overflow());
  Rng rng(5);
  for (int i = 0; i < 200'000; ++i) {
    const auto x = static_cast<std::int64_t>(rng.next());
    const auto r = Wide<40>::from_raw(x).align<7>();
    ASSERT_EQ(static_cast<i128>(r.raw()), round_half_up(x, 33)) << x;
  }
}

TEST(Align, UpSaturatesAndFlagsExactlyAtInt64Edges) {
  constexpr int s = 20;
  const std::int64_t hi = INT64_MAX >> s, lo = INT64_MIN >> s;
  auto up = [](std::int64_t x) { return Wide<8>::from_raw(x).align<8 + s>(); };
  EXPECT_EQ(up(hi).raw(), hi * (std::int64_t{1} << s));
  EXPECT_FALSE(up(hi).overflow());
  EXPECT_EQ(up(lo).raw(), INT64_MIN);  // exactly representable: no overflow
  EXPECT_FALSE(up(lo).overflow());
  EXPECT_EQ(up(hi + 1).raw(), INT64_MAX);
  EXPECT_TRUE(up(hi + 1).overflow());
  EXPECT_EQ(up(lo - 1).raw(), INT64_MIN);
  EXPECT_TRUE(up(lo - 1).overflow());
  EXPECT_EQ(up(-5).raw(), -5 * (std::int64_t{1} << s));
  // The flag is sticky and narrow saturates on it.
  Saturation sat;
  const auto n = narrow<Fixed<28>>(up(hi + 1) - Wide<28>::from_raw(INT64_MAX), sat);
  EXPECT_EQ(sat.count(), 1u);
  EXPECT_EQ(n.raw(), INT32_MAX);  // the value 0 carries the flag: refused, saturated (sign of 0: max)
}

TEST(WideArithmetic, OverflowSaturatesAndSticks) {
  const auto max = Wide<0>::from_raw(INT64_MAX), min = Wide<0>::from_raw(INT64_MIN);
  const auto one = Wide<0>::from_raw(1);
  EXPECT_EQ((max + one).raw(), INT64_MAX);
  EXPECT_TRUE((max + one).overflow());
  EXPECT_EQ((min - one).raw(), INT64_MIN);
  EXPECT_TRUE((min - one).overflow());
  EXPECT_EQ((-min).raw(), INT64_MAX);
  EXPECT_TRUE((-min).overflow());
  EXPECT_FALSE((-max).overflow());
  EXPECT_TRUE(((max + one) - one).overflow());
  EXPECT_FALSE((max - one + one).overflow());
  // Products of int32 extremes are exact.
  const auto p = Fixed<31>::min() * Fixed<31>::min();
  EXPECT_EQ(p.raw(), std::int64_t{1} << 62);
  EXPECT_EQ((Fixed<0>::max() * Fixed<0>::min()).raw(), std::int64_t{INT32_MAX} * INT32_MIN);
}

TEST(Mul, RoundsAndSaturates) {
  Saturation sat;
  // 0.75·0.75 in Q2 = 0.5625 → 0.5 (2 in Q2); Q30 1.5·1.5 = 2.25 overflows Q30's ±2.
  EXPECT_EQ((mul_round<Fixed<2>>(Fixed<2>::from(0.75), Fixed<2>::from(0.75), sat).raw()), 2);
  EXPECT_EQ((mul_round<Fixed<30>>(Fixed<30>::from(1.5), Fixed<30>::from(1.5), sat).raw()), INT32_MAX);
  EXPECT_EQ(sat.count(), 1u);
  EXPECT_EQ((mul_round<Fixed<30>>(Fixed<30>::from(-1.5), Fixed<30>::from(1.5), sat).raw()), INT32_MIN);
  EXPECT_EQ(sat.count(), 2u);
  Rng rng(11);
  for (int i = 0; i < 200'000; ++i) {
    const std::int32_t a = rng.i32_any_scale(), b = rng.i32_any_scale();
    Saturation s2;
    const auto r = mul_round<Fixed<20>>(Fixed<24>::from_raw(a), Fixed<26>::from_raw(b), s2);
    const Narrowed ref = narrow_reference(static_cast<i128>(a) * b, 30);
    ASSERT_EQ(r.raw(), ref.raw) << a << " * " << b;
    ASSERT_EQ(s2.count(), ref.saturated ? 1u : 0u);
  }
}

TEST(MulHighRound, IsNarrowOfTheProductAndNeverSaturates) {
  // The int32 edges: (−2^31)² = 2^62 rounds to 2^30, and every other product's high word fits too.
  const std::int32_t edges[] = {0, 1, -1, 2, -2, INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1, 1 << 30, -(1 << 30)};
  Rng rng(12);
  for (int i = 0; i < 200'121; ++i) {
    const std::int32_t a = i < 121 ? edges[i % 11] : rng.i32_any_scale();
    const std::int32_t b = i < 121 ? edges[i / 11] : rng.i32_any_scale();
    const Narrowed ref = narrow_reference(static_cast<i128>(a) * b, 32);
    ASSERT_FALSE(ref.saturated) << a << " * " << b;
    ASSERT_EQ((mul_high_round<Fixed<22>>(Fixed<24>::from_raw(a), Fixed<30>::from_raw(b)).raw()), ref.raw) << a << " * " << b;
    Saturation sat;
    ASSERT_EQ((mul_high_round<Fixed<22>>(Fixed<24>::from_raw(a), Fixed<30>::from_raw(b)).raw()),
              (narrow<Fixed<22>>(Fixed<24>::from_raw(a) * Fixed<30>::from_raw(b), sat).raw()));
    ASSERT_FALSE(sat.any());
    // The accumulating form adds the same rounded word, wrapping as uint32.
    const std::int32_t c = static_cast<std::int32_t>(rng.i32_any_scale());
    const auto wrapped = static_cast<std::int32_t>(static_cast<std::uint32_t>(c) + static_cast<std::uint32_t>(ref.raw));
    ASSERT_EQ(detail::mla_q31_high_round(c, a, b), wrapped) << c << " + " << a << " * " << b;
  }
}

// mul_round<R>(a, b) against narrow<R>(a * b): value and count, with a on both sides of the
// pre-scaling bound 2^(31−k) (k = 32 − s) and at any scale, s = Fa + Fb − R's format.
template <int R, int A, int B>
void mul_round_suite() {
  constexpr int k = 32 - (A + B - R);
  const std::int32_t bound = std::int32_t{1} << (31 - k);
  const std::int32_t edges[] = {0, 1, -1, bound - 1, -bound, bound, -bound - 1, INT32_MAX, INT32_MIN};
  Rng rng(R * 10000 + A * 100 + B);
  for (int i = 0; i < 200'000; ++i) {
    const std::int32_t a = i < 900 ? edges[i % 9] : rng.i32_any_scale();
    const std::int32_t b = i < 900 ? (i / 9 % 2 ? INT32_MIN : INT32_MAX) >> (i / 18 % 50 % 32) : rng.i32_any_scale();
    Saturation s1, s2;
    const auto fa = Fixed<A>::from_raw(a);
    const auto fb = Fixed<B>::from_raw(b);
    ASSERT_EQ((mul_round<Fixed<R>>(fa, fb, s1).raw()), (narrow<Fixed<R>>(fa * fb, s2).raw())) << a << " * " << b;
    ASSERT_EQ(s1.count(), s2.count()) << a << " * " << b;
  }
}

TEST(MulRound, IsNarrowOfTheProduct) {
  mul_round_suite<29, 29, 30>();  // k = 2 (Length·Trig → Length)
  mul_round_suite<31, 33, 26>();  // k = 4 (SeamError·Rate → SeamRate)
  mul_round_suite<30, 29, 28>();  // k = 5
  mul_round_suite<0, 31, 0>();    // k = 1
  mul_round_suite<31, 31, 31>();  // k = 31
}

// round(a·2^s / b), ties away from zero, saturating (div's documented rule).
Narrowed div_reference(std::int32_t a, std::int32_t b, int s) {
  if (b == 0) return {a < 0 ? INT32_MIN : INT32_MAX, true};
  const i128 n = static_cast<i128>(a) << s;
  const i128 un = n < 0 ? -n : n, ub = b < 0 ? -static_cast<i128>(b) : b;
  const i128 q = (2 * un + ub) / (2 * ub);
  const i128 r = ((n < 0) != (b < 0)) ? -q : q;
  if (r > INT32_MAX) return {INT32_MAX, true};
  if (r < INT32_MIN) return {INT32_MIN, true};
  return {static_cast<std::int32_t>(r), false};
}

template <int R, int A, int B>
void check_div(std::int32_t a, std::int32_t b) {
  Saturation sat;
  const auto q = div<Fixed<R>>(Fixed<A>::from_raw(a), Fixed<B>::from_raw(b), sat);
  const Narrowed ref = div_reference(a, b, R - A + B);
  ASSERT_EQ(q.raw(), ref.raw) << "div " << a << " / " << b;
  ASSERT_EQ(sat.count(), ref.saturated ? 1u : 0u) << "div " << a << " / " << b;
}

TEST(Div, RoundsHalfAwayFromZeroAndSaturates) {
  const std::int32_t edges[] = {0, 1, -1, 2, -2, 3, -3, 7, INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1};
  for (std::int32_t a : edges) {
    for (std::int32_t b : edges) {
      check_div<30, 30, 30>(a, b);
      check_div<0, 0, 0>(a, b);
      check_div<31, 0, 0>(a, b);  // shift 31, the largest allowed
      check_div<20, 10, 0>(a, b);
    }
  }
  Rng rng(13);
  for (int i = 0; i < 300'000; ++i) {
    const std::int32_t a = rng.i32_any_scale(), b = rng.i32_any_scale();
    check_div<24, 29, 28>(a, b);
    check_div<0, 0, 0>(a, b);
  }
  Saturation sat;
  EXPECT_EQ((div<Fixed<0>>(Fixed<0>::from_raw(-3), Fixed<0>::from_raw(2), sat).raw()), -2);  // −1.5 → −2
  EXPECT_EQ((div<Fixed<0>>(Fixed<0>::from_raw(3), Fixed<0>::from_raw(2), sat).raw()), 2);
  EXPECT_EQ((div<Fixed<0>>(Fixed<0>::from_raw(INT32_MIN), Fixed<0>::from_raw(-1), sat).raw()), INT32_MAX);
  EXPECT_EQ(sat.count(), 1u);
}

TEST(Convert, KeepsUnitRoundsAndSaturates) {
  Saturation sat;
  using Q28m = Fixed<28, unit::Metre>;
  using Q30m = Fixed<30, unit::Metre>;
  using Q20m = Fixed<20, unit::Metre>;
  EXPECT_EQ((convert<Q30m>(Q28m::from(1.5), sat).raw()), 3 << 29);
  EXPECT_EQ((convert<Q30m>(Q28m::from(2.5), sat).raw()), INT32_MAX);  // beyond Q30's ±2
  EXPECT_EQ((convert<Q30m>(Q28m::min(), sat).raw()), INT32_MIN);
  EXPECT_EQ(sat.count(), 2u);
  EXPECT_EQ((convert<Q20m>(Q28m::from_raw(128), sat).raw()), 1);   // half an lsb: up
  EXPECT_EQ((convert<Q20m>(Q28m::from_raw(-128), sat).raw()), 0);  // −half: towards +inf
  EXPECT_EQ((convert<Q20m>(Q28m::from_raw(-129), sat).raw()), -1);
  EXPECT_EQ((convert<Q20m>(Q28m::max(), sat).raw()), 8 << 20);     // 7.99999999 → 8.0 exactly
  EXPECT_EQ(sat.count(), 2u);
  EXPECT_EQ(retag<unit::Radian>(Q28m::from_raw(77)).raw(), 77);
}

TEST(From, RoundsToNearestAtCompileTime) {
  static_assert(Fixed<0>::from(2.5).raw() == 3);
  static_assert(Fixed<0>::from(-2.5).raw() == -3);  // consteval: half away from zero
  static_assert(Fixed<0>::from(-2147483648.4).raw() == INT32_MIN);
  static_assert(Fixed<0>::from(2147483647.4).raw() == INT32_MAX);
  static_assert(Fixed<30>::from(1.0).raw() == 1 << 30);
  static_assert(Fixed<28>::lsb().raw() == 1);
  SUCCEED();
}

}  // namespace
}  // namespace wmm::fx::test
