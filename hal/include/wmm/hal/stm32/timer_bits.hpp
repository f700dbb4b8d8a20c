#pragma once
// Register bits of the STM32F4 general-purpose and advanced timers (RM0090 §17, §18) that the
// encoder, PWM, servo and cycle-counter backends program.
#include <cstdint>

namespace wmm::hal::stm32::tim_bits {

constexpr std::uint32_t kCr1Cen = 1u << 0, kCr1Arpe = 1u << 7;
constexpr std::uint32_t kSmcrEncoder3 = 3u;
constexpr std::uint32_t kCcmr1InputTi1Ti2 = (1u << 0) | (1u << 8);  // CC1S = TI1, CC2S = TI2
constexpr std::uint32_t kCcmr1Filter = (3u << 4) | (3u << 12);       // fCK_INT, N = 8
constexpr std::uint32_t kCcerCc2p = 1u << 5;                          // invert TI2: reverse count
constexpr std::uint32_t kEgrUg = 1u << 0;
constexpr std::uint32_t kOcPwm1 = 6u;  // OCxM = PWM mode 1
constexpr std::uint32_t kBdtrMoe = 1u << 15;

}  // namespace wmm::hal::stm32::tim_bits
