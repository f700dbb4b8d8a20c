// Instructions per Controller::step() on the Cortex-M, counted by TIM2 under QEMU
// -icount shift=0 (one timer count per instruction), for the wheel laws paper and pe, over ticks
// of a smooth input sequence near home. Prints min / median / max; never asserts speed.
#include <array>
#include <cstdint>

#include "semihosting.hpp"
#include "text_out.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/core/paper_config.hpp"

namespace {

using namespace wmm::core;

// TIM2 counts instructions under QEMU -icount shift=0 (the HAL's counter; QEMU has no RCC to set up).
wmm::hal::stm32::TimerCycleCounter<> tim2() {
  namespace st = wmm::hal::stm32;
  return st::TimerCycleCounter<>(st::block<st::TimRegs>(st::addr::kTim2));
}
void timer_start() { tim2().start(); }
inline std::uint32_t now() { return tim2().now(); }

constexpr int kTicks = 501;
std::array<std::uint32_t, kTicks> g_counts{};

// Tick k of a smooth sequence: joints drift from home, seam errors shrink (integer steps only).
Inputs tick_inputs(int k) {
  Inputs in;
  const std::int32_t drift = k * 2000;  // 7.5e-6 rad per tick
  in.theta = {Angle::from_raw(Angle::from(2.35619449).raw() + drift), Angle::from_raw(Angle::from(-1.57079633).raw() - drift),
              Angle::from_raw(Angle::from(0.78539816).raw() + drift / 2)};
  in.e1 = SeamError::from_raw(SeamError::from(0.005).raw() - k * 40000);
  in.e2 = SeamError::from_raw(SeamError::from(0.004).raw() - k * 30000);
  in.e3 = Angle::from_raw(Angle::from(0.26).raw() - k * 50000);
  in.v_R = Speed::from(0.0075);
  in.omega_R = Rate::from(0.0);
  return in;
}

void bench(const char* name, WheelLaw law) {
  Controller ctl(paper_config(law));
  std::uint32_t saturations = 0;
  for (int k = 0; k < kTicks; ++k) {
    const Inputs in = tick_inputs(k);
    const std::uint32_t t0 = now();
    const Outputs o = ctl.step(in);
    const std::uint32_t t1 = now();
    asm volatile("" : : "r"(o.omega_rw.raw()) : "memory");
    g_counts[static_cast<std::size_t>(k)] = t1 - t0;
    saturations += o.saturations;
  }
  wmm::rt::sort_ascending(g_counts.data(), kTicks);
  wmm::rt::semihost_puts(name);
  wmm::rt::semihost_puts(": min ");
  wmm::rt::print_u32(g_counts[0]);
  wmm::rt::semihost_puts(" median ");
  wmm::rt::print_u32(g_counts[kTicks / 2]);
  wmm::rt::semihost_puts(" max ");
  wmm::rt::print_u32(g_counts[kTicks - 1]);
  wmm::rt::semihost_puts(" instructions per step (");
  wmm::rt::print_u32(static_cast<std::uint32_t>(kTicks));
  wmm::rt::semihost_puts(" ticks, saturations ");
  wmm::rt::print_u32(saturations);
  wmm::rt::semihost_puts(")\n");
}

}  // namespace

int main() {
  timer_start();
  const std::uint32_t a = now();
  const std::uint32_t b = now();
#if defined(__ARM_FP)
  wmm::rt::semihost_puts("core bench, Cortex-M4 (TIM2 @ icount shift=0; an empty measurement costs ");
#else
  wmm::rt::semihost_puts("core bench, Cortex-M3 (TIM2 @ icount shift=0; an empty measurement costs ");
#endif
  wmm::rt::print_u32(b - a);
  wmm::rt::semihost_puts(")\n");
  bench("paper", WheelLaw::paper);
  bench("pe   ", WheelLaw::pe);
  wmm::rt::semihost_puts("sizeof(Controller) ");
  wmm::rt::print_u32(static_cast<std::uint32_t>(sizeof(Controller)));
  wmm::rt::semihost_puts(" bytes, stack used ");
  wmm::rt::print_u32(wmm_rt_stack_used());
  wmm::rt::semihost_puts(" bytes\n");
  return 0;
}
