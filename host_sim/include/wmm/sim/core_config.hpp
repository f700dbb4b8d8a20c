#pragma once
// The bridge from simulator doubles to the fixed-point core's words: a core Config built from
// a scenario, and one tick's inputs quantised. SIL (fixed backend), PIL and input recording
// all use these, so every path feeds the core the same words. Throws std::out_of_range (from
// to_fixed) naming the quantity when a value does not fit its format.
#include "wmm/core/controller.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

[[nodiscard]] core::Config core_config(const Scenario& sc);

[[nodiscard]] core::Inputs quantize_inputs(const TickInput& in);

// Outputs back to SI units, raw words kept in TickOutput::raw.
[[nodiscard]] TickOutput to_tick_output(const core::Outputs& out);

}  // namespace wmm::sim
