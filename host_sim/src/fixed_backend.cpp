#include "wmm/sim/fixed_backend.hpp"

#include <stdexcept>

#include "wmm/sim/core_config.hpp"

namespace wmm::sim {

FixedBackend::FixedBackend(const Scenario& sc) : controller_(core_config(sc)) {
  if (controller_.config_error() != core::ConfigError::kOk) {
    throw std::invalid_argument(sc.file + ": the fixed-point core refuses this scenario: " +
                                core::config_field_name(controller_.config_error()));
  }
}

TickOutput FixedBackend::step(const TickInput& in) { return to_tick_output(controller_.step(quantize_inputs(in))); }

}  // namespace wmm::sim
