#pragma once
// The Config frame's limits (wire::BoardLimits) as the supervisor, the input checks and the
// wheel loops take them.
#include "wmm/core/controller.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/fw/wheel_pi.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::fw {

constexpr SupervisorLimits supervisor_limits(const wire::BoardLimits& b) {
  SupervisorLimits l;
  l.arm_ticks = b.arm_ticks;
  l.auto_start = b.auto_start;
  l.max_saturated_ticks = b.max_saturated_ticks;
  l.max_singular_ticks = b.max_singular_ticks;
  l.seam_grace_ticks = b.seam_ride_through_ticks;
  l.max_reach_ticks = b.max_reach_ticks;
  l.max_following_ticks = b.max_following_ticks;
  return l;
}

// The set-point threshold in rad/s from its core::WheelRate word (the wheel loop runs in float).
inline EncoderChecks encoder_checks(const wire::BoardLimits& b) {
  EncoderChecks e;
  e.max_step_counts = b.encoder_glitch_counts;
  e.glitch_fault_after = b.encoder_glitch_periods;
  e.stuck_periods = b.encoder_stuck_periods;
  e.stuck_min_speed = static_cast<float>(b.encoder_stuck_min_speed.raw()) /
                      static_cast<float>(std::int32_t{1} << core::WheelRate::kFrac);
  return e;
}

// The report refusing a Config frame (code none: accepted): the core's checks, then the limits'.
inline wire::ErrorReport config_refusal(const wire::BoardConfig& c) {
  const core::ConfigError core_error = core::validate(c.core);
  if (core_error != core::ConfigError::kOk) {
    return {wire::ErrorCode::bad_config, 0, 0, static_cast<std::uint32_t>(core_error)};
  }
  const wire::LimitsError limits_error = wire::validate(c.limits);
  if (limits_error != wire::LimitsError::kOk) {
    return {wire::ErrorCode::bad_limits, 0, 0, static_cast<std::uint32_t>(limits_error)};
  }
  return {};
}

// Lockstep images (PIL, SITL) run the supervisor with its own defaults: the host sends them.
static_assert(supervisor_limits(wire::lockstep_limits()) == SupervisorLimits{});

}  // namespace wmm::fw
