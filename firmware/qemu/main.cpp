// QEMU netduinoplus2 image for processor-in-the-loop: the board's application tick, with the
// sensors and actuators behind the host link (lockstep: one sensor frame in, one actuator
// frame out). The link is USART1, or semihosting files when QEMU's semihosting command line
// reads "wmm semihost IN OUT" (the faster transport). QEMU does not model the RCC, so there
// is no clock set-up to do.
#include <array>
#include <cstdint>
#include <cstring>

#include "semihosting.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/fw/build_id.hpp"
#include "wmm/fw/control_app.hpp"
#include "wmm/fw/link_watch.hpp"
#include "wmm/fw/operator.hpp"
#include "wmm/fw/reports.hpp"
#include "wmm/fw/tick_monitor.hpp"
#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/link/semihost_serial.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"

namespace {

using namespace wmm;
namespace st = hal::stm32;

constexpr std::uint32_t kStatusEvery = 100;        // ticks between Status frames
constexpr std::uint32_t kTim2Hz = 1'000'000'000u;  // QEMU's STM32 timers count at 1 GHz virtual

template <class Serial>
[[noreturn]] void serve(Serial& serial, st::TimerCycleCounter<>& cycles) {
  static hal::HostLink<Serial> link(serial);
  static hal::FrameHal hal(link.sensor());
  fw::SupervisorLimits limits;
  limits.auto_start = true;  // the host's scenario starts at tick 0
  static fw::ControlApp<hal::FrameHal> app(hal, limits);
  fw::TickMonitor monitor(fw::TickTiming{});  // lockstep: the host paces the ticks

  wire::Hello hello{fw::build_id(), 0, 0};
  link.send(hello);  // the receiver is on: the host may talk now

  std::uint32_t ticks = 0;
  fw::EventReports events;
  fw::OperatorRequests operator_requests;  // stop/clear commands (start is automatic here)
  fw::LinkWatch watch;                     // no frame for kLinkTimeoutPeriods while tracking: link fault
  bool timed_out = false;

  // One control tick on the newest sensor frame; a timeout tick reuses the last one (its
  // readings are only held, never driven: the supervisor goes to fault first).
  auto run_tick = [&](std::uint32_t tick_no) {
    monitor.tick_started(cycles.now());
    fw::TickStatus status;
    operator_requests.apply(status);
    status.link_fault = link.fault() || timed_out;
    status.overrun_fault = monitor.fault();
    const wire::ActuatorFrame& f = app.tick(tick_no, status, status.link_fault ? wire::kFwLinkError : 0u);
    monitor.tick_finished(cycles.now());
    if (monitor.overrun_last_tick()) app.add_fw_flags(wire::kFwOverrun);  // never in lockstep
    operator_requests.after_tick(app.supervisor().state());
    events.after_tick(monitor, app.supervisor(), [&](const wire::ErrorReport& e) { link.send(e); });
    link.send(f);
    if (++ticks % kStatusEvery == 0u) {
      const wire::DecodeErrors& e = link.errors();
      std::uint32_t uart_overruns = 0;
      if constexpr (requires { serial.overruns(); }) uart_overruns = serial.overruns();
      link.send(wire::Status{ticks, wmm_rt_stack_used(), monitor.worst_duration(), monitor.overruns(),
                             e.total() + link.sequence().gaps() + link.sequence().duplicates(), kTim2Hz, 0,
                             uart_overruns});
    }
  };

  for (;;) {
    const hal::LinkEvent event = link.poll();
    switch (event) {
      case hal::LinkEvent::config: {
        const core::ConfigError err = core::validate(link.config());
        if (err != core::ConfigError::kOk) {
          link.send(wire::ErrorReport{wire::ErrorCode::bad_config, 0, 0, static_cast<std::uint32_t>(err)});
          break;
        }
        app.configure(link.config());
        watch.set_limit(fw::timeout_counts(link.config().period, kTim2Hz, fw::kLinkTimeoutPeriods));
        hello.configured = 1;
        hello.state = static_cast<std::uint8_t>(app.supervisor().state());
        link.send(hello);
        break;
      }
      case hal::LinkEvent::command: operator_requests.on_command(link.command().code); break;
      case hal::LinkEvent::sensor: run_tick(link.sensor().tick); break;
      case hal::LinkEvent::none: break;
    }
    // Quiet time counts only while tracking and from the last frame.
    const std::uint32_t now = cycles.now();
    if (event != hal::LinkEvent::none || app.supervisor().state() != fw::State::tracking) {
      watch.restart(now);
    } else if (!timed_out && watch.expired(now)) {
      timed_out = true;
      run_tick(link.sensor().tick + 1u);  // → fault (cause link), ErrorReport fault, torch off
    }
  }
}

// USART1 that sleeps in WFI while no byte is there, instead of spinning on SR: under QEMU the
// spinning vCPU starves the I/O thread that delivers the next byte. Interrupts stay masked
// (PRIMASK): a pending USART1 interrupt only wakes the core, and is cleared before sleeping.
// SysTick (100 Hz) wakes it too, so that read() returns false at least every 10 ms and the
// link timeout is checked while no byte comes.
class SleepingUsart {
 public:
  explicit SleepingUsart(st::Usart<>& u) : u_(u) {}
  void start() {
    asm volatile("cpsid i" ::: "memory");
    u_.enable_rx_interrupt();
    st::block<st::Reg>(kNvicIser1) = kUsart1Bit;
    static st::SysTickTimer<> wake(st::block<st::SysTickRegs>(st::addr::kSysTick), kQemuSysclkHz);
    wake.start(100);  // its handler never runs (PRIMASK): the pending exception only wakes WFI
  }
  void write(const std::uint8_t* p, std::size_t n) { u_.write(p, n); }
  [[nodiscard]] std::uint32_t overruns() const { return u_.overruns(); }
  bool read(std::uint8_t& b) {
    if (u_.read(b)) return true;
    st::block<st::Reg>(kNvicIcpr1) = kUsart1Bit;  // forget the last byte's wake-up...
    st::block<st::Reg>(kScbIcsr) = kPendStClr;    // ...and the last SysTick's...
    if (u_.read(b)) return true;  // ...but not one that came meanwhile
    asm volatile("dsb\n\twfi" ::: "memory");
    return u_.read(b);
  }

 private:
  static constexpr std::uintptr_t kNvicIser1 = 0xE000E104u, kNvicIcpr1 = 0xE000E284u, kScbIcsr = 0xE000ED04u;
  static constexpr std::uint32_t kUsart1Bit = 1u << (37 - 32);  // USART1 is IRQ 37
  static constexpr std::uint32_t kPendStClr = 1u << 25;
  static constexpr std::uint32_t kQemuSysclkHz = 168'000'000u;  // netduinoplus2 SYSCLK (SysTick core clock)
  st::Usart<>& u_;
};

// "wmm semihost IN OUT": splits the command line in place; true if it asks for semihosting.
bool semihost_paths(char* line, const char*& in, const char*& out) {
  std::array<const char*, 4> words{};
  std::size_t n = 0;
  for (char* p = line; *p != '\0' && n < 4;) {
    while (*p == ' ') *p++ = '\0';
    if (*p == '\0') break;
    words[n++] = p;
    while (*p != '\0' && *p != ' ') ++p;
  }
  if (n != 4 || std::strcmp(words[1], "semihost") != 0) return false;
  in = words[2];
  out = words[3];
  return true;
}

}  // namespace

int main() {
  st::TimerCycleCounter<> cycles(st::block<st::TimRegs>(st::addr::kTim2));
  cycles.start();
  static std::array<char, 256> cmdline{};
  const char* in = nullptr;
  const char* out = nullptr;
  if (rt::semihost_cmdline(cmdline.data(), cmdline.size()) > 0 && semihost_paths(cmdline.data(), in, out)) {
    static hal::SemihostSerial serial(in, out);
    if (!serial.ok()) {
      rt::semihost_puts("wmm_qemu: cannot open the semihosting link files\n");
      return 3;
    }
    serve(serial, cycles);
  }
  static st::Usart<> uart(st::block<st::UsartRegs>(st::addr::kUsart1));
  uart.start(84'000'000u, 115'200u);  // QEMU ignores the rate; the board would not
  static SleepingUsart link_uart(uart);
  link_uart.start();
  serve(link_uart, cycles);
}
