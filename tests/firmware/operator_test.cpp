// Operator requests driving the supervisor: start is consumed by tracking, stop and clear are
// one-shot, and after a safe stop tracking needs a clear and a fresh start.
#include <gtest/gtest.h>

#include "wmm/fw/operator.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/wire/messages.hpp"

using namespace wmm::fw;
namespace w = wmm::wire;

namespace {

struct Rig {
  Supervisor sup;
  OperatorRequests ops;
  explicit Rig(std::uint16_t arm_ticks) : sup(limits(arm_ticks)) {}
  static SupervisorLimits limits(std::uint16_t arm_ticks) {
    SupervisorLimits l;
    l.auto_start = false;  // as on the board
    l.arm_ticks = arm_ticks;
    return l;
  }
  State tick(std::uint8_t valid = w::kValidAll) {
    TickStatus s;
    s.configured = true;
    s.sensor_valid = valid;
    ops.apply(s);
    sup.begin_tick(s);
    ops.after_tick(sup.state());
    return sup.state();
  }
  State ticks(int n) {
    for (int i = 0; i + 1 < n; ++i) tick();
    return tick();
  }
};

}  // namespace

TEST(OperatorRequests, NoStartNoTracking) {
  Rig r(2);
  EXPECT_EQ(r.ticks(50), State::armed);
}

TEST(OperatorRequests, StartIsLatchedUntilTrackingThenConsumed) {
  Rig r(3);
  r.ops.on_start();            // before the arm time is over: kept until it can be used
  EXPECT_EQ(r.tick(), State::armed);
  EXPECT_TRUE(r.ops.start_pending());
  EXPECT_EQ(r.ticks(3), State::tracking);
  EXPECT_FALSE(r.ops.start_pending());
}

TEST(OperatorRequests, StopSafeStopsClearReturnsToArmedAndANewStartIsNeeded) {
  Rig r(2);
  r.ops.on_command(w::OperatorCode::start);
  EXPECT_EQ(r.ticks(4), State::tracking);
  r.ops.on_command(w::OperatorCode::stop);
  EXPECT_EQ(r.tick(), State::safe_stop);
  EXPECT_EQ(r.sup.cause(), Cause::stop_request);
  EXPECT_EQ(r.ticks(20), State::safe_stop);  // stays until cleared; the stop was one-shot
  r.ops.on_command(w::OperatorCode::clear);
  EXPECT_EQ(r.tick(), State::armed);  // safe_stop → idle → armed in one tick
  EXPECT_EQ(r.ticks(50), State::armed);  // the first start was consumed: no tracking
  r.ops.on_command(w::OperatorCode::start);
  EXPECT_EQ(r.ticks(3), State::tracking);
}

TEST(OperatorRequests, AStartDuringSafeStopIsNotKeptForAfterTheClear) {
  Rig r(0);
  r.ops.on_start();
  EXPECT_EQ(r.tick(), State::tracking);
  EXPECT_EQ(r.tick(0), State::safe_stop);  // sensors lost
  EXPECT_EQ(r.sup.cause(), Cause::sensor_invalid);
  r.ops.on_start();  // too early: dropped, the safe stop is not cleared yet
  EXPECT_EQ(r.tick(), State::safe_stop);
  EXPECT_FALSE(r.ops.start_pending());
  r.ops.on_command(w::OperatorCode::clear);
  EXPECT_EQ(r.ticks(10), State::armed);
}

TEST(OperatorRequests, StopWhileArmedCancelsAPendingStart) {
  Rig r(5);
  r.ops.on_start();
  EXPECT_EQ(r.ticks(2), State::armed);
  r.ops.on_command(w::OperatorCode::stop);
  EXPECT_EQ(r.tick(), State::armed);
  EXPECT_FALSE(r.ops.start_pending());
  EXPECT_EQ(r.ticks(20), State::armed);
}

TEST(OperatorRequests, ClearAndStartInTheSameTickRestartAfterTheArmTime) {
  Rig r(2);
  r.ops.on_start();
  EXPECT_EQ(r.ticks(3), State::tracking);
  r.ops.on_command(w::OperatorCode::stop);
  EXPECT_EQ(r.tick(), State::safe_stop);
  r.ops.on_command(w::OperatorCode::clear);
  r.ops.on_start();
  EXPECT_EQ(r.tick(), State::armed);
  EXPECT_EQ(r.ticks(2), State::tracking);
}

TEST(OperatorRequests, ClearDoesNotLeaveFault) {
  Rig r(0);
  r.ops.on_start();
  EXPECT_EQ(r.tick(), State::tracking);
  TickStatus s;
  s.configured = true;
  s.sensor_valid = w::kValidAll;
  s.overrun_fault = true;
  r.sup.begin_tick(s);
  r.ops.after_tick(r.sup.state());
  EXPECT_EQ(r.sup.state(), State::fault);
  r.ops.on_command(w::OperatorCode::clear);
  r.ops.on_start();
  EXPECT_EQ(r.ticks(5), State::fault);
}
