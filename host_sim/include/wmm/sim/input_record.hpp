#pragma once
// Binary record of the quantised controller inputs of every tick, for replaying a run on
// the target (ARM bit-identity test). Layout (all little-endian):
//   header: 8 bytes magic "WMMINP1\0", uint32 record count, uint32 record size (32)
//   record: int32 raw words theta1, theta2, theta3, e1, e2, e3, v_R, omega_R (core::Inputs order)
// PROVISIONAL until docs/core.md (branch core) defines the layout; then this follows it.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "wmm/core/interface.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

inline constexpr char kInputRecordMagic[8] = {'W', 'M', 'M', 'I', 'N', 'P', '1', '\0'};
inline constexpr std::uint32_t kInputRecordSize = 32;

class InputRecorder {
 public:
  InputRecorder(const std::string& path, const Scenario& sc);
  void write(const TickInput& in);  // quantises with quantize_inputs()
  void close();                     // writes the count; throws on a write failure

 private:
  std::ofstream out_;
  std::string path_;
  std::uint32_t count_ = 0;
};

// Reads a record file back (for tests and replay tools); throws std::runtime_error.
[[nodiscard]] std::vector<core::Inputs> read_input_record(const std::string& path);

}  // namespace wmm::sim
