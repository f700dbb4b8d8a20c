#pragma once
// The board's pacing of fw::MainLoop: a control tick every `period` of the SysTick scheduler
// (fw::PeriodicSchedule), the watchdog kicked once per control tick, and no link fault:
// telemetry loss must not stop a weld.
#include <cstdint>
#include <optional>

#include "wmm/fw/schedule.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/roles.hpp"

namespace wmm::fw {

template <hal::TickTimer Timer, hal::Watchdog Dog>
class BoardPacing {
 public:
  BoardPacing(PeriodicSchedule& schedule, Timer& tick, Dog& watchdog)
      : schedule_(schedule), tick_(tick), watchdog_(watchdog) {}

  // Ticks are numbered from 0 at boot.
  template <class Link>
  std::optional<std::uint32_t> due(hal::LinkEvent, const Link&, State, std::uint32_t) {
    if (!schedule_.due(tick_.take())) return std::nullopt;
    return ticks_++;
  }
  template <class Link>
  [[nodiscard]] bool link_fault(const Link&) const {
    return false;
  }
  core::ConfigError accept_period(core::Period t) { return schedule_.set_period(t); }
  static void configured(core::Period) {}  // set_period retimed the monitor
  void after_tick() { watchdog_.kick(); }
  TickMonitor& monitor() { return schedule_.monitor(); }

 private:
  PeriodicSchedule& schedule_;
  Timer& tick_;
  Dog& watchdog_;
  std::uint32_t ticks_ = 0;
};

}  // namespace wmm::fw
