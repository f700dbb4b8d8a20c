#pragma once
// The lockstep firmware (wmm_qemu, and SITL in the host): fw::MainLoop with the sensors and
// actuators behind the host link (hal::FrameHal: one sensor frame in, one actuator frame out)
// and lockstep pacing. The QEMU image runs it on USART1 or semihosting; the host's SITL backend
// runs the same object on an in-memory serial and a simulated cycle counter
// (host_sim/pil/src/sitl_backend.cpp).
#include <cstdint>
#include <optional>
#include <utility>

#include "wmm/fw/link_watch.hpp"
#include "wmm/fw/main_loop.hpp"
#include "wmm/hal/link/host_link.hpp"

namespace wmm::fw {

struct LockstepOptions {
  std::uint32_t counter_hz = 1'000'000'000u;  // QEMU's STM32 timers count at 1 GHz virtual
  // Tick budget as a fraction 1/budget_den of the control period (0: none; lockstep under QEMU
  // runs on host time, so a budget there would measure the host).
  std::uint32_t budget_den = 0;
  std::uint32_t status_every = 100;  // ticks between Status frames
};

// One tick per sensor frame, numbered by it. While tracking, no frame for kLinkTimeoutPeriods
// is a link fault: one more tick runs on the last frame (its readings are only held, never
// driven: the supervisor goes to fault first). Every link problem is a fault (a lockstep link
// loses nothing).
class LockstepPacing {
 public:
  explicit LockstepPacing(const LockstepOptions& o) : o_(o) {}

  template <class Link>
  std::optional<std::uint32_t> due(hal::LinkEvent event, const Link& link, State state, std::uint32_t now) {
    if (event == hal::LinkEvent::sensor) {
      watch_.restart(now);
      return link.sensor().tick;
    }
    // Quiet time counts only while tracking and from the last frame.
    if (event != hal::LinkEvent::none || state != State::tracking) {
      watch_.restart(now);
    } else if (!timed_out_ && watch_.expired(now)) {
      timed_out_ = true;
      return link.sensor().tick + 1u;  // → fault (cause link), ErrorReport fault, torch off
    }
    return std::nullopt;
  }
  template <class Link>
  [[nodiscard]] bool link_fault(const Link& link) const {
    return link.fault() || timed_out_;
  }
  static core::ConfigError accept_period(core::Period) { return core::ConfigError::kOk; }
  void configured(core::Period t) {
    const auto per = static_cast<std::uint32_t>(timeout_counts(t, o_.counter_hz, 1));
    if (o_.budget_den != 0u) monitor_.set_timing(TickTiming{0, 0, per / o_.budget_den, 3});
    watch_.set_limit(timeout_counts(t, o_.counter_hz, kLinkTimeoutPeriods));
  }
  static void after_tick() {}
  TickMonitor& monitor() { return monitor_; }

 private:
  LockstepOptions o_;
  TickMonitor monitor_{TickTiming{}};
  LinkWatch watch_;
  bool timed_out_ = false;
};

// wmm_qemu's roles: the frame's (hal::FrameHal), and what the Status frame reports of the image.
// StackUsed: std::uint32_t() giving the stack watermark.
template <hal::SerialLink Serial, class StackUsed>
struct QemuRoles : hal::FrameHal {
  QemuRoles(const wire::SensorFrame& f, Serial& s, StackUsed used) : hal::FrameHal(f), serial(&s), stack(used) {}
  Serial* serial;
  StackUsed stack;
  [[nodiscard]] std::uint32_t stack_used() const { return stack(); }
  [[nodiscard]] std::uint32_t uart_overruns() const {
    if constexpr (requires { serial->overruns(); }) {
      return serial->overruns();
    } else {
      return 0;
    }
  }
};

// The link, the roles (built on the link's sensor frame and role_args) and lockstep pacing, for
// one fw::MainLoop: wmm_qemu with QemuRoles, SITL with its own (wmm/pil/sitl_roles.hpp).
template <hal::SerialLink Serial, hal::CycleCounter Cycles, TickRoles Roles>
class LockstepNode {
 public:
  template <class... RoleArgs>
  LockstepNode(Serial& serial, Cycles& cycles, const LockstepOptions& o, RoleArgs&&... role_args)
      : link_(serial), roles_(link_.sensor(), std::forward<RoleArgs>(role_args)...), pacing_(o),
        loop_(roles_, link_, cycles, pacing_, LoopOptions{o.counter_hz, o.status_every, false, wire::LogSource::qemu}) {}

  // The receiver is on: the host may talk now.
  void hello() { loop_.hello(); }
  // Handles what the link holds (at most one frame), then the link timeout.
  void poll() { loop_.run_once(); }

  [[nodiscard]] const ControlApp<Roles>& app() const { return loop_.app(); }
  [[nodiscard]] const TickMonitor& monitor() const { return loop_.monitor(); }

 private:
  hal::HostLink<Serial> link_;
  Roles roles_;
  LockstepPacing pacing_;
  MainLoop<Roles, Serial, Cycles, LockstepPacing> loop_;
};

}  // namespace wmm::fw
