#pragma once
// Tick timer (SysTick), watchdog (IWDG) and cycle counters (DWT on the board, TIM2 under QEMU,
// which does not model the DWT).
#include <cstdint>

#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/regs.hpp"
#include "wmm/hal/stm32/timer_bits.hpp"

namespace wmm::hal::stm32 {

// SysTick at `hz`; the interrupt handler calls on_interrupt(), the main loop take().
template <class Bus = Mmio>
class SysTickTimer {
 public:
  SysTickTimer(SysTickRegs& r, std::uint32_t core_hz) : r_(r), core_hz_(core_hz) {}
  void start(std::uint32_t hz) {
    Bus::write(r_.CTRL, 0);
    Bus::write(r_.LOAD, core_hz_ / hz - 1u);
    Bus::write(r_.VAL, 0);
    Bus::write(r_.CTRL, 0x7u);  // CLKSOURCE = core, TICKINT, ENABLE
  }
  void on_interrupt() { pending_ = pending_ + 1u; }
  // Number of periods elapsed since the last take() (0: not yet; >1: periods were missed).
  std::uint32_t take() {
    const std::uint32_t p = pending_;
    if (p != 0u) pending_ = pending_ - p;  // single writer per side: ISR adds, main subtracts
    return p;
  }

 private:
  SysTickRegs& r_;
  std::uint32_t core_hz_;
  volatile std::uint32_t pending_ = 0;
};
static_assert(hal::TickTimer<SysTickTimer<>>);

// Independent watchdog on the 32 kHz LSI: prescaler /32 gives 1 ms per count, up to 4095 ms.
template <class Bus = Mmio>
class IndependentWatchdog {
 public:
  explicit IndependentWatchdog(IwdgRegs& r) : r_(r) {}
  void start(std::uint32_t timeout_ms) {
    if (timeout_ms > 4095u) timeout_ms = 4095u;
    if (timeout_ms == 0u) timeout_ms = 1u;
    Bus::write(r_.KR, 0x5555u);  // unlock PR and RLR
    Bus::write(r_.PR, 3u);       // /32
    Bus::write(r_.RLR, timeout_ms);
    Bus::write(r_.KR, 0xAAAAu);  // reload
    Bus::write(r_.KR, 0xCCCCu);  // start; cannot be stopped until reset
  }
  void kick() { Bus::write(r_.KR, 0xAAAAu); }

 private:
  IwdgRegs& r_;
};
static_assert(hal::Watchdog<IndependentWatchdog<>>);

// DWT cycle counter (core clock).
template <class Bus = Mmio>
class DwtCycleCounter {
 public:
  DwtCycleCounter(DwtRegs& dwt, Reg& demcr) : dwt_(dwt), demcr_(demcr) {}
  void start() {
    Bus::write(demcr_, Bus::read(demcr_) | (1u << 24));  // TRCENA
    Bus::write(dwt_.CYCCNT, 0);
    Bus::write(dwt_.CTRL, Bus::read(dwt_.CTRL) | 1u);    // CYCCNTENA
  }
  std::uint32_t now() { return Bus::read(dwt_.CYCCNT); }

 private:
  DwtRegs& dwt_;
  Reg& demcr_;
};
static_assert(hal::CycleCounter<DwtCycleCounter<>>);

// A 32-bit general-purpose timer (TIM2/TIM5) free-running at its input clock.
template <class Bus = Mmio>
class TimerCycleCounter {
 public:
  explicit TimerCycleCounter(TimRegs& t) : t_(t) {}
  void start() {
    Bus::write(t_.CR1, 0);
    Bus::write(t_.PSC, 0);
    Bus::write(t_.ARR, 0xFFFF'FFFFu);
    Bus::write(t_.EGR, tim_bits::kEgrUg);
    Bus::write(t_.CR1, tim_bits::kCr1Cen);
  }
  std::uint32_t now() { return Bus::read(t_.CNT); }

 private:
  TimRegs& t_;
};
static_assert(hal::CycleCounter<TimerCycleCounter<>>);

// One GPIO output pin (BSRR writes are atomic: no read-modify-write of ODR).
template <class Bus = Mmio>
class GpioOutput {
 public:
  GpioOutput(GpioRegs& g, std::uint32_t pin) : g_(g), pin_(pin) {}
  void start() {
    Bus::write(g_.BSRR, 1u << (pin_ + 16u));  // low before it becomes an output
    const std::uint32_t m = Bus::read(g_.MODER) & ~(3u << (2u * pin_));
    Bus::write(g_.MODER, m | (1u << (2u * pin_)));
  }
  void set(bool on) { Bus::write(g_.BSRR, on ? (1u << pin_) : (1u << (pin_ + 16u))); }

 private:
  GpioRegs& g_;
  std::uint32_t pin_;
};
static_assert(hal::TorchOutput<GpioOutput<>>);

}  // namespace wmm::hal::stm32
