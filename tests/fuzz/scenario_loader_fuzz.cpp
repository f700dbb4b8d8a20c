// libFuzzer target: the scenario loader (wmm::sim::parse_scenario) on arbitrary text: it either
// returns a scenario that satisfies the schema's checks or throws ScenarioError with a message
// naming the file; any other exception or a crash is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wmm/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wmm::sim::Scenario sc = wmm::sim::parse_scenario(text, "fuzz.json");
    if (!(sc.period > 0) || !(sc.duration > 0) || !std::isfinite(sc.duration)) std::abort();
    if (sc.ticks() == 0) std::abort();
  } catch (const wmm::sim::ScenarioError& e) {
    if (std::string(e.what()).find("fuzz.json") == std::string::npos) std::abort();
  }
  return 0;
}
