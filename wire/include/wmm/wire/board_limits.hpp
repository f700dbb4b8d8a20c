#pragma once
// The supervisor's limits and the wheel loops' encoder checks as the Config frame carries them
// (a robot file's "supervisor" block, docs/robot.md). The defaults are the board image's; the
// board refuses a Config whose limits validate() rejects, naming the field (ErrorCode::bad_limits).
#include <cstdint>

#include "wmm/core/envelope.hpp"
#include "wmm/core/types.hpp"

namespace wmm::wire {

struct BoardLimits {
  bool auto_start = false;                    // track without an operator start
  std::uint16_t arm_ticks = 50;               // valid ticks in armed before tracking may start
  std::uint16_t seam_ride_through_ticks = 5;  // bad seam readings ridden through on the last good one
  core::Angle reach_limit = core::envelope::kJointOffset;  // |θi − θi*| beyond which the arm is out of reach
  std::uint16_t max_reach_ticks = 2;          // ticks out of reach before safe_stop
  core::Angle following_limit = core::Angle::from(0.02);  // |θd,i − θi| beyond which a servo is not following
  std::uint16_t max_following_ticks = 10;     // ticks not following before safe_stop
  std::uint16_t max_saturated_ticks = 100;    // saturated ticks in a row before safe_stop
  std::uint16_t max_singular_ticks = 100;     // singularity-guard ticks in a row before safe_stop
  std::int32_t encoder_glitch_counts = 64;    // counts in one inner period above which a sample is a glitch
  std::uint16_t encoder_glitch_periods = 3;   // glitches in a row that make an encoder fault
  std::uint16_t encoder_stuck_periods = 500;  // inner periods without a count (while driven) that make one
  core::WheelRate encoder_stuck_min_speed = core::WheelRate::from(0.05);  // set-point below which silence is not stuck
  friend constexpr bool operator==(const BoardLimits&, const BoardLimits&) = default;
};

// What the frame's supervisor and input checks run with in lockstep (PIL, SITL): the scenario
// starts at tick 0, so no operator start and no arming delay.
constexpr BoardLimits lockstep_limits() {
  BoardLimits l;
  l.auto_start = true;
  l.arm_ticks = 0;
  return l;
}

// The first field validate() refuses (the detail of ErrorCode::bad_limits).
enum class LimitsError : std::uint8_t {
  kOk = 0,
  kReachLimit = 1,            // not in (0, envelope::kJointOffset]: outside it the core's formats no longer hold
  kFollowingLimit = 2,        // not in (0, envelope::kJointOffset]
  kEncoderGlitchCounts = 3,   // < 1
  kEncoderGlitchPeriods = 4,  // < 1
  kEncoderStuckPeriods = 5,   // < 1
  kEncoderStuckMinSpeed = 6,  // <= 0
  kSwitches = 7,              // a flag byte other than 0 or 1 (unpack refuses it)
};

// The robot-file key of each field (docs/robot.md), for messages.
constexpr const char* limits_field_name(LimitsError e) {
  switch (e) {
    case LimitsError::kOk: return "none";
    case LimitsError::kReachLimit: return "supervisor.reach_limit_rad";
    case LimitsError::kFollowingLimit: return "supervisor.following_limit_rad";
    case LimitsError::kEncoderGlitchCounts: return "supervisor.encoder_glitch_counts";
    case LimitsError::kEncoderGlitchPeriods: return "supervisor.encoder_glitch_periods";
    case LimitsError::kEncoderStuckPeriods: return "supervisor.encoder_stuck_periods";
    case LimitsError::kEncoderStuckMinSpeed: return "supervisor.encoder_stuck_min_speed_rad_s";
    case LimitsError::kSwitches: return "supervisor.auto_start";
  }
  return "unknown";
}

constexpr LimitsError validate(const BoardLimits& l) {
  const core::Angle zero{};
  if (l.reach_limit <= zero || l.reach_limit > core::envelope::kJointOffset) return LimitsError::kReachLimit;
  if (l.following_limit <= zero || l.following_limit > core::envelope::kJointOffset) return LimitsError::kFollowingLimit;
  if (l.encoder_glitch_counts < 1) return LimitsError::kEncoderGlitchCounts;
  if (l.encoder_glitch_periods < 1) return LimitsError::kEncoderGlitchPeriods;
  if (l.encoder_stuck_periods < 1) return LimitsError::kEncoderStuckPeriods;
  if (l.encoder_stuck_min_speed <= core::WheelRate{}) return LimitsError::kEncoderStuckMinSpeed;
  return LimitsError::kOk;
}

static_assert(validate(BoardLimits{}) == LimitsError::kOk && validate(lockstep_limits()) == LimitsError::kOk);

}  // namespace wmm::wire
