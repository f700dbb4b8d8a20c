#pragma once
// Supervisor: decides each tick whether the controller runs and what the actuators may do.
//
//   boot ──configured──▶ idle ──sensors valid──▶ armed ──start (after arm_ticks)──▶ tracking
//                         ▲  ◀──sensor lost──────┘                                    │
//                         └──────── clear ◀── safe_stop ◀── sensor lost, stop, ───────┘
//                                      seam lost or out of range > seam_grace_ticks,
//                                      arm out of reach, servo not following,
//                                      persistent saturation/singularity, estimate out of bounds
//   any state ── overrun fault, link fault ──▶ fault (latched until reset)
//
// Only tracking steps the controller and drives; every other state brakes the wheels, holds
// the servos at their measured position and keeps the torch off.
#include <cstdint>

namespace wmm::fw {

enum class State : std::uint8_t { boot = 0, idle = 1, armed = 2, tracking = 3, safe_stop = 4, fault = 5 };

enum class Cause : std::uint8_t {
  none = 0,
  sensor_invalid = 1,  // a required sensor went invalid while tracking
  saturation = 2,      // the core saturated on more than max_saturated_ticks ticks in a row
  singularity = 3,     // the singularity guard stayed on for more than max_singular_ticks
  overrun = 4,         // the tick monitor declared an overrun fault
  link = 5,            // the host link lost or corrupted frames (PIL) or died
  stop_request = 6,    // an operator stop
  seam_range = 7,      // the seam reading (e1..e3, v_R, ω_R) stayed outside the envelope
  reach = 8,           // the arm stayed outside its operating envelope around home
  servo = 9,           // a servo stayed too far from its set-point (stuck, or rate-limited)
  estimate = 10,       // an estimate (L̂, r̂, b̂) the tick used was outside its physical bounds
};

const char* to_string(State s);
const char* to_string(Cause c);

struct SupervisorLimits {
  std::uint8_t required_valid = 0x07;   // wire::SensorValid bits needed to arm and to track
  std::uint16_t arm_ticks = 0;          // valid ticks in armed before tracking starts
  bool auto_start = true;               // start without an operator request (PIL, bench)
  std::uint16_t max_saturated_ticks = 100;
  std::uint16_t max_singular_ticks = 100;
  // While tracking, a seam reading that is invalid or out of range is ridden through on the
  // last good one for this many ticks (a lost frame must not stop a weld), then safe_stop.
  std::uint16_t seam_grace_ticks = 5;
  std::uint16_t max_reach_ticks = 2;       // ticks out of reach before safe_stop (feedback noise)
  std::uint16_t max_following_ticks = 10;  // ticks of servo following error before safe_stop
  friend constexpr bool operator==(const SupervisorLimits&, const SupervisorLimits&) = default;
};

// What the tick knows before running the controller.
struct TickStatus {
  bool configured = false;
  std::uint8_t sensor_valid = 0;  // wire::SensorValid bits
  bool start_request = false;
  bool stop_request = false;
  bool clear_request = false;    // leave safe_stop once the cause is gone
  bool overrun_fault = false;
  bool link_fault = false;
  bool seam_in_range = true;    // e1..e3, v_R, ω_R inside the envelope (fw::seam_in_envelope)
  bool arm_in_reach = true;     // every |θi − θi*| inside the envelope (fw::arm_in_envelope)
  bool servos_following = true;  // every |θ_d,i − θi| below the following limit
};

// What the actuators are allowed to do this tick.
struct Command {
  bool step_controller = false;
  bool drive = false;  // apply the controller's set-points; else brake and hold
  bool torch_on = false;
};

struct FlagCounts {
  std::uint32_t saturated = 0, singular = 0, link_projected = 0, wheel_projected = 0;
  std::uint32_t joint_rate_limited = 0, wheel_rate_limited = 0;
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorLimits& limits = {}) : limits_(limits) {}

  // Before the controller: runs the transitions and says what this tick may do.
  Command begin_tick(const TickStatus& s);
  // After the controller ran (only when begin_tick allowed it): acts on Outputs::flags and on
  // whether the estimates the tick used were inside their bounds (fw::estimates_in_envelope).
  void end_tick(std::uint32_t core_flags, bool estimates_in_bounds = true);
  void reset();
  // New limits (a new config, never while tracking); the state and its runs stay.
  void set_limits(const SupervisorLimits& limits) { limits_ = limits; }
  [[nodiscard]] const SupervisorLimits& limits() const { return limits_; }

  [[nodiscard]] State state() const { return state_; }
  [[nodiscard]] Cause cause() const { return cause_; }
  [[nodiscard]] const FlagCounts& flag_counts() const { return counts_; }
  [[nodiscard]] std::uint32_t transitions() const { return transitions_; }
  // True while tracking rides through a bad seam reading (the app holds the last good one).
  [[nodiscard]] bool riding_through() const { return seam_run_ != 0u; }

 private:
  void enter(State s, Cause c = Cause::none);
  [[nodiscard]] bool sensors_ok(const TickStatus& s) const {
    return (s.sensor_valid & limits_.required_valid) == limits_.required_valid && s.seam_in_range;
  }
  void track(const TickStatus& s);
  static bool count(std::uint16_t& run, bool bad, std::uint16_t limit);

  SupervisorLimits limits_;
  State state_ = State::boot;
  Cause cause_ = Cause::none;
  std::uint16_t armed_for_ = 0;
  std::uint16_t saturated_run_ = 0;
  std::uint16_t singular_run_ = 0;
  std::uint16_t seam_run_ = 0, reach_run_ = 0, following_run_ = 0;
  FlagCounts counts_{};
  std::uint32_t transitions_ = 0;
};

}  // namespace wmm::fw
