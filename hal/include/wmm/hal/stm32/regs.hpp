#pragma once
// STM32F405 register blocks (RM0090) as plain structs, and the bus policy backends write
// through. On the board a block is the peripheral's address; in tests it is ordinary memory
// and the bus records every access, so tests see what was written and in which order.
#include <cstddef>
#include <cstdint>

namespace wmm::hal::stm32 {

using Reg = volatile std::uint32_t;

struct TimRegs {
  Reg CR1, CR2, SMCR, DIER, SR, EGR, CCMR1, CCMR2, CCER, CNT, PSC, ARR, RCR, CCR1, CCR2, CCR3, CCR4,
      BDTR, DCR, DMAR, OR;
};
struct UsartRegs {
  Reg SR, DR, BRR, CR1, CR2, CR3, GTPR;
};
struct IwdgRegs {
  Reg KR, PR, RLR, SR;
};
struct SysTickRegs {
  Reg CTRL, LOAD, VAL, CALIB;
};
struct AdcRegs {
  Reg SR, CR1, CR2, SMPR1, SMPR2, JOFR1, JOFR2, JOFR3, JOFR4, HTR, LTR, SQR1, SQR2, SQR3, JSQR, JDR1,
      JDR2, JDR3, JDR4, DR;
};
struct GpioRegs {
  Reg MODER, OTYPER, OSPEEDR, PUPDR, IDR, ODR, BSRR, LCKR, AFRL, AFRH;
};
struct RccRegs {
  Reg CR, PLLCFGR, CFGR, CIR, AHB1RSTR, AHB2RSTR, AHB3RSTR, reserved0, APB1RSTR, APB2RSTR, reserved1,
      reserved2, AHB1ENR, AHB2ENR, AHB3ENR, reserved3, APB1ENR, APB2ENR;
};
struct FlashRegs {
  Reg ACR, KEYR, OPTKEYR, SR, CR, OPTCR;
};
struct DwtRegs {
  Reg CTRL, CYCCNT;
};

static_assert(offsetof(TimRegs, CCR1) == 0x34 && offsetof(TimRegs, BDTR) == 0x44);
static_assert(offsetof(UsartRegs, CR1) == 0x0C);
static_assert(offsetof(AdcRegs, JSQR) == 0x38 && offsetof(AdcRegs, DR) == 0x4C);
static_assert(offsetof(GpioRegs, BSRR) == 0x18);
static_assert(offsetof(RccRegs, AHB1ENR) == 0x30 && offsetof(RccRegs, APB2ENR) == 0x44);

// Peripheral addresses (RM0090 table 1); USART1 and TIM2 are also modelled by QEMU.
namespace addr {
constexpr std::uintptr_t kTim1 = 0x4001'0000u, kTim2 = 0x4000'0000u, kTim3 = 0x4000'0400u,
                         kTim4 = 0x4000'0800u, kTim5 = 0x4000'0C00u;
constexpr std::uintptr_t kUsart1 = 0x4001'1000u, kUsart2 = 0x4000'4400u;
constexpr std::uintptr_t kIwdg = 0x4000'3000u, kAdc1 = 0x4001'2000u, kRcc = 0x4002'3800u,
                         kFlash = 0x4002'3C00u;
constexpr std::uintptr_t kGpioA = 0x4002'0000u, kGpioB = 0x4002'0400u, kGpioC = 0x4002'0800u,
                         kGpioD = 0x4002'0C00u, kGpioE = 0x4002'1000u;
constexpr std::uintptr_t kSysTick = 0xE000'E010u, kDwt = 0xE000'1000u, kDemcr = 0xE000'EDFCu;
}  // namespace addr

template <class T>
T& block(std::uintptr_t a) {
  return *reinterpret_cast<T*>(a);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast,performance-no-int-to-ptr): MMIO, the one place an address becomes a register block
}

// Direct memory-mapped access: what the board and QEMU images use.
struct Mmio {
  static void write(Reg& r, std::uint32_t v) { r = v; }
  static std::uint32_t read(const Reg& r) { return r; }
};

}  // namespace wmm::hal::stm32
