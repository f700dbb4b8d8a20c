#pragma once
// The board's fixed-tick scheduler: the control period as a whole number of scheduler (SysTick)
// ticks, the tick monitor's timing derived from it, and the checks a new config's period must
// pass before it is used:
//   - it must be a whole number n ≥ 1 of scheduler ticks, to within one LSB of core::Period
//     (the core integrates with the config's exact T, the scheduler runs every n ticks: the two
//     must agree);
//   - the watchdog, kicked once per control tick, must cover two periods (a tick may start up
//     to a period late before the monitor counts it an overrun): 2·T ≤ watchdog timeout.
// A period that fails is refused with ConfigError::kPeriod and changes nothing.
#include <cstdint>

#include "wmm/core/controller.hpp"
#include "wmm/fw/tick_monitor.hpp"

namespace wmm::fw {

// The board image's scheduler (firmware/board/main.cpp): 1 kHz SysTick, 50 ms watchdog; the
// host's robot loader checks a period against the same numbers.
inline constexpr std::uint32_t kBoardSchedulerHz = 1000;
inline constexpr std::uint32_t kBoardWatchdogMs = 50;

struct ScheduleLimits {
  std::uint32_t scheduler_hz = 1000;  // SysTick rate
  std::uint32_t counter_hz = 0;       // cycle counter rate (the monitor's counts)
  std::uint32_t watchdog_ms = 50;
};

// Scheduler ticks per period, or 0 if the period is not a whole number of them.
constexpr std::uint32_t whole_scheduler_ticks(core::Period t, std::uint32_t scheduler_hz) {
  const std::int64_t raw = t.raw();
  if (raw <= 0 || scheduler_hz == 0u) return 0;
  const std::int64_t scaled = raw * std::int64_t{scheduler_hz};  // n · 2^30 if whole
  const std::int64_t n = (scaled + (std::int64_t{1} << 29)) >> 30;
  const std::int64_t off = scaled - (n << 30);
  const std::int64_t off_mag = off < 0 ? -off : off;
  if (n < 1 || off_mag > std::int64_t{scheduler_hz}) return 0;  // more than 1 LSB off
  return n > INT32_MAX ? 0u : static_cast<std::uint32_t>(n);
}

class PeriodicSchedule {
 public:
  explicit PeriodicSchedule(const ScheduleLimits& l) : l_(l) {}

  // kOk and the new period in force (the next tick starts a new phase), or kPeriod and no change.
  core::ConfigError set_period(core::Period t) {
    const std::uint32_t n = whole_scheduler_ticks(t, l_.scheduler_hz);
    if (n == 0u) return core::ConfigError::kPeriod;
    // 2·n/scheduler_hz s ≤ watchdog_ms ms
    if (std::uint64_t{2000} * n > std::uint64_t{l_.watchdog_ms} * l_.scheduler_hz) return core::ConfigError::kPeriod;
    every_ = n;
    elapsed_ = 0;
    const std::uint32_t per_tick = l_.counter_hz / l_.scheduler_hz;
    monitor_.set_timing({n * per_tick, l_.counter_hz / 5000u, n * per_tick / 2u, 3});
    return core::ConfigError::kOk;
  }

  // Adds elapsed scheduler ticks; true (and one period consumed) when a control tick is due.
  // Several pending periods make the ticks run back to back.
  bool due(std::uint32_t new_ticks) {
    elapsed_ += new_ticks;
    if (every_ == 0u || elapsed_ < every_) return false;
    elapsed_ -= every_;
    return true;
  }

  [[nodiscard]] std::uint32_t every() const { return every_; }
  [[nodiscard]] TickMonitor& monitor() { return monitor_; }
  [[nodiscard]] const TickMonitor& monitor() const { return monitor_; }

 private:
  ScheduleLimits l_;
  std::uint32_t every_ = 0, elapsed_ = 0;
  TickMonitor monitor_{};
};

}  // namespace wmm::fw
