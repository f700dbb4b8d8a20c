// libFuzzer target: the robot-file loader (wmm::sim::parse_robot) on arbitrary text: it either
// returns a robot whose Config the core accepts or throws ScenarioError with a message naming the
// file; any other exception or a crash is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wmm/sim/robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wmm::sim::Robot r = wmm::sim::parse_robot(text, "fuzz.json");
    if (wmm::core::validate(wmm::sim::core_config(r)) != wmm::core::ConfigError::kOk) std::abort();
  } catch (const wmm::sim::ScenarioError& e) {
    if (std::string(e.what()).find("fuzz.json") == std::string::npos) std::abort();
  }
  return 0;
}
