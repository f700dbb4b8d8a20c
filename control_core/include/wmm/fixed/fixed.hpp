#pragma once
// Signed fixed-point numbers as types: Fixed<F, Unit> stores value·2^F in an int32.
//
// Rules that keep the arithmetic honest:
// - Exact operations (+, -, * and negation) widen into Wide<F>, an int64 accumulator, so a
//   sum of products is rounded once. Nothing in Wide rounds; overflow of its int64 (only
//   possible for absurd chains) sets a sticky flag instead of wrapping.
// - narrow<R>(wide, sat) is the one place a value is rounded (to nearest, ties towards +inf)
//   and the one place it can saturate; every saturation is counted in `sat`.
// - Formats and units are part of the type: a Length and an Angle never add by accident;
//   changing either is an explicit narrow/convert (format) or retag (unit).
// - from() is consteval: doubles exist only at compile time (constants, test vectors).
#include <compare>
#include <cstdint>
#include <type_traits>

#include "wmm/fixed/units.hpp"

namespace wmm::fx {

// Counts saturations; the controller exposes its counter as an output flag.
class Saturation {
 public:
  constexpr void note() { if (count_ != UINT32_MAX) ++count_; }
  [[nodiscard]] constexpr std::uint32_t count() const { return count_; }
  [[nodiscard]] constexpr bool any() const { return count_ != 0; }
  constexpr void clear() { count_ = 0; }

 private:
  std::uint32_t count_ = 0;
};

template <int F>
class Wide;

namespace detail {
// Not constexpr: reaching it during constant evaluation makes the program ill-formed.
void value_out_of_range_for_fixed_format();
}  // namespace detail

template <int F, class U = unit::One>
class Fixed {
 public:
  static_assert(F >= 0 && F <= 62, "fraction bits out of range");
  static constexpr int kFrac = F;
  using Unit = U;

  constexpr Fixed() = default;
  [[nodiscard]] static constexpr Fixed from_raw(std::int32_t raw) { return Fixed(raw); }

  // Compile-time construction only: rounds to nearest, refuses values outside the format.
  [[nodiscard]] static consteval Fixed from(double v) {
    double scaled = v;
    for (int i = 0; i < F; ++i) scaled *= 2.0;
    scaled += (scaled >= 0.0) ? 0.5 : -0.5;
    if (scaled >= 2147483648.0 || scaled <= -2147483649.0) {
      detail::value_out_of_range_for_fixed_format();
    }
    return Fixed(static_cast<std::int32_t>(scaled));
  }

  [[nodiscard]] static constexpr Fixed max() { return Fixed(INT32_MAX); }
  [[nodiscard]] static constexpr Fixed min() { return Fixed(INT32_MIN); }
  [[nodiscard]] static constexpr Fixed zero() { return Fixed(0); }
  // The value one unit of the last place stands for, as Fixed::from(2^-F) would give.
  [[nodiscard]] static constexpr Fixed lsb() { return Fixed(1); }

  [[nodiscard]] constexpr std::int32_t raw() const { return raw_; }
  [[nodiscard]] constexpr Wide<F> wide() const;

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr auto operator<=>(Fixed a, Fixed b) { return a.raw_ <=> b.raw_; }

 private:
  constexpr explicit Fixed(std::int32_t raw) : raw_(raw) {}
  std::int32_t raw_ = 0;
};

// Exact int64 intermediate with F fraction bits; see the rules at the top.
template <int F>
class Wide {
 public:
  static constexpr int kFrac = F;

  constexpr Wide() = default;
  [[nodiscard]] static constexpr Wide from_raw(std::int64_t raw, bool overflow = false) {
    return Wide(raw, overflow);
  }
  [[nodiscard]] constexpr std::int64_t raw() const { return raw_; }
  [[nodiscard]] constexpr bool overflow() const { return overflow_; }

  // Same value with G fraction bits; going down rounds to nearest, going up is exact.
  template <int G>
  [[nodiscard]] constexpr Wide<G> align() const {
    if constexpr (G >= F) {
      constexpr int s = G - F;
      static_assert(s < 63);
      const bool ovf = raw_ > (INT64_MAX >> s) || raw_ < (INT64_MIN >> s);
      const std::int64_t r = ovf ? (raw_ < 0 ? INT64_MIN : INT64_MAX)
                                 : static_cast<std::int64_t>(static_cast<std::uint64_t>(raw_) << s);
      return Wide<G>::from_raw(r, overflow_ || ovf);
    } else {
      constexpr int s = F - G;
      static_assert(s < 63);
      // floor(raw / 2^s) plus the first dropped bit: round half up without an overflowing add.
      const std::int64_t r = (raw_ >> s) + ((raw_ >> (s - 1)) & 1);
      return Wide<G>::from_raw(r, overflow_);
    }
  }

  friend constexpr Wide operator+(Wide a, Wide b) {
    std::int64_t r = 0;
    const bool ovf = __builtin_add_overflow(a.raw_, b.raw_, &r);
    return Wide(ovf ? (a.raw_ < 0 ? INT64_MIN : INT64_MAX) : r, a.overflow_ || b.overflow_ || ovf);
  }
  friend constexpr Wide operator-(Wide a, Wide b) {
    std::int64_t r = 0;
    const bool ovf = __builtin_sub_overflow(a.raw_, b.raw_, &r);
    return Wide(ovf ? (a.raw_ < 0 ? INT64_MIN : INT64_MAX) : r, a.overflow_ || b.overflow_ || ovf);
  }
  friend constexpr Wide operator-(Wide a) { return Wide() - a; }
  friend constexpr auto operator<=>(Wide a, Wide b) { return a.raw_ <=> b.raw_; }
  friend constexpr bool operator==(Wide a, Wide b) { return a.raw_ == b.raw_; }

 private:
  constexpr Wide(std::int64_t raw, bool overflow) : raw_(raw), overflow_(overflow) {}
  std::int64_t raw_ = 0;
  bool overflow_ = false;
};

template <int F, class U>
constexpr Wide<F> Fixed<F, U>::wide() const {
  return Wide<F>::from_raw(raw_);
}

// --- exact operations -------------------------------------------------------------------

template <int F, class U>
constexpr Wide<F> operator+(Fixed<F, U> a, Fixed<F, U> b) {
  return a.wide() + b.wide();
}
template <int F, class U>
constexpr Wide<F> operator-(Fixed<F, U> a, Fixed<F, U> b) {
  return a.wide() - b.wide();
}
template <int F, class U>
constexpr Wide<F> operator-(Fixed<F, U> a) {
  return -a.wide();
}
template <int F, class U>
constexpr Wide<F> operator+(Wide<F> a, Fixed<F, U> b) {
  return a + b.wide();
}
template <int F, class U>
constexpr Wide<F> operator-(Wide<F> a, Fixed<F, U> b) {
  return a - b.wide();
}
namespace detail {
// a·b, the full 64-bit product of two raw words: exact for any int32 a, b (|a·b| ≤ 2^62).
constexpr std::int64_t mul_q31_full(std::int32_t a, std::int32_t b) { return std::int64_t{a} * std::int64_t{b}; }
}  // namespace detail

// a·b in Wide<Fa + Fb>: exact for any operands (the full product of the raws, mul_q31_full). The
// empty asm (no instruction, same value) is a code-generation aid (docs/benchmarks.md).
template <int Fa, class Ua, int Fb, class Ub>
constexpr Wide<Fa + Fb> operator*(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b) {
  std::int32_t x = a.raw(), y = b.raw();
  if (!std::is_constant_evaluated()) __asm__("" : "+r"(x), "+r"(y));
  return Wide<Fa + Fb>::from_raw(detail::mul_q31_full(x, y));
}

namespace detail {
// The same full product of two Fixed values' raws, as a raw int64 (no empty asm: for sums of
// products whose operands need no hiding, it saves a register copy per reused operand).
template <int Fa, class Ua, int Fb, class Ub>
constexpr std::int64_t mul_q31_full(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b) {
  return std::int64_t{a.raw()} * b.raw();
}
}  // namespace detail

// --- high-word products -----------------------------------------------------------------

namespace detail {
// round(a·b·2^-32), ties towards +inf: the rounded high word of the full product, for any int32
// a, b; always fits an int32 (|a·b| ≤ 2^62); error ≤ 0.5 lsb of the result. One SMMULR where the
// core has the DSP extension (the M4), else SMULL and a carry.
constexpr std::int32_t mul_q31_high_round(std::int32_t a, std::int32_t b) {
#if defined(__ARM_FEATURE_DSP)
  if (!std::is_constant_evaluated()) {
    std::int32_t r = 0;
    __asm__("smmulr %0, %1, %2" : "=r"(r) : "r"(a), "r"(b));
    return r;
  }
#endif
  // (p + 2^31) >> 32 is the high word plus bit 31 of the low one: SMULL and one shifted ADD.
  const std::int64_t p = std::int64_t{a} * std::int64_t{b};
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(p >> 32) + (static_cast<std::uint32_t>(p) >> 31));
}
// acc + round(a·b·2^-32) (mul_q31_high_round, error ≤ 0.5 lsb), wrapping as int32: the caller
// rules overflow out. One SMMLAR on the M4.
constexpr std::int32_t mla_q31_high_round(std::int32_t acc, std::int32_t a, std::int32_t b) {
#if defined(__ARM_FEATURE_DSP)
  if (!std::is_constant_evaluated()) {
    std::int32_t r = 0;
    __asm__("smmlar %0, %1, %2, %3" : "=r"(r) : "r"(a), "r"(b), "r"(acc));
    return r;
  }
#endif
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(acc) +
                                   static_cast<std::uint32_t>(mul_q31_high_round(a, b)));
}
}  // namespace detail

// a·b rounded (to nearest, ties towards +inf; error ≤ 0.5 lsb) into R, whose format must be
// exactly Fa + Fb − 32 (the product's high word): the same value as narrow<R>(a * b), for any
// operands, and never out of range (no saturation path).
template <class R, int Fa, class Ua, int Fb, class Ub>
[[nodiscard]] constexpr R mul_high_round(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b) {
  static_assert(R::kFrac == Fa + Fb - 32, "mul_high_round: R's format must be the product's high word");
  return R::from_raw(detail::mul_q31_high_round(a.raw(), b.raw()));
}

// a·b rounded into R (ties towards +inf; error ≤ 0.5 lsb), for |a| < 2^(31−k), k = 32 − (Fa + Fb −
// R's format) in [1, 31]: a·2^k is then exact and the result is the rounded high word of a·2^k·b
// (mul_q31_high_round), inside R. The caller shows the bound on a; the same value as
// narrow<R>(a * b) there, with no range test and no saturation path.
template <class R, int Fa, class Ua, int Fb, class Ub>
[[nodiscard]] constexpr R mul_round_in_range(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b) {
  constexpr int k = 32 - (Fa + Fb - R::kFrac);
  static_assert(k >= 1 && k <= 31, "mul_round_in_range rounds off 1..31 fraction bits");
  return mul_high_round<R>(Fixed<Fa + k, Ua>::from_raw(a.raw() * (std::int32_t{1} << k)), b);
}

// --- rounding and saturation -------------------------------------------------------------

namespace detail {
// (raw + 2^(S−1)) >> S, narrow's rounding (to nearest, ties up) of a raw by S bits, 1 <= S <= 31.
// The sum is formed unsigned: it wraps only for raw > INT64_MAX − 2^(S−1), and then the shifted
// value is below −2^31, so a range test sees it out of range like any other.
template <int S>
constexpr std::int64_t round_off(std::int64_t raw) {
  static_assert(S >= 1 && S <= 31, "round_off rounds off 1..31 fraction bits");
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(raw) + (std::uint64_t{1} << (S - 1))) >> S;
}
}  // namespace detail

// Rounds a Wide into the format of R; saturates (and counts it) when out of range.
template <class R, int F>
[[nodiscard]] constexpr R narrow(Wide<F> w, Saturation& sat) {
  if constexpr (F - R::kFrac >= 1 && F - R::kFrac <= 31) {
    // Same result as the align<R::kFrac>() path below, in fewer steps: raw + half, then one shift
    // (round_off); where that sum wraps the value saturates towards the sign of raw, as it should.
    const std::int64_t r = detail::round_off<F - R::kFrac>(w.raw());
    if (w.overflow() || static_cast<std::int64_t>(static_cast<std::int32_t>(r)) != r) {
      sat.note();
      return (w.raw() < 0) ? R::min() : R::max();
    }
    return R::from_raw(static_cast<std::int32_t>(r));
  } else {
    const Wide<R::kFrac> a = w.template align<R::kFrac>();
    // In range iff the int64 is the sign extension of its low word (one compare on 32-bit cores).
    if (a.overflow() || static_cast<std::int64_t>(static_cast<std::int32_t>(a.raw())) != a.raw()) {
      sat.note();
      return (a.raw() < 0) ? R::min() : R::max();
    }
    return R::from_raw(static_cast<std::int32_t>(a.raw()));
  }
}

// narrow<R>(w, sat) into r, and whether it saturated (for callers that must react to it, e.g. an
// accumulator held at its estimate's bound): the in-range path is narrow()'s, the other calls it.
template <class R, int F>
[[nodiscard]] constexpr bool narrow_to(Wide<F> w, R& r, Saturation& sat) {
  const std::int64_t q = detail::round_off<F - R::kFrac>(w.raw());
  const bool saturated = w.overflow() || static_cast<std::int64_t>(static_cast<std::int32_t>(q)) != q;
  r = saturated ? narrow<R>(w, sat) : R::from_raw(static_cast<std::int32_t>(q));
  return saturated;
}

// a + b and a − b in their own format, as narrow(a + b) would give them (saturating towards
// the sign of the exact result, counted) in 32-bit operations.
template <int F, class U>
[[nodiscard]] constexpr Fixed<F, U> add(Fixed<F, U> a, Fixed<F, U> b, Saturation& sat) {
  std::int32_t r = 0;
  if (__builtin_add_overflow(a.raw(), b.raw(), &r)) {
    sat.note();
    return a.raw() < 0 ? Fixed<F, U>::min() : Fixed<F, U>::max();
  }
  return Fixed<F, U>::from_raw(r);
}
template <int F, class U>
[[nodiscard]] constexpr Fixed<F, U> sub(Fixed<F, U> a, Fixed<F, U> b, Saturation& sat) {
  std::int32_t r = 0;
  if (__builtin_sub_overflow(a.raw(), b.raw(), &r)) {
    sat.note();
    return a.raw() < 0 ? Fixed<F, U>::min() : Fixed<F, U>::max();
  }
  return Fixed<F, U>::from_raw(r);
}

// Same unit, another format (and any unit, if the caller says so with retag below).
template <class R, int F, class U>
[[nodiscard]] constexpr R convert(Fixed<F, U> x, Saturation& sat) {
  static_assert(std::is_same_v<typename R::Unit, U>, "convert keeps the unit; use retag to change it");
  return narrow<R>(x.wide(), sat);
}

// Reinterprets a value as another unit with the same format (a deliberate change of meaning).
template <class NewUnit, int F, class U>
[[nodiscard]] constexpr Fixed<F, NewUnit> retag(Fixed<F, U> x) {
  return Fixed<F, NewUnit>::from_raw(x.raw());
}

// a·b rounded into R (to nearest, ties towards +inf; error ≤ 0.5 lsb), any formats and operands;
// a result outside R saturates (counted in sat): the value and count of narrow<R>(a * b). Where
// k = 32 − (Fa + Fb − R's format) is in [1, 31] and |a| < 2^(31−k), a·2^k is exact and the
// product's rounded high word is the result (as mul_round_in_range): SMMULR on the M4 after a
// range test, instead of a 64-bit round, shift and range check. An ARM core without SMMULR (the
// M3) gains nothing by it and takes narrow() directly, as do other formats.
template <class R, int Fa, class Ua, int Fb, class Ub>
[[nodiscard]] constexpr R mul_round(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b, Saturation& sat) {
#if !defined(__arm__) || defined(__ARM_FEATURE_DSP)
  constexpr int k = 32 - (Fa + Fb - R::kFrac);
  if constexpr (k >= 1 && k <= 31) {
    constexpr std::uint32_t half = std::uint32_t{1} << (31 - k);
    const auto ua = static_cast<std::uint32_t>(a.raw());
    if (ua + half < 2u * half) return R::from_raw(detail::mul_q31_high_round(static_cast<std::int32_t>(ua << k), b.raw()));
  }
#endif
  return narrow<R>(a * b, sat);
}

// Quotient a/b rounded to nearest in the format of R. Division by zero saturates (counted).
// Needs R::kFrac - Fa + Fb in [0, 31] so that the shifted dividend fits an int64.
template <class R, int Fa, class Ua, int Fb, class Ub>
[[nodiscard]] constexpr R div(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b, Saturation& sat) {
  constexpr int s = R::kFrac - Fa + Fb;
  static_assert(s >= 0 && s <= 31, "choose formats so that the dividend shift is 0..31");
  if (b.raw() == 0) {
    sat.note();
    return a.raw() < 0 ? R::min() : R::max();
  }
  const std::int64_t n = std::int64_t{a.raw()} * (std::int64_t{1} << s);
  const std::int64_t d = b.raw();
  // Round half away from zero on the magnitudes, then restore the sign.
  const std::uint64_t un = n < 0 ? ~static_cast<std::uint64_t>(n) + 1u : static_cast<std::uint64_t>(n);
  const std::uint64_t ud = d < 0 ? ~static_cast<std::uint64_t>(d) + 1u : static_cast<std::uint64_t>(d);
  // cppcheck-suppress zerodivcond ; ud != 0: b.raw() == 0 returned above (cppcheck loses it through raw())
  const std::uint64_t q = (un + ud / 2u) / ud;
  const bool negative = (n < 0) != (d < 0);
  if (q > (negative ? std::uint64_t{1} << 31 : std::uint64_t{INT32_MAX})) {
    sat.note();
    return negative ? R::min() : R::max();
  }
  const std::int64_t sq = negative ? -static_cast<std::int64_t>(q) : static_cast<std::int64_t>(q);
  return R::from_raw(static_cast<std::int32_t>(sq));
}

}  // namespace wmm::fx
