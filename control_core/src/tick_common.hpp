#pragma once
// What the tick's equation groups (tick_*.hpp, pe_identifier.cpp) share: WMM_TICK_INLINE, the exact
// promotion up<G> of a Wide or Fixed to more fraction bits (so that products of different formats
// can be summed before their one rounding), and the exact negation of symmetric values.
#include "wmm/fixed/fixed.hpp"

// The tick's equation groups (tick_*.hpp) are forced inline into Controller::step().
#define WMM_TICK_INLINE [[gnu::always_inline]] inline

namespace wmm::core::detail {

template <int G, int F>
[[nodiscard]] constexpr fx::Wide<G> up(fx::Wide<F> w) {
  static_assert(G >= F, "up<G> only adds fraction bits (exact); narrow() rounds");
  return w.template align<G>();
}

template <int G, int F, class U>
[[nodiscard]] constexpr fx::Wide<G> up(fx::Fixed<F, U> x) {
  return up<G>(x.wide());
}

// −x for values that cannot be INT32_MIN (sin, cos, anything symmetric in its format).
template <class T>
[[nodiscard]] constexpr T negated(T x) {
  return T::from_raw(-x.raw());
}

}  // namespace wmm::core::detail
