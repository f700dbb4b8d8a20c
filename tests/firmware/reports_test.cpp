// Event reports: ErrorCode::overrun once when the monitor's fault is declared, ErrorCode::fault
// on entering safe_stop or fault.
#include <gtest/gtest.h>

#include <vector>

#include "wmm/fw/reports.hpp"

using namespace wmm::fw;
namespace w = wmm::wire;

namespace {

TickStatus ok() {
  TickStatus s;
  s.configured = true;
  s.sensor_valid = w::kValidAll;
  return s;
}

}  // namespace

TEST(EventReports, OverrunReportedOnceWhenTheFaultIsDeclaredThenTheFault) {
  TickMonitor m({100, 5, 50, 3});
  Supervisor sup;
  EventReports ev;
  std::vector<w::ErrorReport> sent;
  auto send = [&](const w::ErrorReport& e) { sent.push_back(e); };
  std::uint32_t now = 0;
  for (int i = 0; i < 6; ++i, now += 100) {
    TickStatus s = ok();
    s.overrun_fault = m.fault();
    m.tick_started(now);
    sup.begin_tick(s);
    m.tick_finished(now + (i >= 1 ? 80u : 10u));  // long from the second tick on
    ev.after_tick(m, sup, send);
    if (i < 3) {
      EXPECT_TRUE(sent.empty()) << i;
    }
  }
  // Fault declared at the end of tick 3 (three long ticks in a row); the supervisor acts on it
  // at tick 4.
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].code, w::ErrorCode::overrun);
  EXPECT_EQ(sent[0].detail, 3u);
  EXPECT_EQ(sent[1].code, w::ErrorCode::fault);
  EXPECT_EQ(sent[1].detail, static_cast<std::uint32_t>(Cause::overrun));
}

TEST(EventReports, SafeStopIsReportedWithItsCauseOnce) {
  TickMonitor m;
  Supervisor sup;
  EventReports ev;
  std::vector<w::ErrorReport> sent;
  auto send = [&](const w::ErrorReport& e) { sent.push_back(e); };
  sup.begin_tick(ok());
  ev.after_tick(m, sup, send);
  ASSERT_EQ(sup.state(), State::tracking);
  TickStatus stop = ok();
  stop.stop_request = true;
  sup.begin_tick(stop);
  ev.after_tick(m, sup, send);
  sup.begin_tick(ok());
  ev.after_tick(m, sup, send);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].code, w::ErrorCode::fault);
  EXPECT_EQ(sent[0].detail, static_cast<std::uint32_t>(Cause::stop_request));
}
