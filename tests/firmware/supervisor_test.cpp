// Supervisor state machine: every documented transition, and the ones that must not happen.
#include <gtest/gtest.h>

#include "wmm/core/controller.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/wire/messages.hpp"

using namespace wmm::fw;
namespace core = wmm::core;
namespace w = wmm::wire;

namespace {

TickStatus ok() {
  TickStatus s;
  s.configured = true;
  s.sensor_valid = w::kValidAll;
  return s;
}

SupervisorLimits manual(std::uint16_t arm_ticks) {
  SupervisorLimits l;
  l.auto_start = false;
  l.arm_ticks = arm_ticks;
  return l;
}

}  // namespace

TEST(Supervisor, BootsUntilConfigured) {
  Supervisor s;
  TickStatus t = ok();
  t.configured = false;
  const Command c = s.begin_tick(t);
  EXPECT_EQ(s.state(), State::boot);
  EXPECT_FALSE(c.step_controller);
  EXPECT_FALSE(c.drive);
  EXPECT_FALSE(c.torch_on);
}

TEST(Supervisor, ConfiguredValidFirstTickTracksWithAutoStart) {
  Supervisor s;  // defaults: auto start, no arming delay (PIL: tick 0 must run the core)
  const Command c = s.begin_tick(ok());
  EXPECT_EQ(s.state(), State::tracking);
  EXPECT_TRUE(c.step_controller);
  EXPECT_TRUE(c.drive);
  EXPECT_TRUE(c.torch_on);
}

TEST(Supervisor, IdleUntilEverySensorIsValid) {
  Supervisor s;
  for (std::uint8_t partial : {std::uint8_t{0}, w::kValidSeam, std::uint8_t(w::kValidSeam | w::kValidJoints)}) {
    TickStatus t = ok();
    t.sensor_valid = partial;
    EXPECT_FALSE(s.begin_tick(t).step_controller);
    EXPECT_EQ(s.state(), State::idle);
  }
  s.begin_tick(ok());
  EXPECT_EQ(s.state(), State::tracking);
}

TEST(Supervisor, ArmedWaitsArmTicksAndAStartRequest) {
  Supervisor s(manual(3));
  s.begin_tick(ok());
  EXPECT_EQ(s.state(), State::armed);
  TickStatus start = ok();
  start.start_request = true;
  s.begin_tick(start);  // armed for 1 tick
  s.begin_tick(start);  // 2
  EXPECT_EQ(s.state(), State::armed);
  s.begin_tick(ok());   // 3, but no request this tick
  EXPECT_EQ(s.state(), State::armed);
  EXPECT_TRUE(s.begin_tick(start).step_controller);
  EXPECT_EQ(s.state(), State::tracking);
}

TEST(Supervisor, ArmedFallsBackToIdleOnSensorLoss) {
  Supervisor s(manual(10));
  s.begin_tick(ok());
  TickStatus lost = ok();
  lost.sensor_valid = w::kValidJoints | w::kValidEncoders;
  s.begin_tick(lost);
  EXPECT_EQ(s.state(), State::idle);
}

TEST(Supervisor, TrackingRidesThroughSeamLossForTheGraceThenStops) {
  Supervisor s;
  s.begin_tick(ok());
  TickStatus lost = ok();
  lost.sensor_valid = w::kValidJoints | w::kValidEncoders;
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(s.begin_tick(lost).drive) << k;
    EXPECT_TRUE(s.riding_through());
  }
  s.begin_tick(ok());  // back in time: the grace starts again
  EXPECT_FALSE(s.riding_through());
  for (int k = 0; k < 5; ++k) s.begin_tick(lost);
  EXPECT_EQ(s.state(), State::tracking);
  EXPECT_FALSE(s.begin_tick(lost).drive);
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::sensor_invalid);
}

TEST(Supervisor, SeamOutOfRangeNamesItsCause) {
  Supervisor s;
  s.begin_tick(ok());
  TickStatus bad = ok();
  bad.seam_in_range = false;
  for (int k = 0; k < 6; ++k) s.begin_tick(bad);
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::seam_range);
}

TEST(Supervisor, SeamOutOfRangeKeepsItFromArming) {
  Supervisor s(manual(0));
  TickStatus bad = ok();
  bad.seam_in_range = false;
  bad.start_request = true;
  s.begin_tick(bad);
  EXPECT_EQ(s.state(), State::idle);
}

TEST(Supervisor, ReachAndFollowingCountTheirTicks) {
  Supervisor a;
  TickStatus out = ok();
  out.arm_in_reach = false;
  a.begin_tick(out);
  a.begin_tick(out);
  EXPECT_EQ(a.state(), State::tracking);  // 2 ticks out of reach are tolerated
  a.begin_tick(out);
  EXPECT_EQ(a.state(), State::safe_stop);
  EXPECT_EQ(a.cause(), Cause::reach);

  Supervisor b;
  TickStatus lag = ok();
  lag.servos_following = false;
  for (int k = 0; k < 10; ++k) b.begin_tick(lag);
  EXPECT_EQ(b.state(), State::tracking);
  b.begin_tick(lag);
  EXPECT_EQ(b.state(), State::safe_stop);
  EXPECT_EQ(b.cause(), Cause::servo);
}

TEST(Supervisor, EstimateOutOfBoundsStopsAtOnce) {
  Supervisor s;
  s.begin_tick(ok());
  s.end_tick(0, true);
  EXPECT_EQ(s.state(), State::tracking);
  s.end_tick(0, false);
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::estimate);
}

TEST(Supervisor, TrackingSafeStopsOnSensorLossAndStaysUntilCleared) {
  Supervisor s;
  s.begin_tick(ok());
  TickStatus lost = ok();
  lost.sensor_valid = w::kValidSeam | w::kValidEncoders;  // joints: no ride-through
  const Command c = s.begin_tick(lost);
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::sensor_invalid);
  EXPECT_FALSE(c.step_controller);
  EXPECT_FALSE(c.drive);
  EXPECT_FALSE(c.torch_on);
  s.begin_tick(ok());  // sensors back: still stopped (latched)
  EXPECT_EQ(s.state(), State::safe_stop);
  TickStatus clear = ok();
  clear.clear_request = true;
  s.begin_tick(clear);  // clear → idle → armed → tracking (auto start) in one tick
  EXPECT_EQ(s.state(), State::tracking);
}

TEST(Supervisor, StopRequestSafeStops) {
  Supervisor s;
  s.begin_tick(ok());
  TickStatus stop = ok();
  stop.stop_request = true;
  s.begin_tick(stop);
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::stop_request);
  stop.clear_request = true;  // a clear while the stop is still held does nothing
  s.begin_tick(stop);
  EXPECT_EQ(s.state(), State::safe_stop);
}

TEST(Supervisor, PersistentSaturationSafeStopsButIsolatedOnesDoNot) {
  SupervisorLimits l;
  l.max_saturated_ticks = 3;
  Supervisor s(l);
  for (int i = 0; i < 10; ++i) {  // every other tick saturated: the run never exceeds 1
    ASSERT_TRUE(s.begin_tick(ok()).step_controller);
    s.end_tick(i % 2 == 0 ? core::kFlagSaturated : 0u);
  }
  EXPECT_EQ(s.state(), State::tracking);
  EXPECT_EQ(s.flag_counts().saturated, 5u);
  for (int i = 0; i < 3; ++i) {
    s.begin_tick(ok());
    s.end_tick(core::kFlagSaturated);
    EXPECT_EQ(s.state(), State::tracking) << i;
  }
  s.begin_tick(ok());
  s.end_tick(core::kFlagSaturated);  // the fourth in a row
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::saturation);
}

TEST(Supervisor, PersistentSingularityGuardSafeStops) {
  SupervisorLimits l;
  l.max_singular_ticks = 2;
  Supervisor s(l);
  for (int i = 0; i < 3; ++i) {
    s.begin_tick(ok());
    s.end_tick(core::kFlagSingularityGuard);
  }
  EXPECT_EQ(s.state(), State::safe_stop);
  EXPECT_EQ(s.cause(), Cause::singularity);
}

TEST(Supervisor, ProjectionsAndRateLimitsAreCountedNotActedOn) {
  Supervisor s;
  for (int i = 0; i < 500; ++i) {
    s.begin_tick(ok());
    s.end_tick(core::kFlagLinkProjected | core::kFlagWheelProjected | core::kFlagJointRateLimited |
               core::kFlagWheelRateLimited | core::kFlagPeSkipped);
  }
  EXPECT_EQ(s.state(), State::tracking);
  EXPECT_EQ(s.flag_counts().link_projected, 500u);
  EXPECT_EQ(s.flag_counts().wheel_projected, 500u);
  EXPECT_EQ(s.flag_counts().joint_rate_limited, 500u);
  EXPECT_EQ(s.flag_counts().wheel_rate_limited, 500u);
}

TEST(Supervisor, OverrunAndLinkFaultsLatchFromAnyState) {
  for (State from : {State::boot, State::idle, State::tracking}) {
    Supervisor s;
    TickStatus t = ok();
    if (from == State::boot) t.configured = false;
    if (from == State::idle) t.sensor_valid = 0;
    s.begin_tick(t);
    ASSERT_EQ(s.state(), from);
    TickStatus f = t;
    f.overrun_fault = true;
    EXPECT_FALSE(s.begin_tick(f).drive);
    EXPECT_EQ(s.state(), State::fault);
    EXPECT_EQ(s.cause(), Cause::overrun);
    TickStatus clear = ok();
    clear.clear_request = true;
    s.begin_tick(clear);  // a fault is not cleared by a request: it needs a reset
    EXPECT_EQ(s.state(), State::fault);
  }
  Supervisor s;
  TickStatus link = ok();
  link.link_fault = true;
  s.begin_tick(link);
  EXPECT_EQ(s.state(), State::fault);
  EXPECT_EQ(s.cause(), Cause::link);
  s.reset();
  EXPECT_EQ(s.state(), State::boot);
}

TEST(Supervisor, FlagsAfterAStopDoNotChangeTheCause) {
  SupervisorLimits l;
  l.max_saturated_ticks = 0;
  Supervisor s(l);
  s.begin_tick(ok());
  s.end_tick(core::kFlagSaturated);
  EXPECT_EQ(s.cause(), Cause::saturation);
  s.end_tick(core::kFlagSingularityGuard);  // not tracking any more: no new transition
  EXPECT_EQ(s.cause(), Cause::saturation);
  EXPECT_STREQ(to_string(s.state()), "safe_stop");
  EXPECT_STREQ(to_string(s.cause()), "saturation");
}
