// Reset handler and vector table for the STM32F405 (and QEMU's netduinoplus2).
#include <array>
#include <cstdint>

extern "C" {
// Defined by the linker script (netduinoplus2.ld) and the C runtime ABI, names and types included:
// section bounds to copy, clear and walk, and the initial stack pointer.
// NOLINTBEGIN(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp,cppcoreguidelines-avoid-non-const-global-variables,cppcoreguidelines-avoid-c-arrays)
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack, _sstack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// NOLINTEND(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp,cppcoreguidelines-avoid-non-const-global-variables,cppcoreguidelines-avoid-c-arrays)
int main();

// The semihosting library overrides this for QEMU images; on the board, a stop is a hang
// that the watchdog turns into a reset.
__attribute__((weak, noreturn)) void wmm_rt_exit(int) {
  for (;;) {
  }
}

// Weak so that firmware and test images can install their own handlers by name.
void Default_Handler() {
  wmm_rt_exit(0x7f);
}
// A macro: alias() takes the handler's name as a string, and each handler needs a declaration of its own.
#define WMM_WEAK_HANDLER(name) void name() __attribute__((weak, alias("Default_Handler")))  // NOLINT(cppcoreguidelines-macro-usage)
WMM_WEAK_HANDLER(NMI_Handler);
WMM_WEAK_HANDLER(HardFault_Handler);
WMM_WEAK_HANDLER(MemManage_Handler);
WMM_WEAK_HANDLER(BusFault_Handler);
WMM_WEAK_HANDLER(UsageFault_Handler);
WMM_WEAK_HANDLER(SVC_Handler);
WMM_WEAK_HANDLER(DebugMon_Handler);
WMM_WEAK_HANDLER(PendSV_Handler);
WMM_WEAK_HANDLER(SysTick_Handler);
WMM_WEAK_HANDLER(TIM2_IRQHandler);
WMM_WEAK_HANDLER(TIM6_DAC_IRQHandler);
WMM_WEAK_HANDLER(TIM7_IRQHandler);
WMM_WEAK_HANDLER(USART1_IRQHandler);
WMM_WEAK_HANDLER(USART2_IRQHandler);

// Paint value for the stack watermark (wmm_rt_stack_used).
constexpr std::uint32_t kStackPaint = 0x5AC4'5AC4u;

[[noreturn]] void Reset_Handler() {
  // Paint the free RAM between .bss and the current stack pointer for the stack watermark.
  const std::uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = &_sbss; p < sp - 16; ++p) *p = kStackPaint;
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
#if defined(__ARM_FP)
  // CPACR: full access to CP10/CP11 so that the FPU instructions do not fault.
  volatile std::uint32_t& cpacr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast,performance-no-int-to-ptr): MMIO (the runtime does not use the HAL)
  cpacr = cpacr | (0xFu << 20);
  asm volatile("dsb\n\tisb" ::: "memory");
#endif
  for (auto* f = &__init_array_start[0]; f < &__init_array_end[0]; ++f) (*f)();
  wmm_rt_exit(main());  // noreturn
}

// Bytes of stack ever used since reset: the deepest word no longer holding the paint.
std::uint32_t wmm_rt_stack_used() {
  const std::uint32_t* p = &_ebss;
  while (p < &_estack && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(sizeof(std::uint32_t) * static_cast<std::uintptr_t>(&_estack - p));
}

using Vector = void (*)();
constexpr int kIrqCount = 82;

__attribute__((section(".isr_vector"), used)) const std::array<Vector, 16 + kIrqCount> g_vectors = {
    reinterpret_cast<Vector>(&_estack),  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast): word 0 of the Cortex-M vector table is the initial stack pointer
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr, nullptr, nullptr, nullptr,
    SVC_Handler,
    DebugMon_Handler,
    nullptr,
    PendSV_Handler,
    SysTick_Handler,
    // IRQ 0..81; the ones we use are named, the rest fall to Default_Handler.
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 0-4
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 5-9
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 10-14
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 15-19
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 20-24
    Default_Handler, Default_Handler, Default_Handler, TIM2_IRQHandler, Default_Handler,  // 25-29
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 30-34
    Default_Handler, Default_Handler, USART1_IRQHandler, USART2_IRQHandler, Default_Handler,  // 35-39
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 40-44
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 45-49
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, TIM6_DAC_IRQHandler,  // 50-54
    TIM7_IRQHandler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 55-59
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 60-64
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 65-69
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 70-74
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,  // 75-79
    Default_Handler, Default_Handler,                                                    // 80-81
};
}
