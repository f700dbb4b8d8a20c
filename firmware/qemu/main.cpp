// QEMU netduinoplus2 image for processor-in-the-loop: the board's application tick, with the
// sensors and actuators behind the host link on USART1 (lockstep: one sensor frame in, one
// actuator frame out). QEMU does not model the RCC, so there is no clock set-up to do.
#include "semihosting.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/fw/build_id.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"

namespace {

using namespace wmm;
namespace st = hal::stm32;

constexpr std::uint32_t kStatusEvery = 100;  // ticks between Status frames
constexpr std::uint32_t kTim2Hz = 1'000'000'000u;  // QEMU's stm32f2xx timer runs at 1 GHz virtual

st::Usart<> g_uart(st::block<st::UsartRegs>(st::addr::kUsart1));
hal::HostLink<st::Usart<>> g_link(g_uart);
hal::FrameHal g_hal(g_link.sensor());

}  // namespace

int main() {
  st::TimerCycleCounter<> cycles(st::block<st::TimRegs>(st::addr::kTim2));
  cycles.start();
  g_uart.start(84'000'000u, 115'200u);  // QEMU ignores the rate; the board would not

  fw::SupervisorLimits limits;
  limits.auto_start = true;  // the host's scenario starts at tick 0
  static fw::ControlApp<hal::FrameHal> app(g_hal, limits);
  fw::TickMonitor monitor(fw::TickTiming{});  // lockstep: the host paces the ticks

  wire::Hello hello{fw::build_id(), 0, 0};
  g_link.send(hello);  // the receiver is on: the host may talk now

  std::uint32_t ticks = 0;
  for (;;) {
    switch (g_link.poll()) {
      case hal::LinkEvent::config: {
        const core::ConfigError err = core::validate(g_link.config());
        if (err != core::ConfigError::kOk) {
          g_link.report(wire::ErrorCode::bad_config, 0, 0, static_cast<std::uint32_t>(err));
          break;
        }
        app.configure(g_link.config());
        hello.configured = 1;
        hello.state = static_cast<std::uint8_t>(app.supervisor().state());
        g_link.send(hello);
        break;
      }
      case hal::LinkEvent::sensor: {
        monitor.tick_started(cycles.now());
        fw::TickStatus status;
        status.link_fault = g_link.fault();
        status.overrun_fault = monitor.fault();
        const wire::ActuatorFrame& f =
            app.tick(g_link.sensor().tick, status, g_link.fault() ? wire::kFwLinkError : 0u);
        monitor.tick_finished(cycles.now());
        g_link.send(f);
        if (++ticks % kStatusEvery == 0u) {
          const wire::DecodeErrors& e = g_link.errors();
          g_link.send(wire::Status{ticks, wmm_rt_stack_used(), monitor.worst_duration(), monitor.overruns(),
                                   e.total() + g_link.sequence().gaps() + g_link.sequence().duplicates(),
                                   kTim2Hz});
        }
        break;
      }
      case hal::LinkEvent::none: break;
    }
  }
}
