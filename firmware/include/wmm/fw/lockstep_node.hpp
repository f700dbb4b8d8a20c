#pragma once
// The lockstep firmware (wmm_qemu's main loop): config, commands and sensor frames in over a
// serial link, one control tick per sensor frame, the actuator frame, event reports and Status
// back. The QEMU image runs it on USART1 or semihosting; the host's SITL backend runs the same
// object on an in-memory serial and a simulated cycle counter (host_sim/src/sitl_backend.cpp).
#include <cstdint>

#include "wmm/core/controller.hpp"
#include "wmm/fw/build_id.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/link_watch.hpp"
#include "wmm/fw/operator.hpp"
#include "wmm/fw/reports.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/hal/link/host_link.hpp"

namespace wmm::fw {

struct LockstepOptions {
  std::uint32_t counter_hz = 1'000'000'000u;  // QEMU's STM32 timers count at 1 GHz virtual
  // Tick budget as a fraction 1/budget_den of the control period (0: none; lockstep under QEMU
  // runs on host time, so a budget there would measure the host).
  std::uint32_t budget_den = 0;
  std::uint32_t status_every = 100;  // ticks between Status frames
};

// Cycles: a hal::CycleCounter (now()). StackUsed: std::uint32_t() giving the stack watermark.
template <hal::SerialLink Serial, class Cycles, class StackUsed>
class LockstepNode {
 public:
  LockstepNode(Serial& serial, Cycles& cycles, StackUsed stack_used, const LockstepOptions& o = {})
      : serial_(serial), cycles_(cycles), stack_used_(stack_used), o_(o), link_(serial), hal_(link_.sensor()),
        app_(hal_, supervisor_limits(wire::lockstep_limits())) {}

  // The receiver is on: the host may talk now.
  void hello() { link_.send(hello_); }

  // Handles what the link holds (at most one event), then the link timeout.
  void poll() {
    const hal::LinkEvent event = link_.poll();
    switch (event) {
      case hal::LinkEvent::config: configure(); break;
      case hal::LinkEvent::command: operator_.on_command(link_.command().code); break;
      case hal::LinkEvent::sensor: run_tick(link_.sensor().tick); break;
      case hal::LinkEvent::none: break;
    }
    // Quiet time counts only while tracking and from the last frame.
    const std::uint32_t now = cycles_.now();
    if (event != hal::LinkEvent::none || app_.supervisor().state() != State::tracking) {
      watch_.restart(now);
    } else if (!timed_out_ && watch_.expired(now)) {
      timed_out_ = true;
      run_tick(link_.sensor().tick + 1u);  // → fault (cause link), ErrorReport fault, torch off
    }
  }

  [[nodiscard]] const ControlApp<hal::FrameHal>& app() const { return app_; }
  [[nodiscard]] const TickMonitor& monitor() const { return monitor_; }

 private:
  // The host sends the limits too (wire::lockstep_limits() for a scenario run).
  void configure() {
    const wire::BoardConfig& c = link_.config();
    const wire::ErrorReport refusal = config_refusal(c);
    if (refusal.code != wire::ErrorCode::none) {
      link_.send(refusal);
      return;
    }
    app_.configure(c.core);
    app_.set_limits(c.limits);
    const auto per = static_cast<std::uint32_t>(timeout_counts(c.core.period, o_.counter_hz, 1));
    if (o_.budget_den != 0u) monitor_.set_timing(TickTiming{0, 0, per / o_.budget_den, 3});
    watch_.set_limit(timeout_counts(c.core.period, o_.counter_hz, kLinkTimeoutPeriods));
    hello_.configured = 1;
    hello_.state = static_cast<std::uint8_t>(app_.supervisor().state());
    link_.send(hello_);
  }

  // One control tick on the newest sensor frame; a timeout tick reuses the last one (its
  // readings are only held, never driven: the supervisor goes to fault first).
  void run_tick(std::uint32_t tick_no) {
    monitor_.tick_started(cycles_.now());
    TickStatus status;
    operator_.apply(status);
    status.link_fault = link_.fault() || timed_out_;
    status.overrun_fault = monitor_.fault();
    const wire::ActuatorFrame& f = app_.tick(tick_no, status, status.link_fault ? wire::kFwLinkError : 0u);
    monitor_.tick_finished(cycles_.now());
    if (monitor_.overrun_last_tick()) app_.add_fw_flags(wire::kFwOverrun);
    operator_.after_tick(app_.supervisor().state());
    events_.after_tick(monitor_, app_.supervisor(), [&](const wire::ErrorReport& e) { link_.send(e); });
    link_.send(f);
    if (++ticks_ % o_.status_every == 0u) {
      const wire::DecodeErrors& e = link_.errors();
      std::uint32_t uart_overruns = 0;
      if constexpr (requires { serial_.overruns(); }) uart_overruns = serial_.overruns();
      link_.send(wire::Status{ticks_, stack_used_(), monitor_.worst_duration(), monitor_.overruns(),
                              e.total() + link_.sequence().gaps() + link_.sequence().duplicates(), o_.counter_hz,
                              0, uart_overruns});
    }
  }

  Serial& serial_;
  Cycles& cycles_;
  StackUsed stack_used_;
  LockstepOptions o_;
  hal::HostLink<Serial> link_;
  hal::FrameHal hal_;
  ControlApp<hal::FrameHal> app_;
  TickMonitor monitor_{TickTiming{}};
  wire::Hello hello_{build_id(), 0, 0};
  std::uint32_t ticks_ = 0;
  EventReports events_;
  OperatorRequests operator_;  // stop/clear commands (start is automatic here)
  LinkWatch watch_;            // no frame for kLinkTimeoutPeriods while tracking: link fault
  bool timed_out_ = false;
};

}  // namespace wmm::fw
