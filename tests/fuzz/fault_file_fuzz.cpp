// libFuzzer target: the fault-file loader (wmm::sim::parse_faults, wmm-faults/1) on arbitrary
// text, against the paper scenario with the wheel model (so encoder faults are allowed): it
// either returns faults inside the loader's bounds or throws ScenarioError naming the file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wmm/sim/scenario.hpp"

namespace {

const wmm::sim::Scenario& scenario() {
  static const wmm::sim::Scenario sc = wmm::sim::parse_scenario(R"({
    "schema": "wmm-scenario/2", "name": "fuzz", "duration_s": 1.0, "control_period_s": 0.01,
    "plant": {"link_lengths_m": [0.2, 0.2, 0.2], "wheel_radius_m": 0.025, "half_wheelbase_m": 0.1},
    "initial": {"joints_deg": [135, -90, 45], "torch": {"x_m": 0.275, "y_m": 0.395, "heading_deg": -15}},
    "seam": {"start_offset": {"x_m": 0.005, "y_m": 0.005, "heading_deg": 15}, "speed_mps": 0.0075,
             "segments": [{"line": {"length_m": 1.0}}]},
    "gains": {"k": [1.4, 1.5, 1.7, 1.6, 65, 1.25]},
    "adaptation": {"gamma": [0.265, 0.1875, 0.1635], "gamma_p": [4640, 12.4]},
    "estimates": {"link_lengths_m": [0.195, 0.195, 0.195], "wheel_radius_m": 0.027, "half_wheelbase_m": 0.11},
    "models": {"wheels": {"time_constant_s": 0.02}}})", "seed.json");
  return sc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const wmm::sim::Fault& f : wmm::sim::parse_faults(text, "fuzz.json", scenario())) {
      if (!(f.start >= 0) || !std::isfinite(f.start) || !(f.end > f.start)) std::abort();
      if (f.joint > 2 || f.wheel < -1 || f.wheel > 1 || !std::isfinite(f.value)) std::abort();
      if (std::abs(f.v_R) >= 8 || std::abs(f.omega_R) >= 32) std::abort();  // NaN (unchanged) passes
    }
  } catch (const wmm::sim::ScenarioError& e) {
    if (std::string(e.what()).find("fuzz.json") == std::string::npos) std::abort();
  }
  return 0;
}
