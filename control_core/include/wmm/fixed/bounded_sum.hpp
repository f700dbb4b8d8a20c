#pragma once
// BoundedSum<G, B>: sums of products in a plain int64 whose worst case is known at compile time.
//
// Wide checks every addition and shift for int64 overflow at run time. Most of the tick's
// sums cannot overflow whatever the inputs: their terms are bounded by the operands' formats.
// A BoundedSum<G, B> carries that bound B on |raw| in its type; adding two adds the bounds, and a
// static_assert refuses any sum whose bound reaches 2^63. So these sums need no run-time check,
// and narrow() of the result still checks (and counts) a result outside its format.
//
// Terms are aligned to the sum's G fraction bits: exactly when G is at or above the product's
// format, floored to G (error below 2^-G, e.g. 2e-16 at G = 52) when it is finer.
#include <cstdint>

#include "wmm/fixed/fixed.hpp"

namespace wmm::fx {

inline constexpr std::uint64_t kAnyRaw = std::uint64_t{1} << 31;  // |raw| of any int32
// |raw| of a Q30 sine or cosine (sincos, and the core's angle sums of them): 1.0 plus a few lsb
// of rounding (tests/fixed/bounded_sum_test.cpp, tests/core/laws_test.cpp).
inline constexpr std::uint64_t kTrigRaw = (std::uint64_t{1} << 30) + 16u;

namespace detail {
// Bound arithmetic, saturating at UINT64_MAX (which then fails the static_assert). constexpr, not
// consteval: clang 14 (clang-tidy) rejects consteval calls on template parameters; all uses are
// template arguments, so they are folded at compile time.
constexpr std::uint64_t bound_mul(std::uint64_t a, std::uint64_t b) {
  return (a != 0u && b > UINT64_MAX / a) ? UINT64_MAX : a * b;
}
constexpr std::uint64_t bound_add(std::uint64_t a, std::uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }
constexpr std::uint64_t bound_shift(std::uint64_t a, int s) {
  if (s == 0) return a;
  if (s < 0) return (a >> -s) + 1u;  // floor of a negative raw can be one further from zero
  return a > (UINT64_MAX >> s) ? UINT64_MAX : a << s;
}

template <int S>
constexpr std::int64_t aligned(std::int64_t raw) {
  if constexpr (S >= 0) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(raw) << S);
  } else {
    return raw >> -S;
  }
}
}  // namespace detail

template <int G, std::uint64_t B>
class BoundedSum {
  static_assert(B <= static_cast<std::uint64_t>(INT64_MAX), "this sum can reach 2^63: bound its terms or use Wide");

 public:
  static constexpr int kFrac = G;
  static constexpr std::uint64_t kBound = B;
  [[nodiscard]] static constexpr BoundedSum from_raw(std::int64_t raw) { return BoundedSum(raw); }
  [[nodiscard]] constexpr std::int64_t raw() const { return raw_; }
  [[nodiscard]] constexpr Wide<G> wide() const { return Wide<G>::from_raw(raw_); }

  // The same sum with K fewer fraction bits, floored (error below 2^-(G-K)).
  template <int K>
  [[nodiscard]] constexpr BoundedSum<G - K, detail::bound_shift(B, -K)> coarser() const {
    return BoundedSum<G - K, detail::bound_shift(B, -K)>::from_raw(raw_ >> K);
  }

 private:
  constexpr explicit BoundedSum(std::int64_t raw) : raw_(raw) {}
  std::int64_t raw_;
};

// Wrapping uint64 arithmetic: the static bound shows the exact sum fits, so it is the sum.
template <int G, std::uint64_t B1, std::uint64_t B2>
constexpr BoundedSum<G, detail::bound_add(B1, B2)> operator+(BoundedSum<G, B1> a, BoundedSum<G, B2> b) {
  return BoundedSum<G, detail::bound_add(B1, B2)>::from_raw(
      static_cast<std::int64_t>(static_cast<std::uint64_t>(a.raw()) + static_cast<std::uint64_t>(b.raw())));
}
template <int G, std::uint64_t B1, std::uint64_t B2>
constexpr BoundedSum<G, detail::bound_add(B1, B2)> operator-(BoundedSum<G, B1> a, BoundedSum<G, B2> b) {
  return BoundedSum<G, detail::bound_add(B1, B2)>::from_raw(
      static_cast<std::int64_t>(static_cast<std::uint64_t>(a.raw()) - static_cast<std::uint64_t>(b.raw())));
}

// a·b as a one-term BoundedSum at G fraction bits, with |raw(a)| ≤ Ba and |raw(b)| ≤ Bb (any int32
// unless said): exact where G ≥ Fa + Fb, floored to G (error below 2^-G) where finer.
template <int G, std::uint64_t Ba = kAnyRaw, std::uint64_t Bb = kAnyRaw, int Fa, class Ua, int Fb, class Ub>
constexpr BoundedSum<G, detail::bound_shift(detail::bound_mul(Ba, Bb), G - Fa - Fb)> bounded(Fixed<Fa, Ua> a, Fixed<Fb, Ub> b) {
  constexpr std::uint64_t kB = detail::bound_shift(detail::bound_mul(Ba, Bb), G - Fa - Fb);
  return BoundedSum<G, kB>::from_raw(detail::aligned<G - Fa - Fb>((a * b).raw()));
}

// a as a one-term BoundedSum at G fraction bits (G ≥ its own: exact).
template <int G, std::uint64_t Ba = kAnyRaw, int F, class U>
constexpr BoundedSum<G, detail::bound_shift(Ba, G - F)> bounded(Fixed<F, U> a) {
  static_assert(G >= F, "bounded<G>(x) only adds fraction bits");
  return BoundedSum<G, detail::bound_shift(Ba, G - F)>::from_raw(detail::aligned<G - F>(a.raw()));
}

}  // namespace wmm::fx
