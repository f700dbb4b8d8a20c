#pragma once
// The seam between the simulator and whatever computes the control tick: the double
// reference, the fixed-point core in-process (SIL), or the firmware under QEMU (PIL).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wmm/wire/log.hpp"

namespace wmm::sim {

// What the controller receives at t_k (control-law.md §4), in SI units.
struct TickInput {
  std::uint32_t tick = 0;
  std::array<double, 3> theta{};  // joint angles, rad
  double e1 = 0, e2 = 0, e3 = 0;  // seam error (m, m, rad; e3 wrapped)
  double v_R = 0, omega_R = 0;    // reference speed and turn rate
  // What only the firmware's supervisor sees (sitl, pil); the core-only backends ignore it.
  std::uint8_t valid = 0x07;  // wire::SensorValid bits: seam, joints, encoders
  double tick_cost = 0;       // s the firmware's tick takes (0: nominal); a fault makes it long
  enum class Link : std::uint8_t { ok, corrupt, drop } link = Link::ok;  // this tick's sensor frame
};

// Raw fixed-point words of a tick's outputs, for bit-for-bit comparison (SIL vs PIL, replay).
struct RawOutputs {
  std::array<std::int32_t, 3> theta_dot{};
  std::int32_t v_P = 0, omega_P = 0, omega_rw = 0, omega_lw = 0;
  std::int32_t e4 = 0, e5 = 0, e6 = 0;
  std::array<std::int32_t, 3> links{};  // L̂ used this tick
  std::int32_t a1 = 0, a2 = 0;
  std::uint32_t flags = 0, saturations = 0;
  friend bool operator==(const RawOutputs&, const RawOutputs&) = default;
};

// What the controller answers, in SI units; estimates are those the tick used (before update).
struct TickOutput {
  std::array<double, 3> theta_dot{};
  double v_P = 0, omega_P = 0;
  double omega_rw = 0, omega_lw = 0;
  double e4 = 0, e5 = 0, e6 = 0;
  std::array<double, 3> L_hat{};
  double r_hat = 0, b_hat = 0;
  std::uint32_t flags = 0;           // wmm::core::Flag bits (0 for the double reference)
  std::optional<RawOutputs> raw;     // set by fixed-point backends
  std::uint8_t fw_state = 3;         // supervisor state (tracking for in-process backends; PIL: the firmware's)
  std::uint32_t fw_flags = 0;        // wire::kFw* bits (PIL: the firmware's actuator frame)
  bool answered = true;              // false: the firmware sent no actuator frame this tick
};

// Something the firmware reported (sitl, pil): an ErrorReport or a supervisor state change.
struct FirmwareEvent {
  std::uint32_t tick = 0;
  std::string what;    // "state safe_stop (sensor_invalid)", "error corrupted frames (1 decoder errors)", ...
};

class ControllerBackend {
 public:
  virtual ~ControllerBackend() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  virtual TickOutput step(const TickInput& in) = 0;
  // Identity of the code behind the backend, for log headers (PIL: the firmware's build id).
  [[nodiscard]] virtual std::string build_id() const { return "wmm-sim " + name(); }
  // True if the backend runs the firmware's supervisor (faults that need it are allowed).
  [[nodiscard]] virtual bool has_supervisor() const { return false; }
  // Events since the last call, in order.
  virtual std::vector<FirmwareEvent> take_events() { return {}; }
  // The firmware's own flight-recorder record of the last tick (wire/log.hpp: what its core
  // saw, e.g. a held seam reading), where the backend can see it (sitl); none otherwise.
  [[nodiscard]] virtual std::optional<wire::LogRecord> log_record() const { return std::nullopt; }
  // Why the host cannot write a faithful flight-recorder log of this run (empty: it can), checked
  // before the run starts.
  [[nodiscard]] virtual std::string log_refusal() const { return {}; }
  // What the backend has to say when the run is over (PIL: ticks/s and the firmware's status);
  // printed unless --quiet.
  [[nodiscard]] virtual std::string run_report() const { return {}; }
};

}  // namespace wmm::sim
