#pragma once
// Error reports the images send for events of their own (not of the link): after each tick,
// ErrorCode::overrun once when the tick monitor declares its overrun fault (detail: overruns so
// far) and ErrorCode::fault when the supervisor enters safe_stop or fault (detail: the cause).
#include <cstdint>

#include "wmm/fw/supervisor.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::fw {

class EventReports {
 public:
  // send(const wire::ErrorReport&) is called for each report due, overrun first.
  template <class Send>
  void after_tick(const TickMonitor& monitor, const Supervisor& supervisor, Send&& send) {
    if (monitor.fault() && !overrun_sent_) {
      overrun_sent_ = true;
      send(wire::ErrorReport{wire::ErrorCode::overrun, 0, 0, monitor.overruns()});
    }
    const State now = supervisor.state();
    if (now != reported_ && (now == State::safe_stop || now == State::fault)) {
      send(wire::ErrorReport{wire::ErrorCode::fault, 0, 0, static_cast<std::uint32_t>(supervisor.cause())});
    }
    reported_ = now;
  }

 private:
  bool overrun_sent_ = false;
  State reported_ = State::boot;
};

}  // namespace wmm::fw
