#pragma once
// The firmware's one main loop, for every image (the AP_HAL way): the board, the QEMU lockstep
// image and SITL differ only in their role backends (Hal), their serial link and their pacing
// policy; the loop never knows which it runs on. One pass of run_once():
//   1. the link: at most one frame (a config, an operator command, or a sensor frame for pacing);
//   2. pacing says whether a control tick is due, and its number;
//   3. the tick: monitor start → operator requests, overrun and link faults into TickStatus →
//      ControlApp::tick (sensors → supervisor → core → actuators) → monitor finish (its verdict
//      flags this tick's frame) → operator requests consumed → event reports (overrun, stop),
//      the actuator frame, the flight recorder's record, every status_every ticks a Status;
//   4. after a tick, pacing's after_tick (the board kicks its watchdog once per control tick).
// An accepted config (never while tracking) is also a start request, and is announced with a log
// header (images that record the flight log) or a Hello saying "configured".
#include <cstdint>
#include <optional>

#include "wmm/core/controller.hpp"
#include "wmm/fw/board_limits.hpp"
#include "wmm/fw/build_id.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/operator.hpp"
#include "wmm/fw/reports.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/wire/log.hpp"

namespace wmm::fw {

struct LoopOptions {
  std::uint32_t counter_hz = 0;      // rate of the cycle counter (Status.counter_hz)
  std::uint32_t status_every = 100;  // ticks between Status frames
  // The board's flight recorder: a LogRecord per tick and a LogHeader per accepted config, on
  // the same link (docs/telemetry.md).
  bool log_records = false;
  wire::LogSource source = wire::LogSource::board;
};

// When ticks run, and what the link's health means: the board's SysTick schedule, or lockstep
// (one tick per sensor frame, a link timeout while tracking).
template <class P, class Link>
concept Pacing = requires(P p, const P cp, const Link& link, hal::LinkEvent e, State s, std::uint32_t now,
                          core::Period t) {
  { p.due(e, link, s, now) } -> std::same_as<std::optional<std::uint32_t>>;
  { cp.link_fault(link) } -> std::same_as<bool>;
  { p.accept_period(t) } -> std::same_as<core::ConfigError>;
  p.configured(t);
  p.after_tick();
  { p.monitor() } -> std::same_as<TickMonitor&>;
};

// Hal: the roles ControlApp drives. Optional members the loop uses when present:
// wheels.set_encoder_checks() and wheels.counts() (the log's encoder counts), seam_link_errors(),
// uart_overruns(), stack_used().
template <TickRoles Hal, hal::SerialLink Serial, hal::CycleCounter Cycles, class Pace>
  requires Pacing<Pace, hal::HostLink<Serial>>
class MainLoop {
 public:
  MainLoop(Hal& hal, hal::HostLink<Serial>& link, Cycles& cycles, Pace& pacing, const LoopOptions& o)
      : hal_(hal), link_(link), cycles_(cycles), pacing_(pacing), o_(o), app_(hal, supervisor_limits(wire::BoardLimits{})) {}

  // A config of the image's own (the board's built-in one): applied as a received one would be,
  // but not a start request; then the Hello and (flight recorder) its log header.
  core::ConfigError boot_with(const wire::BoardConfig& c) {
    const core::ConfigError err = pacing_.accept_period(c.core.period);
    if (err != core::ConfigError::kOk) return err;
    apply(c);
    hello();
    if (o_.log_records) send_log_header(c.core);
    return err;
  }

  // The receiver is on: the host may talk now.
  void hello() { link_.send(wire::Hello{build_id(), app_.configured() ? std::uint8_t{1} : std::uint8_t{0}, state_byte()}); }

  void run_once() {
    const hal::LinkEvent event = link_.poll();
    switch (event) {
      case hal::LinkEvent::config: on_config(); break;
      case hal::LinkEvent::command: operator_.on_command(link_.command().code); break;
      case hal::LinkEvent::sensor:  // for pacing (lockstep); the board's host link carries none
      case hal::LinkEvent::none: break;
    }
    if (const std::optional<std::uint32_t> tick = pacing_.due(event, link_, app_.supervisor().state(), cycles_.now())) {
      run_tick(*tick);
      pacing_.after_tick();
    }
  }

  [[nodiscard]] const ControlApp<Hal>& app() const { return app_; }
  [[nodiscard]] const TickMonitor& monitor() const { return pacing_.monitor(); }
  [[nodiscard]] const wire::BoardConfig& config() const { return config_; }

 private:
  [[nodiscard]] std::uint8_t state_byte() const { return static_cast<std::uint8_t>(app_.supervisor().state()); }

  void on_config() {
    if (app_.supervisor().state() == State::tracking) return;  // never swap the law mid-weld
    const wire::BoardConfig& c = link_.config();
    wire::ErrorReport refusal = config_refusal(c);
    if (refusal.code == wire::ErrorCode::none) {
      const core::ConfigError err = pacing_.accept_period(c.core.period);
      if (err != core::ConfigError::kOk) refusal = {wire::ErrorCode::bad_config, 0, 0, static_cast<std::uint32_t>(err)};
    }
    if (refusal.code != wire::ErrorCode::none) {  // the image keeps the config it has
      link_.send(refusal);
      return;
    }
    apply(c);
    if (o_.log_records) {
      send_log_header(c.core);
    } else {
      link_.send(wire::Hello{build_id(), 1, state_byte()});
    }
    operator_.on_start();  // a config from the operator's station means "weld with this"
  }

  void send_log_header(const core::Config& c) {
    wire::LogHeader h;
    h.build_id = build_id();
    h.source = o_.source;
    h.config = c;
    link_.send(h);
  }

  void apply(const wire::BoardConfig& c) {
    config_ = c;
    app_.configure(c.core);
    app_.set_limits(c.limits);
    if constexpr (requires { hal_.wheels.set_encoder_checks(encoder_checks(c.limits)); }) {
      hal_.wheels.set_encoder_checks(encoder_checks(c.limits));
    }
    pacing_.configured(c.core.period);
  }

  void run_tick(std::uint32_t tick_no) {
    TickMonitor& timing = pacing_.monitor();
    timing.tick_started(cycles_.now());
    TickStatus status;
    operator_.apply(status);
    status.overrun_fault = timing.fault();
    status.link_fault = pacing_.link_fault(link_);
    const wire::ActuatorFrame& f = app_.tick(tick_no, status, status.link_fault ? wire::kFwLinkError : 0u);
    timing.tick_finished(cycles_.now());
    // After tick_finished: kFwOverrun covers a late start and a long tick of this same tick.
    if (timing.overrun_last_tick()) app_.add_fw_flags(wire::kFwOverrun);
    operator_.after_tick(app_.supervisor().state());
    events_.after_tick(timing, app_.supervisor(), [&](const wire::ErrorReport& e) { link_.send(e); });
    link_.send(f);
    if (o_.log_records) {
      std::array<std::int32_t, 2> counts{0, 0};
      if constexpr (requires { hal_.wheels.counts(); }) counts = hal_.wheels.counts();
      link_.send(wire::make_log_record(tick_no, app_.last_inputs(), counts, app_.last_sensor_valid(),
                                       app_.last_outputs(), app_.last_stepped(), f.state, f.fw_flags));
    }
    if (++ticks_ % o_.status_every == 0u) send_status();
  }

  void send_status() {
    const TickMonitor& timing = pacing_.monitor();
    const wire::SequenceCheck& sq = link_.sequence();
    link_.send(wire::Status{ticks_, stack_used(hal_), timing.worst_duration(), timing.overruns(),
                            link_.errors().total() + sq.gaps() + sq.duplicates(), o_.counter_hz,
                            seam_link_errors(hal_), uart_overruns(hal_)});
  }
  // The Hal's optional figures for Status; 0 where it has none.
  static std::uint32_t stack_used(const Hal& h) {
    if constexpr (requires { h.stack_used(); }) return h.stack_used();
    return 0;
  }
  static std::uint32_t seam_link_errors(const Hal& h) {
    if constexpr (requires { h.seam_link_errors(); }) return h.seam_link_errors();
    return 0;
  }
  static std::uint32_t uart_overruns(const Hal& h) {
    if constexpr (requires { h.uart_overruns(); }) return h.uart_overruns();
    return 0;
  }

  Hal& hal_;
  hal::HostLink<Serial>& link_;
  Cycles& cycles_;
  Pace& pacing_;
  LoopOptions o_;
  wire::BoardConfig config_{};
  ControlApp<Hal> app_;
  std::uint32_t ticks_ = 0;
  OperatorRequests operator_;
  EventReports events_;
};

}  // namespace wmm::fw
