// The application tick on fake roles: what reaches the actuators in each supervisor state, and
// that the frame carries exactly the core's words.
#include <gtest/gtest.h>

#include <vector>

#include "wmm/core/paper_config.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/tick_monitor.hpp"

namespace core = wmm::core;
namespace fw = wmm::fw;
namespace hal = wmm::hal;
namespace w = wmm::wire;

namespace {

struct FakeSeam {
  hal::SeamSample s{core::SeamError::from(0.005), core::SeamError::from(-0.002), core::Angle::from(0.1),
                    core::Speed::from(0.0075), core::Rate::from(0.0), true};
  hal::SeamSample read() const { return s; }
};
static_assert(hal::SeamSensor<FakeSeam>);
struct FakeJoints {
  hal::JointReading r{{core::Angle::from(2.356), core::Angle::from(-1.5708), core::Angle::from(0.785)}, true};
  std::vector<std::array<core::Angle, 3>> targets;
  std::vector<std::array<core::Rate, 3>> rates;
  hal::JointReading read() const { return r; }
  void set_targets(const std::array<core::Angle, 3>& p, const std::array<core::Rate, 3>& v) {
    targets.push_back(p);
    rates.push_back(v);
  }
};
static_assert(hal::JointServos<FakeJoints>);
struct FakeWheels {
  bool valid = true;
  int brakes = 0;
  std::vector<std::array<core::WheelRate, 2>> speeds;
  void set_speeds(const std::array<core::WheelRate, 2>& s) { speeds.push_back(s); }
  void brake() { ++brakes; }
  [[nodiscard]] bool feedback_valid() const { return valid; }
};
static_assert(hal::WheelDrive<FakeWheels>);
struct FakeTorch {
  std::vector<bool> history;
  void set(bool on) { history.push_back(on); }
};
static_assert(hal::TorchOutput<FakeTorch>);
struct FakeHal {
  FakeSeam seam;
  FakeJoints joints;
  FakeWheels wheels;
  FakeTorch torch;
};

// Scripted controller: fixed outputs and flags, records its inputs.
struct ScriptedController {
  static inline std::vector<core::Inputs> seen;
  static inline std::uint32_t flags = 0;
  static inline std::array<core::Length, 3> links{core::Length::from(0.2), core::Length::from(0.2), core::Length::from(0.2)};
  explicit ScriptedController(const core::Config&) {}
  core::Outputs step(const core::Inputs& in) {
    seen.push_back(in);
    core::Outputs o;
    o.theta_dot = {core::Rate::from(0.5), core::Rate::from(-0.25), core::Rate::from(1.0)};
    o.omega_rw = core::WheelRate::from(3.0);
    o.omega_lw = core::WheelRate::from(-3.0);
    o.v_P = core::Speed::from(0.01);
    o.e4 = core::Length::from_raw(11);
    o.used.links = links;
    o.used.a1 = core::InvLength::from(40.0);
    o.used.a2 = core::Ratio::from(4.0);
    o.flags = flags;
    o.saturations = flags != 0 ? 1u : 0u;
    return o;
  }
};

core::Config config() {
  core::Config c;
  c.period = core::Period::from(0.01);
  return c;
}

class App : public ::testing::Test {
 protected:
  void SetUp() override {
    ScriptedController::seen.clear();
    ScriptedController::flags = 0;
    ScriptedController::links = {core::Length::from(0.2), core::Length::from(0.2), core::Length::from(0.2)};
  }
  FakeHal hal_;
};

}  // namespace

TEST_F(App, UnconfiguredTickHoldsAndBrakes) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  const w::ActuatorFrame& f = app.tick(0, {}, 0);
  EXPECT_EQ(f.state, static_cast<std::uint8_t>(fw::State::boot));
  EXPECT_TRUE(ScriptedController::seen.empty());
  EXPECT_EQ(hal_.wheels.brakes, 1);
  ASSERT_EQ(hal_.torch.history.size(), 1u);
  EXPECT_FALSE(hal_.torch.history[0]);
  ASSERT_EQ(hal_.joints.targets.size(), 1u);
  EXPECT_EQ(hal_.joints.targets[0], hal_.joints.r.theta);  // holding where they are
  EXPECT_EQ(f.fw_flags & (w::kFwWheelsBraked | w::kFwServosHolding), w::kFwWheelsBraked | w::kFwServosHolding);
  EXPECT_EQ(f.theta_dot, (std::array<std::int32_t, 3>{}));
}

TEST_F(App, TrackingPassesSensorWordsInAndSetPointsOut) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  const w::ActuatorFrame f = app.tick(7, {}, 0);
  ASSERT_EQ(ScriptedController::seen.size(), 1u);
  const core::Inputs& in = ScriptedController::seen[0];
  EXPECT_EQ(in.theta, hal_.joints.r.theta);
  EXPECT_EQ(in.e1, hal_.seam.s.e1);
  EXPECT_EQ(in.e2, hal_.seam.s.e2);
  EXPECT_EQ(in.e3, hal_.seam.s.e3);
  EXPECT_EQ(in.v_R, hal_.seam.s.v_R);
  EXPECT_EQ(f.tick, 7u);
  EXPECT_EQ(f.state, static_cast<std::uint8_t>(fw::State::tracking));
  EXPECT_EQ(f.theta_dot[0], core::Rate::from(0.5).raw());
  EXPECT_EQ(f.omega_rw, core::WheelRate::from(3.0).raw());
  EXPECT_EQ(f.e4, 11);
  EXPECT_EQ(f.a1, core::InvLength::from(40.0).raw());
  EXPECT_NE(f.fw_flags & w::kFwTorchOn, 0u);
  ASSERT_EQ(hal_.wheels.speeds.size(), 1u);
  EXPECT_EQ(hal_.wheels.speeds[0][1], core::WheelRate::from(-3.0));
  EXPECT_EQ(hal_.wheels.brakes, 0);
  EXPECT_TRUE(hal_.torch.history.back());
  // Position servo target: θ + θ̇·T from the measured pose (0.5 rad/s · 10 ms = 5 mrad).
  EXPECT_NEAR(hal_.joints.targets[0][0].raw() - hal_.joints.r.theta[0].raw(), core::Angle::from(0.005).raw(), 2);
  app.tick(8, {}, 0);
  EXPECT_NEAR(hal_.joints.targets[1][0].raw() - hal_.joints.r.theta[0].raw(), core::Angle::from(0.010).raw(), 4);
}

TEST_F(App, SeamLossSafeStopsWheelsBrakedServosHoldingTorchOff) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  app.tick(0, {}, 0);
  const hal::SeamSample good = hal_.seam.s;
  hal_.seam.s.valid = false;
  hal_.seam.s.e1 = core::SeamError::from(0.02);  // what a lost sensor might still show
  // Ridden through for seam_grace_ticks on the last good reading...
  for (std::uint32_t k = 1; k <= 5; ++k) {
    const w::ActuatorFrame f = app.tick(k, {}, 0);
    EXPECT_EQ(f.state, static_cast<std::uint8_t>(fw::State::tracking)) << k;
    EXPECT_NE(f.fw_flags & w::kFwSensorInvalid, 0u);
    EXPECT_EQ(ScriptedController::seen.back().e1, good.e1) << k;
  }
  // ...then stopped.
  const w::ActuatorFrame f = app.tick(6, {}, 0);
  EXPECT_EQ(f.state, static_cast<std::uint8_t>(fw::State::safe_stop));
  EXPECT_EQ(app.supervisor().cause(), fw::Cause::sensor_invalid);
  EXPECT_EQ(ScriptedController::seen.size(), 6u);  // not stepped on tick 6
  EXPECT_EQ(hal_.wheels.brakes, 1);
  EXPECT_FALSE(hal_.torch.history.back());
  EXPECT_EQ(hal_.joints.rates.back(), (std::array<core::Rate, 3>{}));
  EXPECT_NE(f.fw_flags & w::kFwSensorInvalid, 0u);
  EXPECT_EQ(f.omega_rw, 0);
}

TEST_F(App, SeamOutOfRangeIsRiddenThroughThenStops) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  app.tick(0, {}, 0);
  hal_.seam.s.v_R = core::Speed::from(-0.001);  // backwards: outside the envelope
  for (std::uint32_t k = 1; k <= 5; ++k) EXPECT_EQ(app.tick(k, {}, 0).state, static_cast<std::uint8_t>(fw::State::tracking));
  EXPECT_EQ(ScriptedController::seen.back().v_R, core::Speed::from(0.0075));  // the held reading
  EXPECT_EQ(app.tick(6, {}, 0).state, static_cast<std::uint8_t>(fw::State::safe_stop));
  EXPECT_EQ(app.supervisor().cause(), fw::Cause::seam_range);
}

TEST_F(App, JointLossStopsAtOnce) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  app.tick(0, {}, 0);
  hal_.joints.r.valid = false;
  EXPECT_EQ(app.tick(1, {}, 0).state, static_cast<std::uint8_t>(fw::State::safe_stop));
  EXPECT_EQ(app.supervisor().cause(), fw::Cause::sensor_invalid);
}

TEST_F(App, ArmOutOfReachStops) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  hal_.joints.r.theta[1] = core::Angle::from(-1.5708 + 0.31);  // θ2 0.31 rad from home
  for (std::uint32_t k = 0; k < 2; ++k) EXPECT_EQ(app.tick(k, {}, 0).state, static_cast<std::uint8_t>(fw::State::tracking));
  EXPECT_EQ(app.tick(2, {}, 0).state, static_cast<std::uint8_t>(fw::State::safe_stop));
  EXPECT_EQ(app.supervisor().cause(), fw::Cause::reach);
}

TEST_F(App, ServoNotFollowingStops) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  // The joints never move while the law asks 0.5, −0.25, 1 rad/s: θd runs 10 mrad/tick ahead on joint 3.
  std::uint32_t k = 0;
  while (app.tick(k, {}, 0).state == static_cast<std::uint8_t>(fw::State::tracking) && k < 100) ++k;
  EXPECT_EQ(app.supervisor().cause(), fw::Cause::servo);
  // Joint 3's target passes 0.02 rad after 2 ticks; 11 ticks of that make the stop.
  EXPECT_EQ(k, 12u);
}

TEST_F(App, EstimateOutOfBoundsStopsOnThatTick) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  EXPECT_EQ(app.tick(0, {}, 0).state, static_cast<std::uint8_t>(fw::State::tracking));
  ScriptedController::links[2] = core::Length::from(0.27);  // above the 0.26 m bound
  const w::ActuatorFrame f = app.tick(1, {}, 0);
  EXPECT_EQ(f.state, static_cast<std::uint8_t>(fw::State::safe_stop));
  EXPECT_EQ(app.supervisor().cause(), fw::Cause::estimate);
  EXPECT_EQ(f.theta_dot[0], 0);  // nothing driven on the estimate it refused
}

TEST_F(App, PersistentSaturationStopsOnTheTickItIsDetected) {
  fw::SupervisorLimits l;
  l.max_saturated_ticks = 1;
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, l);
  app.configure(config());
  ScriptedController::flags = core::kFlagSaturated;
  EXPECT_EQ(app.tick(0, {}, 0).state, static_cast<std::uint8_t>(fw::State::tracking));
  const w::ActuatorFrame f = app.tick(1, {}, 0);
  EXPECT_EQ(f.state, static_cast<std::uint8_t>(fw::State::safe_stop));
  EXPECT_EQ(f.core_flags, core::kFlagSaturated);  // the frame still says why
  EXPECT_EQ(f.theta_dot[0], 0);                   // but nothing was driven
  EXPECT_EQ(hal_.wheels.speeds.size(), 1u);
  EXPECT_EQ(hal_.wheels.brakes, 1);
}

TEST_F(App, LinkFaultLatchesFault) {
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  fw::TickStatus s;
  s.link_fault = true;
  EXPECT_EQ(app.tick(0, s, w::kFwLinkError).state, static_cast<std::uint8_t>(fw::State::fault));
  EXPECT_NE(app.frame().fw_flags & w::kFwLinkError, 0u);
  EXPECT_TRUE(ScriptedController::seen.empty());
}

// With the real core: the frame holds exactly the words Controller::step returns.
TEST(AppWithCore, FrameWordsEqualTheCoresOutputs) {
  FakeHal hal;
  const core::Config c = core::paper_config();
  ASSERT_EQ(core::validate(c), core::ConfigError::kOk);
  fw::ControlApp<FakeHal> app(hal, {});
  app.configure(c);
  core::Controller reference(c);
  for (std::uint32_t k = 0; k < 50; ++k) {
    hal.seam.s.e1 = core::SeamError::from_raw(hal.seam.s.e1.raw() - 12345);
    const w::ActuatorFrame f = app.tick(k, {}, 0);
    const core::Outputs o = reference.step({hal.joints.r.theta, hal.seam.s.e1, hal.seam.s.e2, hal.seam.s.e3,
                                            hal.seam.s.v_R, hal.seam.s.omega_R});
    ASSERT_EQ(f.state, static_cast<std::uint8_t>(fw::State::tracking)) << k;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(f.theta_dot[i], o.theta_dot[i].raw()) << k;
      EXPECT_EQ(f.links[i], o.used.links[i].raw()) << k;
    }
    EXPECT_EQ(f.omega_rw, o.omega_rw.raw()) << k;
    EXPECT_EQ(f.omega_lw, o.omega_lw.raw()) << k;
    EXPECT_EQ(f.v_P, o.v_P.raw()) << k;
    EXPECT_EQ(f.omega_P, o.omega_P.raw()) << k;
    EXPECT_EQ(f.a1, o.used.a1.raw()) << k;
    EXPECT_EQ(f.a2, o.used.a2.raw()) << k;
    EXPECT_EQ(f.e4, o.e4.raw()) << k;
    EXPECT_EQ(f.e5, o.e5.raw()) << k;
    EXPECT_EQ(f.e6, o.e6.raw()) << k;
    EXPECT_EQ(f.core_flags, o.flags) << k;
    EXPECT_EQ(f.saturations, o.saturations) << k;
  }
}

TEST_F(App, LongTickVerdictAfterTickFinishedReachesThisTicksFrame) {
  // The board's order: tick_started, app.tick, tick_finished, then the monitor's verdict (which
  // only now knows the tick ran long) is added to the frame that is about to be sent.
  fw::ControlApp<FakeHal, ScriptedController> app(hal_, {});
  app.configure(config());
  fw::TickMonitor monitor({1000, 10, 500, 3});
  monitor.tick_started(0);
  app.tick(0, {}, 0);
  monitor.tick_finished(100);
  EXPECT_FALSE(monitor.overrun_last_tick());
  monitor.tick_started(1000);
  app.tick(1, {}, 0);
  EXPECT_FALSE(monitor.overrun_last_tick());  // read here (as before) it would miss the long tick
  monitor.tick_finished(1000 + 600);
  ASSERT_TRUE(monitor.overrun_last_tick());
  app.add_fw_flags(w::kFwOverrun);
  EXPECT_NE(app.frame().fw_flags & w::kFwOverrun, 0u);
  EXPECT_NE(app.frame().fw_flags & w::kFwTorchOn, 0u);  // the tick's own flags stay
  app.tick(2, {}, 0);
  EXPECT_EQ(app.frame().fw_flags & w::kFwOverrun, 0u);  // a new frame starts clean
}
