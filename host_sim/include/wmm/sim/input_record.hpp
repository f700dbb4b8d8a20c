#pragma once
// Replay file of a simulated run, in the core's record format (wmm/core/record.hpp, docs/core.md
// "Replay file"): header (magic, version, config word count, tick count), the scenario's core
// Config as raw words, then every tick's quantised Inputs as raw words, all little-endian. The
// core's replay program runs it on host and Cortex-M for the bit-identity test.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "wmm/core/interface.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

class InputRecorder {
 public:
  InputRecorder(const std::string& path, const Scenario& sc);  // writes the header and Config
  void write(const TickInput& in);                             // quantises with quantize_inputs()
  void close();                                                // writes the tick count; throws on failure

 private:
  std::ofstream out_;
  std::string path_;
  std::uint32_t count_ = 0;
};

struct InputRecord {
  core::Config config;
  std::vector<core::Inputs> inputs;
};

// Reads a replay file back (tests, tools); throws std::runtime_error naming the problem.
[[nodiscard]] InputRecord read_input_record(const std::string& path);

}  // namespace wmm::sim
