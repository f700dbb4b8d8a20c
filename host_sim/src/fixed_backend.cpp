#include "wmm/sim/fixed_backend.hpp"

#include "wmm/sim/core_config.hpp"

namespace wmm::sim {

FixedBackend::FixedBackend(const Scenario& sc) : controller_(core_config(sc)) {}

TickOutput FixedBackend::step(const TickInput& in) { return to_tick_output(controller_.step(quantize_inputs(in))); }

}  // namespace wmm::sim
