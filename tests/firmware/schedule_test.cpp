// Board scheduler: which control periods are accepted, and that an accepted period retimes both
// the scheduler and the tick monitor.
#include <gtest/gtest.h>

#include "wmm/fw/schedule.hpp"

using namespace wmm::fw;
namespace core = wmm::core;

namespace {

constexpr std::uint32_t kHz = 168'000'000;
ScheduleLimits board() { return {1000, kHz, 50}; }

int ticks_until_due(PeriodicSchedule& s) {
  for (int i = 1; i < 10'000; ++i) {
    if (s.due(1)) return i;
  }
  return -1;
}

}  // namespace

TEST(Schedule, WholeMillisecondPeriodsWithinOneLsb) {
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(0.01), 1000), 10u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(0.001), 1000), 1u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(0.5), 1000), 500u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from_raw(core::Period::from(0.01).raw() + 1), 1000), 10u);
  // 10 ms = 10737418.24 LSB: the raw words 10737418 and 10737419 are within one LSB, the ones
  // beside them are not.
  EXPECT_EQ(core::Period::from(0.01).raw(), 10737418);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from_raw(core::Period::from(0.01).raw() - 1), 1000), 0u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from_raw(core::Period::from(0.01).raw() + 2), 1000), 0u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(0.0105), 1000), 0u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(1.0 / 1024.0), 1000), 0u);  // validate's minimum
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(0.0004), 1000), 0u);         // rounds to 0 ticks
  EXPECT_EQ(whole_scheduler_ticks(core::Period::zero(), 1000), 0u);
  EXPECT_EQ(whole_scheduler_ticks(core::Period::from(-0.01), 1000), 0u);
}

TEST(Schedule, RefusesPeriodsOffTheSchedulerGridOrBeyondTheWatchdog) {
  PeriodicSchedule s(board());
  EXPECT_EQ(s.set_period(core::Period::from(0.01)), core::ConfigError::kOk);
  EXPECT_EQ(s.every(), 10u);
  EXPECT_EQ(s.set_period(core::Period::from(0.0125)), core::ConfigError::kPeriod);  // not whole ms
  EXPECT_EQ(s.set_period(core::Period::from(0.026)), core::ConfigError::kPeriod);   // 2·26 ms > 50 ms
  EXPECT_EQ(s.set_period(core::Period::from(0.5)), core::ConfigError::kPeriod);
  EXPECT_EQ(s.every(), 10u);  // refusals change nothing
  EXPECT_EQ(s.monitor().timing().period, 10u * (kHz / 1000u));
  EXPECT_EQ(s.set_period(core::Period::from(0.025)), core::ConfigError::kOk);  // 2·25 ms = 50 ms
  EXPECT_EQ(s.every(), 25u);
}

TEST(Schedule, ANewPeriodRetimesSchedulerAndMonitor) {
  PeriodicSchedule s(board());
  ASSERT_EQ(s.set_period(core::Period::from(0.01)), core::ConfigError::kOk);
  EXPECT_EQ(ticks_until_due(s), 10);
  EXPECT_EQ(ticks_until_due(s), 10);
  EXPECT_EQ(s.monitor().timing().budget, 5u * (kHz / 1000u));
  ASSERT_EQ(s.set_period(core::Period::from(0.02)), core::ConfigError::kOk);
  EXPECT_EQ(ticks_until_due(s), 20);
  const TickTiming& t = s.monitor().timing();
  EXPECT_EQ(t.period, 20u * (kHz / 1000u));
  EXPECT_EQ(t.budget, 10u * (kHz / 1000u));
  EXPECT_EQ(t.late_tolerance, kHz / 5000u);
}

TEST(Schedule, MonitorAtTheNewPeriodSeesNoFalseOverruns) {
  PeriodicSchedule s(board());
  ASSERT_EQ(s.set_period(core::Period::from(0.01)), core::ConfigError::kOk);
  TickMonitor& m = s.monitor();
  std::uint32_t now = 1000;
  const std::uint32_t ms = kHz / 1000u;
  for (int i = 0; i < 5; ++i, now += 10 * ms) {
    m.tick_started(now);
    m.tick_finished(now + 7 * ms);  // 7 ms of a 10 ms period: long (budget 5 ms)
  }
  EXPECT_EQ(m.long_ticks(), 5u);
  EXPECT_TRUE(m.fault());
  PeriodicSchedule s2(board());
  ASSERT_EQ(s2.set_period(core::Period::from(0.01)), core::ConfigError::kOk);
  ASSERT_EQ(s2.set_period(core::Period::from(0.02)), core::ConfigError::kOk);
  TickMonitor& m2 = s2.monitor();
  for (int i = 0; i < 5; ++i, now += 20 * ms) {
    m2.tick_started(now);
    m2.tick_finished(now + 7 * ms);  // the same 7 ms are within the 20 ms period's 10 ms budget
  }
  EXPECT_EQ(m2.overruns(), 0u);
  EXPECT_EQ(m2.late(), 0u);  // 20 ms spacing is on time at the new period (the old one: late)
  EXPECT_FALSE(m2.fault());
}

TEST(Schedule, SetTimingRephasesTheMonitor) {
  TickMonitor m({100, 5, 50, 3});
  m.tick_started(0);
  m.tick_finished(10);
  m.tick_started(100);
  m.tick_finished(110);
  m.set_timing({300, 5, 150, 3});
  m.tick_started(1000);  // far from the old slot: a new phase, not late
  m.tick_finished(1100);
  m.tick_started(1300);
  m.tick_finished(1400);
  EXPECT_EQ(m.late(), 0u);
  EXPECT_EQ(m.overruns(), 0u);
}
