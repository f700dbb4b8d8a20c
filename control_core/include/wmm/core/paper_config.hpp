#pragma once
// The paper's configuration (control-law.md section 6): gains, adaptation gains and initial
// estimates, T = 10 ms; the pe parameters and robustness options keep their Config defaults.
// The board's boot configuration and the tests' common starting point.
#include "wmm/core/interface.hpp"

namespace wmm::core {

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

}  // namespace wmm::core
