// Overrun detection: late starts, long ticks, missed slots, consecutive overruns → fault.
#include <gtest/gtest.h>

#include "wmm/fw/tick_monitor.hpp"

using wmm::fw::TickMonitor;
using wmm::fw::TickTiming;

namespace {
// Period 1000 counts, 50 late allowed, budget 600, fault after 3 in a row.
TickTiming timing() { return {1000, 50, 600, 3}; }

void run(TickMonitor& m, std::uint32_t start, std::uint32_t duration) {
  m.tick_started(start);
  m.tick_finished(start + duration);
}
}  // namespace

TEST(TickMonitor, OnTimeTicksAreNotOverruns) {
  TickMonitor m(timing());
  for (std::uint32_t k = 0; k < 100; ++k) run(m, 5000 + k * 1000 + (k % 3) * 20, 300);
  EXPECT_EQ(m.overruns(), 0u);
  EXPECT_EQ(m.late(), 0u);
  EXPECT_EQ(m.worst_duration(), 300u);
  EXPECT_FALSE(m.fault());
}

TEST(TickMonitor, LateStartAndLongTickAreCountedSeparately) {
  TickMonitor m(timing());
  run(m, 0, 100);
  run(m, 1051, 100);  // 51 late
  EXPECT_EQ(m.late(), 1u);
  EXPECT_TRUE(m.overrun_last_tick());
  run(m, 2000, 601);  // on time, too long
  EXPECT_EQ(m.long_ticks(), 1u);
  EXPECT_EQ(m.overruns(), 2u);
  run(m, 3000, 100);
  EXPECT_FALSE(m.overrun_last_tick());
  EXPECT_FALSE(m.fault());  // two in a row, then a good one
}

TEST(TickMonitor, MissedSlotsRephase) {
  TickMonitor m(timing());
  run(m, 0, 100);
  run(m, 3500, 100);  // slots 1000 and 2000 missed; belongs to slot 3000
  EXPECT_EQ(m.missed_slots(), 2u);
  EXPECT_EQ(m.late(), 1u);
  run(m, 4000, 100);  // back on the grid: on time
  EXPECT_EQ(m.late(), 1u);
}

TEST(TickMonitor, ConsecutiveOverrunsMakeAFault) {
  TickMonitor m(timing());
  run(m, 0, 700);
  run(m, 1000, 700);
  EXPECT_FALSE(m.fault());
  run(m, 2000, 700);
  EXPECT_TRUE(m.fault());
  run(m, 3000, 100);
  EXPECT_TRUE(m.fault());  // latched
}

TEST(TickMonitor, CounterWrapIsHandled) {
  TickMonitor m(timing());
  const std::uint32_t near = 0xFFFF'FC00u;
  run(m, near, 100);
  run(m, near + 1000u, 100);  // wraps past zero
  run(m, near + 2000u, 100);
  EXPECT_EQ(m.overruns(), 0u);
  EXPECT_EQ(m.worst_duration(), 100u);
}

TEST(TickMonitor, EarlyStartIsNotLate) {
  TickMonitor m(timing());
  run(m, 10'000, 100);
  run(m, 10'990, 100);  // 10 early (a jittery tick source)
  EXPECT_EQ(m.late(), 0u);
}

TEST(TickMonitor, LockstepCountsOnlyLongTicks) {
  TickMonitor m(TickTiming{0, 0, 500, 2});
  run(m, 0, 100);
  run(m, 123'456, 100);  // any spacing is fine in lockstep
  EXPECT_EQ(m.late(), 0u);
  run(m, 200'000, 501);
  EXPECT_EQ(m.long_ticks(), 1u);
}
