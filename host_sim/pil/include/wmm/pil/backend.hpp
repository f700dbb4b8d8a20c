#pragma once
// PIL behind the simulator's ControllerBackend: inputs quantised exactly as the SIL fixed
// backend does (sim::quantize_inputs), outputs rebuilt from the firmware's raw words and
// converted like SIL's (sim::to_tick_output), so both backends can be compared bit for bit.
#include <memory>
#include <string>

#include "wmm/pil/fault_events.hpp"
#include "wmm/pil/session.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::pil {

// The image built by the m4 preset, unless a run names another (PIL_DEFAULT_FIRMWARE).
std::string default_firmware();

class PilBackend final : public sim::ControllerBackend {
 public:
  PilBackend(const core::Config& config, const Options& options);
  // A scenario with faults makes a fault run (Options::fault_run): the firmware may stop, and
  // what it reports becomes events. tick_overrun faults need sitl (QEMU's time is host time).
  PilBackend(const sim::Scenario& sc, const Options& options);
  ~PilBackend() override;
  [[nodiscard]] std::string name() const override { return "pil"; }
  sim::TickOutput step(const sim::TickInput& in) override;
  [[nodiscard]] bool has_supervisor() const override { return true; }
  [[nodiscard]] std::string log_refusal() const override {
    return session_.options().fault_run ? "the host cannot see what the image under QEMU used in a fault run; use -c sitl (the same firmware code) for a fault run's log"
                                        : "";
  }
  std::vector<sim::FirmwareEvent> take_events() override { return trace_.take_events(); }
  [[nodiscard]] const Session& session() const { return session_; }

  // "pil: 6001 ticks in 12.3 s = 488 ticks/s; firmware stack 1234 B, worst tick 56 µs".
  [[nodiscard]] std::string report() const;

 private:
  Session session_;
  FirmwareTrace trace_;
};

// Frame ↔ core words (the firmware's view of a tick).
wire::SensorFrame to_sensor_frame(std::uint32_t tick, const core::Inputs& in, std::uint8_t valid = wire::kValidAll);
core::Outputs to_outputs(const wire::ActuatorFrame& f);

// wmm-sim integration: `wmm-sim run SCENARIO --out DIR --pil [--firmware ELF]`. Registers
// the "pil" backend and the options; called by a static initialiser in register.cpp, which
// is compiled into wmm-sim.
void register_with_wmm_sim();

}  // namespace wmm::pil
