#pragma once
// Test helpers: conversions between the core's
// fixed-point structs and the double reference.
#include <cstdint>
#include <random>

#include "reference.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/core/paper_config.hpp"
#include "wmm/sim/quantize.hpp"

namespace wmm::core::test {

using sim::to_double;
using sim::to_fixed;


// The double reference sees exactly the values the fixed-point words stand for.
inline ref::Gains gains_of(const Config& c) {
  return {to_double(c.k14[0]), to_double(c.k14[1]), to_double(c.k14[2]), to_double(c.k14[3]),
          to_double(c.k5),     to_double(c.k6),
          {to_double(c.gamma[0]), to_double(c.gamma[1]), to_double(c.gamma[2])},
          {to_double(c.gamma_p[0]), to_double(c.gamma_p[1])},
          to_double(c.period)};
}

inline ref::Est est_of(const Estimates& e) {
  return {{to_double(e.links[0]), to_double(e.links[1]), to_double(e.links[2])}, to_double(e.a1), to_double(e.a2)};
}

inline ref::In in_of(const Inputs& i) {
  return {{to_double(i.theta[0]), to_double(i.theta[1]), to_double(i.theta[2])},
          to_double(i.e1), to_double(i.e2), to_double(i.e3), to_double(i.v_R), to_double(i.omega_R)};
}

inline Inputs inputs(std::array<double, 3> th, double e1, double e2, double e3, double vR, double wR) {
  Inputs i;
  for (std::size_t k = 0; k < 3; ++k) i.theta[k] = to_fixed<Angle>(th[k], "theta");
  i.e1 = to_fixed<SeamError>(e1, "e1");
  i.e2 = to_fixed<SeamError>(e2, "e2");
  i.e3 = to_fixed<Angle>(e3, "e3");
  i.v_R = to_fixed<Speed>(vR, "v_R");
  i.omega_R = to_fixed<Rate>(wR, "omega_R");
  return i;
}

constexpr std::array<double, 3> kHome = {3.0 * ref::kPi / 4.0, -ref::kPi / 2.0, ref::kPi / 4.0};

}  // namespace wmm::core::test
