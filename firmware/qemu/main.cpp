// QEMU netduinoplus2 image for processor-in-the-loop: the board's application tick, with the
// sensors and actuators behind the host link (lockstep: one sensor frame in, one actuator
// frame out). The link is USART1, or semihosting files when QEMU's semihosting command line
// reads "wmm semihost IN OUT" (the faster transport). QEMU does not model the RCC, so there
// is no clock set-up to do.
#include <array>
#include <cstdint>
#include <cstring>

#include "semihost_serial.hpp"
#include "semihosting.hpp"
#include "wmm/fw/lockstep_node.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/hal/stm32/usart.hpp"

namespace {

using namespace wmm;
namespace st = hal::stm32;

template <class Serial>
[[noreturn]] void serve(Serial& serial, st::TimerCycleCounter<>& cycles) {
  using Roles = fw::QemuRoles<Serial, std::uint32_t (*)()>;
  static fw::LockstepNode<Serial, st::TimerCycleCounter<>, Roles> node(serial, cycles, fw::LockstepOptions{}, serial,
                                                                        &wmm_rt_stack_used);
  node.hello();
  for (;;) node.poll();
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
static_assert(hal::SerialLink<SleepingUsart>);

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
    static fw::SemihostSerial serial(in, out);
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
