#pragma once
// Host-side conversions between SI doubles and the core's fixed-point types. The one place
// a double becomes a fixed-point word at run time; SIL, PIL and replay all go through it, so
// the same double always gives the same word.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "wmm/fixed/fixed.hpp"

namespace wmm::sim {

// Rounds to nearest (ties away from zero); throws std::out_of_range naming `what` when the
// value is not finite or does not fit the format.
template <class T>
T to_fixed(double v, const std::string& what) {
  const double scaled = std::ldexp(v, T::kFrac);
  if (!std::isfinite(scaled) || std::round(scaled) > 2147483647.0 || std::round(scaled) < -2147483648.0) {
    throw std::out_of_range(what + " = " + std::to_string(v) + " does not fit the fixed-point format (±" +
                            std::to_string(std::ldexp(1.0, 31 - T::kFrac)) + ")");
  }
  return T::from_raw(static_cast<std::int32_t>(std::round(scaled)));
}

template <int F, class U>
double to_double(fx::Fixed<F, U> x) {
  return std::ldexp(static_cast<double>(x.raw()), -F);
}

}  // namespace wmm::sim
