#pragma once
// Inner wheel-speed loop: PI on the encoder speed with duty limits and anti-windup by
// conditional integration (the integrator stops when the output is clamped and the error
// would push it further). Single precision: the M4F has an FPU, and this loop does not need
// to match the host bit for bit.
#include <cstdint>

#include "wmm/hal/roles.hpp"

namespace wmm::fw {

// Encoder plausibility (a robot file's supervisor.encoder_* keys, wire::BoardLimits).
struct EncoderChecks {
  // A step of more counts than this in one period is a glitch (the sample is ignored); 64
  // counts/ms is 200 rad/s at 2000 counts/rev, above any wheel speed.
  std::int32_t max_step_counts = 64;
  std::uint16_t glitch_fault_after = 3;  // glitches in a row that make an encoder fault
  // No count for this many periods while |set-point| >= stuck_min_speed: a dead encoder (or a
  // blocked wheel). 0.5 s at 0.05 rad/s is 8 counts at 2000 counts/rev; a healthy reversal
  // is silent for tens of ms around zero speed.
  std::uint16_t stuck_periods = 500;
  float stuck_min_speed = 0.05f;  // rad/s
};

struct WheelPiConfig {
  float kp = 40.0f;                // duty (1/10000) per rad/s of speed error
  float ki = 400.0f;               // duty per rad of integrated error
  float dt = 0.001f;               // loop period, s
  float counts_per_rad = 318.31f;  // encoder counts per wheel radian (2000 counts/rev)
  hal::Duty duty_max = 9500;       // |duty| limit (leaves the bridge's bootstrap time)
  EncoderChecks encoder;
};

class WheelSpeedPi {
 public:
  explicit WheelSpeedPi(const WheelPiConfig& c = {}) : c_(c) {}

  // One loop period: set-point (rad/s) and the encoder count now; returns the duty to apply.
  hal::Duty update(float setpoint, std::int32_t counts) {
    if (!primed_) {
      primed_ = true;
      last_counts_ = counts;
    }
    // Difference in unsigned arithmetic: correct across the 32-bit wrap of the extended count.
    const auto delta = static_cast<std::int32_t>(static_cast<std::uint32_t>(counts) -
                                                 static_cast<std::uint32_t>(last_counts_));
    last_counts_ = counts;
    const EncoderChecks& enc = c_.encoder;
    if (delta > enc.max_step_counts || delta < -enc.max_step_counts) {
      ++glitches_;  // keep the last speed: one impossible sample must not kick the wheel
      if (++glitch_run_ >= enc.glitch_fault_after) fault_ = true;
    } else {
      glitch_run_ = 0;
      speed_ = static_cast<float>(delta) / (c_.counts_per_rad * c_.dt);
    }
    // Left alone on a dead encoder the PI would wind up to full duty on a speed it cannot see.
    const float demand = setpoint < 0.0f ? -setpoint : setpoint;
    if (delta != 0 || demand < enc.stuck_min_speed) {
      silent_ = 0;
    } else if (++silent_ > enc.stuck_periods) {
      fault_ = true;
    }
    const float e = setpoint - speed_;
    const float lim = static_cast<float>(c_.duty_max);
    const float candidate = integral_ + c_.ki * c_.dt * e;
    const float u = c_.kp * e + candidate;
    const bool pushing_high = u > lim && e > 0.0f;
    const bool pushing_low = u < -lim && e < 0.0f;
    if (!pushing_high && !pushing_low) integral_ = candidate;
    if (integral_ > lim) integral_ = lim;
    if (integral_ < -lim) integral_ = -lim;
    float out = c_.kp * e + integral_;
    if (out > lim) out = lim;
    if (out < -lim) out = -lim;
    return static_cast<hal::Duty>(out);
  }

  // New plausibility limits (a new config); the runs so far count against them.
  void set_encoder_checks(const EncoderChecks& e) { c_.encoder = e; }

  // Brake or coast: forget the integral so that restarting does not kick.
  void reset() {
    integral_ = 0.0f;
    primed_ = false;
    silent_ = 0;
    glitch_run_ = 0;
  }

  [[nodiscard]] float speed() const { return speed_; }
  [[nodiscard]] float integral() const { return integral_; }
  // Latched until the loop is rebuilt (a reboot on the board): the encoder cannot be trusted.
  [[nodiscard]] bool encoder_fault() const { return fault_; }
  [[nodiscard]] std::uint32_t glitches() const { return glitches_; }

 private:
  WheelPiConfig c_;
  float integral_ = 0.0f;
  float speed_ = 0.0f;
  std::int32_t last_counts_ = 0;
  bool primed_ = false;
  bool fault_ = false;
  std::uint16_t silent_ = 0;  // periods without a count under a set-point
  std::uint16_t glitch_run_ = 0;
  std::uint32_t glitches_ = 0;
};

}  // namespace wmm::fw
