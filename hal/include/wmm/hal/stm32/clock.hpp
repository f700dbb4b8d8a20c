#pragma once
// System clock: 8 MHz HSE → PLL → 168 MHz SYSCLK, APB1 42 MHz, APB2 84 MHz, flash 5 wait
// states. Every wait on a ready bit is bounded: without a crystal (or under QEMU, which does
// not model the RCC) it gives up and leaves the core on the 16 MHz HSI.
#include <cstdint>

#include "wmm/hal/stm32/regs.hpp"

namespace wmm::hal::stm32 {

struct ClockResult {
  bool pll = false;             // true: running from the PLL at 168 MHz
  std::uint32_t sysclk_hz = 16'000'000u;
  std::uint32_t apb1_timer_hz = 16'000'000u, apb2_timer_hz = 16'000'000u;
  std::uint32_t apb1_hz = 16'000'000u, apb2_hz = 16'000'000u;
};

namespace rcc_bits {
constexpr std::uint32_t kCrHseOn = 1u << 16, kCrHseRdy = 1u << 17, kCrPllOn = 1u << 24, kCrPllRdy = 1u << 25;
// cppcheck-suppress badBitmaskCheck ; (0u << 16) spells out the PLLP field (0 = /2)
constexpr std::uint32_t kPllcfgr = 8u | (336u << 6) | (0u << 16) | (1u << 22) | (7u << 24);  // M8 N336 P2 HSE Q7
constexpr std::uint32_t kCfgrPpre1Div4 = 5u << 10, kCfgrPpre2Div2 = 4u << 13;
constexpr std::uint32_t kCfgrSwPll = 2u, kCfgrSwsMask = 3u << 2, kCfgrSwsPll = 2u << 2;
constexpr std::uint32_t kFlashAcr = 5u | (1u << 8) | (1u << 9) | (1u << 10);  // 5 WS, prefetch, I/D caches
}  // namespace rcc_bits

template <class Bus = Mmio>
ClockResult clock_setup(RccRegs& rcc, FlashRegs& flash, std::uint32_t max_polls = 100'000u) {
  using namespace rcc_bits;
  auto wait = [&](const Reg& r, std::uint32_t mask, std::uint32_t value) {
    for (std::uint32_t i = 0; i < max_polls; ++i) {
      if ((Bus::read(r) & mask) == value) return true;
    }
    return false;
  };
  ClockResult hsi;
  Bus::write(rcc.CR, Bus::read(rcc.CR) | kCrHseOn);
  if (!wait(rcc.CR, kCrHseRdy, kCrHseRdy)) return hsi;
  Bus::write(rcc.PLLCFGR, kPllcfgr);
  Bus::write(rcc.CR, Bus::read(rcc.CR) | kCrPllOn);
  if (!wait(rcc.CR, kCrPllRdy, kCrPllRdy)) return hsi;
  Bus::write(flash.ACR, kFlashAcr);  // wait states before the clock goes up
  Bus::write(rcc.CFGR, kCfgrPpre1Div4 | kCfgrPpre2Div2);
  Bus::write(rcc.CFGR, kCfgrPpre1Div4 | kCfgrPpre2Div2 | kCfgrSwPll);
  if (!wait(rcc.CFGR, kCfgrSwsMask, kCfgrSwsPll)) return hsi;
  return {true, 168'000'000u, 84'000'000u, 168'000'000u, 42'000'000u, 84'000'000u};
}

// Peripheral clocks the board image uses (GPIOA..C, TIM2..5, USART2 on APB1; TIM1, USART1,
// ADC1 on APB2).
template <class Bus = Mmio>
void enable_peripheral_clocks(RccRegs& rcc) {
  Bus::write(rcc.AHB1ENR, Bus::read(rcc.AHB1ENR) | 0x7u);
  Bus::write(rcc.APB1ENR, Bus::read(rcc.APB1ENR) | 0xFu | (1u << 17));
  Bus::write(rcc.APB2ENR, Bus::read(rcc.APB2ENR) | (1u << 0) | (1u << 4) | (1u << 8));
}

}  // namespace wmm::hal::stm32
