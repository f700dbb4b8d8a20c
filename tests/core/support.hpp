#pragma once
// Test helpers: the paper's configuration (section 6) and conversions between the core's
// fixed-point structs and the double reference.
#include <cstdint>
#include <random>

#include "reference.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/sim/quantize.hpp"

namespace wmm::core::test {

using sim::to_double;
using sim::to_fixed;

inline Config paper_config(WheelLaw law = WheelLaw::paper) {
  Config c;
  c.period = Period::from(0.01);
  c.k14 = {Gain::from(1.4), Gain::from(1.5), Gain::from(1.7), Gain::from(1.6)};
  c.k5 = CurvatureGain::from(65.0);
  c.k6 = AngleGain::from(1.25);
  c.gamma = {Gamma::from(0.265), Gamma::from(0.1875), Gamma::from(0.1635)};
  c.gamma_p = {GammaP::from(4640.0), GammaP::from(12.4)};
  c.wheel_law = law;
  c.initial.links = {Length::from(0.195), Length::from(0.195), Length::from(0.195)};
  c.initial.a1 = InvLength::from(1.0 / 0.027);
  c.initial.a2 = Ratio::from(0.11 / 0.027);
  return c;
}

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
