#include "wmm/fw/supervisor.hpp"

#include <string_view>

#include "wmm/core/controller.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::fw {

const char* to_string(State s) { return wire::state_name(static_cast<std::uint8_t>(s)); }
constexpr bool names_follow_states() {
  using N = std::string_view;
  const auto name = [](State st) { return N(wire::state_name(static_cast<std::uint8_t>(st))); };
  return name(State::boot) == "boot" && name(State::idle) == "idle" && name(State::armed) == "armed" &&
         name(State::tracking) == "tracking" && name(State::safe_stop) == "safe_stop" && name(State::fault) == "fault";
}
static_assert(names_follow_states(), "wire::state_name lists fw::State's names in its order");

const char* to_string(Cause c) {
  switch (c) {
    case Cause::none: return "none";
    case Cause::sensor_invalid: return "sensor_invalid";
    case Cause::saturation: return "saturation";
    case Cause::singularity: return "singularity";
    case Cause::overrun: return "overrun";
    case Cause::link: return "link";
    case Cause::stop_request: return "stop_request";
    case Cause::seam_range: return "seam_range";
    case Cause::reach: return "reach";
    case Cause::servo: return "servo";
    case Cause::estimate: return "estimate";
  }
  return "?";
}

void Supervisor::enter(State s, Cause c) {
  if (s != state_) ++transitions_;
  state_ = s;
  cause_ = c;
  armed_for_ = 0;
  saturated_run_ = 0;
  singular_run_ = 0;
  seam_run_ = reach_run_ = following_run_ = 0;
}

void Supervisor::reset() {
  state_ = State::boot;
  cause_ = Cause::none;
  armed_for_ = saturated_run_ = singular_run_ = 0;
  seam_run_ = reach_run_ = following_run_ = 0;
  counts_ = {};
  transitions_ = 0;
}

Command Supervisor::begin_tick(const TickStatus& s) {
  if (state_ != State::fault) {
    if (s.overrun_fault) enter(State::fault, Cause::overrun);
    else if (s.link_fault) enter(State::fault, Cause::link);
  }
  if (state_ == State::safe_stop && s.clear_request && !s.stop_request) enter(State::idle);
  // Transitions cascade within one tick, so a valid, configured first tick already tracks.
  if (state_ == State::boot && s.configured) enter(State::idle);
  if (state_ == State::idle && sensors_ok(s)) enter(State::armed);
  if (state_ == State::armed) {
    if (!sensors_ok(s)) {
      enter(State::idle);
    } else if (armed_for_ >= limits_.arm_ticks && (limits_.auto_start || s.start_request)) {
      enter(State::tracking);
    } else if (armed_for_ < UINT16_MAX) {
      ++armed_for_;
    }
  }
  if (state_ == State::tracking) track(s);

  Command c;
  c.step_controller = state_ == State::tracking;
  c.drive = c.step_controller;
  c.torch_on = c.step_controller;
  return c;
}

// Counts a run of bad ticks; true once it exceeds limit.
bool Supervisor::count(std::uint16_t& run, bool bad, std::uint16_t limit) {
  run = bad ? static_cast<std::uint16_t>(run == UINT16_MAX ? run : run + 1u) : 0u;
  return run > limit;
}

void Supervisor::track(const TickStatus& s) {
  constexpr std::uint8_t kSeamBit = 0x01;  // wire::kValidSeam
  const std::uint8_t others = limits_.required_valid & static_cast<std::uint8_t>(~kSeamBit);
  const bool seam_needed = (limits_.required_valid & kSeamBit) != 0u;
  const bool seam_valid = !seam_needed || (s.sensor_valid & kSeamBit) != 0u;
  if (s.stop_request) {
    enter(State::safe_stop, Cause::stop_request);
  } else if ((s.sensor_valid & others) != others) {
    enter(State::safe_stop, Cause::sensor_invalid);  // joints or encoders: no ride-through
  } else if (count(seam_run_, !seam_valid || !s.seam_in_range, limits_.seam_grace_ticks)) {
    enter(State::safe_stop, seam_valid ? Cause::seam_range : Cause::sensor_invalid);
  } else if (count(reach_run_, !s.arm_in_reach, limits_.max_reach_ticks)) {
    enter(State::safe_stop, Cause::reach);
  } else if (count(following_run_, !s.servos_following, limits_.max_following_ticks)) {
    enter(State::safe_stop, Cause::servo);
  }
}

void Supervisor::end_tick(std::uint32_t f, bool estimates_in_bounds) {
  auto bump = [](std::uint32_t& n) {
    if (n != UINT32_MAX) ++n;
  };
  if ((f & core::kFlagSaturated) != 0u) bump(counts_.saturated);
  if ((f & core::kFlagSingularityGuard) != 0u) bump(counts_.singular);
  if ((f & core::kFlagLinkProjected) != 0u) bump(counts_.link_projected);
  if ((f & core::kFlagWheelProjected) != 0u) bump(counts_.wheel_projected);
  if ((f & core::kFlagJointRateLimited) != 0u) bump(counts_.joint_rate_limited);
  if ((f & core::kFlagWheelRateLimited) != 0u) bump(counts_.wheel_rate_limited);
  if (state_ != State::tracking) return;
  // Projections and rate limits are the core doing its job: counted, not acted on. Persistent
  // saturation or singularity means the set-points are no longer the law's: stop.
  const bool saturated = count(saturated_run_, (f & core::kFlagSaturated) != 0u, limits_.max_saturated_ticks);
  const bool singular = count(singular_run_, (f & core::kFlagSingularityGuard) != 0u, limits_.max_singular_ticks);
  if (!estimates_in_bounds) enter(State::safe_stop, Cause::estimate);
  else if (saturated) enter(State::safe_stop, Cause::saturation);
  else if (singular) enter(State::safe_stop, Cause::singularity);
}

}  // namespace wmm::fw
