// wmm-wire-gen SCENARIO TICKS OUT: writes what a host would send to the firmware — a delimiter,
// the scenario's Config frame, then TICKS SensorFrames (all sensors valid, arm at home) — to
// OUT, for feeding a firmware image under QEMU without a live host (e.g. the link-timeout test).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>
#include <vector>

#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/wire/frame.hpp"

namespace w = wmm::wire;
namespace core = wmm::core;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: wmm-wire-gen SCENARIO TICKS OUT\n");
    return 2;
  }
  try {
    const w::BoardConfig cfg{wmm::sim::core_config(wmm::sim::load_scenario(argv[1])), w::lockstep_limits()};
    const long ticks = std::strtol(argv[2], nullptr, 10);
    std::vector<std::uint8_t> out{0};
    std::uint8_t buf[w::kMaxEncoded];
    std::uint16_t seq = 0;
    auto put = [&](std::size_t n) { out.insert(out.end(), buf, buf + n); };
    put(w::encode_frame(cfg, seq++, buf, sizeof buf));
    for (long i = 0; i < ticks; ++i) {
      w::SensorFrame f;
      f.tick = static_cast<std::uint32_t>(i);
      f.theta = {core::Angle::from(2.356).raw(), core::Angle::from(-1.5708).raw(), core::Angle::from(0.785).raw()};
      f.valid = w::kValidAll;
      f.v_R = core::Speed::from(0.0075).raw();
      put(w::encode_frame(f, seq++, buf, sizeof buf));
    }
    wmm::sim::write_file_atomically(argv[3], std::string_view(reinterpret_cast<const char*>(out.data()), out.size()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmm-wire-gen: %s\n", e.what());
    return 2;
  }
  return 0;
}
