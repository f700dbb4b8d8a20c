// Firmware-side link timeout: quiet time across counter wraps, restarts, the limit in periods.
#include <gtest/gtest.h>

#include "wmm/fw/link_watch.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/wire/messages.hpp"

using namespace wmm::fw;
namespace core = wmm::core;

TEST(LinkWatch, LimitIsNPeriodsOfCounterTime) {
  // 10 ms at 1 GHz = 10'000'000 counts (the Q30 period is 0.24 LSB short: 9'999'999).
  const std::uint64_t per = timeout_counts(core::Period::from(0.01), 1'000'000'000u, 1);
  EXPECT_GE(per, 9'999'990u);
  EXPECT_LE(per, 10'000'000u);
  EXPECT_EQ(timeout_counts(core::Period::from(0.01), 1'000'000'000u, kLinkTimeoutPeriods), per * 500u);
  EXPECT_EQ(timeout_counts(core::Period::zero(), 1'000'000'000u, 500), 0u);
  // 0.5 s (validate's maximum) × 500 at 1 GHz exceeds 32 bits: the limit is 64-bit.
  EXPECT_GT(timeout_counts(core::Period::from(0.5), 1'000'000'000u, 500), 0xFFFF'FFFFull);
}

TEST(LinkWatch, ExpiresAfterTheQuietTimeAcrossCounterWraps) {
  LinkWatch w;
  w.set_limit(5'000'000'000ull);  // 5 s at 1 GHz: more than one wrap of a 32-bit counter
  std::uint32_t now = 0xFFFF'0000u;
  w.restart(now);
  for (int i = 0; i < 499; ++i) {
    now += 10'000'000u;  // a wake-up every 10 ms, wrapping on the way
    EXPECT_FALSE(w.expired(now)) << i;
  }
  now += 10'000'000u;
  EXPECT_TRUE(w.expired(now));
}

TEST(LinkWatch, AFrameRestartsTheQuietTime) {
  LinkWatch w;
  w.set_limit(1000);
  w.restart(0);
  EXPECT_FALSE(w.expired(900));
  w.restart(950);  // a frame
  EXPECT_FALSE(w.expired(1900));
  EXPECT_TRUE(w.expired(1950));
}

TEST(LinkWatch, NoLimitNeverExpires) {
  LinkWatch w;
  w.restart(0);
  for (std::uint32_t t = 0; t < 10; ++t) EXPECT_FALSE(w.expired(t * 0x4000'0000u));
}

TEST(LinkWatch, ATimeoutIsALinkFaultForTheSupervisor) {
  Supervisor sup;
  TickStatus s;
  s.configured = true;
  s.sensor_valid = wmm::wire::kValidAll;
  sup.begin_tick(s);
  ASSERT_EQ(sup.state(), State::tracking);
  s.link_fault = true;  // what the QEMU image's timeout tick passes
  const Command c = sup.begin_tick(s);
  EXPECT_EQ(sup.state(), State::fault);
  EXPECT_EQ(sup.cause(), Cause::link);
  EXPECT_FALSE(c.drive);
  EXPECT_FALSE(c.torch_on);
}
