// Inner wheel-speed PI: tracks a set-point on a simulated motor, respects duty limits, and does
// not wind up while saturated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "wmm/fw/wheel_pi.hpp"

using wmm::fw::WheelPiConfig;
using wmm::fw::WheelSpeedPi;

namespace {

// First-order motor: ω̇ = (gain·duty − ω)/tau, encoder counts integrate ω (exact fractions kept).
struct Motor {
  double omega = 0, angle = 0;
  double gain = 0.01;  // rad/s per duty unit at steady state (10000 → 100 rad/s)
  double tau = 0.05;
  double load = 0;     // rad/s subtracted (a stall when large)
  void step(int duty, double dt) {
    omega += dt * (gain * duty - load - omega) / tau;
    angle += omega * dt;
  }
  std::int32_t counts(double cpr) const { return static_cast<std::int32_t>(std::floor(angle * cpr)); }
};

}  // namespace

TEST(WheelPi, TracksASetPoint) {
  WheelPiConfig c;
  WheelSpeedPi pi(c);
  Motor m;
  for (int i = 0; i < 2000; ++i) {
    const int d = pi.update(20.0f, m.counts(c.counts_per_rad));
    m.step(d, c.dt);
  }
  EXPECT_NEAR(m.omega, 20.0, 0.2);
  // One encoder count per period is the speed estimate's resolution.
  EXPECT_NEAR(pi.speed(), 20.0f, 1.0f / (c.counts_per_rad * c.dt) + 0.01f);
}

TEST(WheelPi, DutyIsLimitedBothWays) {
  WheelPiConfig c;
  c.duty_max = 7000;
  WheelSpeedPi pi(c);
  EXPECT_EQ(pi.update(0.0f, 0), 0);
  EXPECT_EQ(pi.update(1000.0f, 0), 7000);
  WheelSpeedPi neg(c);
  neg.update(0.0f, 0);
  EXPECT_EQ(neg.update(-1000.0f, 0), -7000);
}

TEST(WheelPi, NoWindupWhileStalled) {
  WheelPiConfig c;
  WheelSpeedPi pi(c);
  Motor m;
  m.load = 1e9;  // stalled: the wheel cannot move
  for (int i = 0; i < 5000; ++i) {
    const int d = pi.update(50.0f, 0);
    EXPECT_LE(d, c.duty_max);
  }
  // Without anti-windup the integral would be 5 s · 400 · 50 = 100000 duty units.
  EXPECT_LE(pi.integral(), static_cast<float>(c.duty_max));
  // The integrator stopped where P + I met the limit, instead of running to the clamp.
  EXPECT_NEAR(pi.integral(), static_cast<float>(c.duty_max) - c.kp * 50.0f, 1.0f);
  // Released: the wheel spins up; a wound-up integral would overshoot for a long time.
  m = Motor{};
  double peak = 0, late_mean = 0;
  for (int i = 0; i < 2000; ++i) {
    const int duty = pi.update(50.0f, m.counts(c.counts_per_rad));
    m.step(duty, c.dt);
    peak = std::max(peak, m.omega);
    if (i >= 1900) late_mean += m.omega / 100.0;
  }
  // Wound up to the clamp (9500 duty ≈ 95 rad/s on this motor) it would head for ~95 rad/s.
  EXPECT_LT(peak, 50.0 * 1.5);
  EXPECT_NEAR(late_mean, 50.0, 0.5);  // settled 2 s after the release (mean of the last 0.1 s)
}

TEST(WheelPi, CountDifferenceAcrossThe32BitWrap) {
  WheelPiConfig c;
  WheelSpeedPi pi(c);
  pi.update(0.0f, INT32_MAX - 10);
  pi.update(0.0f, static_cast<std::int32_t>(static_cast<std::uint32_t>(INT32_MAX) + 21u));  // +31 counts
  EXPECT_NEAR(pi.speed(), 31.0f / (c.counts_per_rad * c.dt), 1e-3f);
}

TEST(WheelPi, ResetForgetsTheIntegral) {
  WheelSpeedPi pi;
  for (int i = 0; i < 100; ++i) pi.update(5.0f, 0);
  EXPECT_GT(pi.integral(), 0.0f);
  pi.reset();
  EXPECT_EQ(pi.integral(), 0.0f);
}

// Encoder plausibility (docs/faults.md): glitches are ignored, repeated ones or a silent encoder
// under a set-point latch the encoder fault.
TEST(WheelPi, HealthyEncoderRaisesNoFault) {
  WheelPiConfig c;
  WheelSpeedPi pi(c);
  Motor m;
  for (int i = 0; i < 5000; ++i) m.step(pi.update(i < 2500 ? 20.0f : -5.0f, m.counts(c.counts_per_rad)), c.dt);
  EXPECT_FALSE(pi.encoder_fault());
  EXPECT_EQ(pi.glitches(), 0u);
}

TEST(WheelPi, OneGlitchIsIgnored) {
  WheelPiConfig c;
  WheelSpeedPi pi(c);
  Motor m;
  for (int i = 0; i < 1000; ++i) m.step(pi.update(5.0f, m.counts(c.counts_per_rad)), c.dt);
  const float before = pi.speed();
  const float integral = pi.integral();
  m.step(pi.update(5.0f, m.counts(c.counts_per_rad) + 5000), c.dt);  // a jump of 5000 counts
  EXPECT_EQ(pi.speed(), before);  // the last plausible speed is kept
  EXPECT_NEAR(pi.integral(), integral, 1.0f);
  EXPECT_EQ(pi.glitches(), 1u);
  EXPECT_FALSE(pi.encoder_fault());
}

TEST(WheelPi, ThreeGlitchesInARowLatchAFault) {
  WheelPiConfig c;
  WheelSpeedPi pi(c);
  std::int32_t n = 0;
  pi.update(1.0f, n);
  for (int i = 0; i < 2; ++i) pi.update(1.0f, n += 1000);
  EXPECT_FALSE(pi.encoder_fault());
  pi.update(1.0f, n += 1000);
  EXPECT_TRUE(pi.encoder_fault());
  pi.reset();  // a brake does not clear it
  EXPECT_TRUE(pi.encoder_fault());
}

TEST(WheelPi, SilentEncoderUnderASetPointLatchesAFault) {
  WheelPiConfig c;  // stuck after 500 periods (0.5 s) without a count under a set-point
  WheelSpeedPi pi(c);
  int steps = 0;
  while (!pi.encoder_fault() && steps < 1000) {
    pi.update(1.0f, 42);
    ++steps;
  }
  EXPECT_EQ(steps, 501);  // the first update only primes the count
  WheelSpeedPi idle(c);
  for (int i = 0; i < 100000; ++i) idle.update(0.04f, 42);  // below stuck_min_speed: silence is right
  EXPECT_FALSE(idle.encoder_fault());
}
