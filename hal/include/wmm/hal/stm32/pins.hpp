#pragma once
// The board's pin map, in one place: every pin the board image uses, named after its role, with
// its mode and alternate function (STM32F405 datasheet DS8626, table 9 "Alternate function
// mapping"). The board is assumed to carry the LQFP100 package (ports A..E): on the LQFP64
// part TIM1 CH2/CH3 would share PA9/PA10 with USART1 and TIM5 CH3 PA2 with USART2 TX.
//
// configure_pins() enables the GPIO port clocks (RCC AHB1ENR) and programs MODER, OTYPER,
// OSPEEDR, PUPDR and AFRL/AFRH by read-modify-write of only the bits of the listed pins.
#include <array>
#include <cstdint>

#include "wmm/hal/stm32/regs.hpp"

namespace wmm::hal::stm32 {

enum class Port : std::uint8_t { A = 0, B = 1, C = 2, D = 3, E = 4 };
enum class PinMode : std::uint8_t { input = 0, output = 1, alternate = 2, analog = 3 };
enum class PinSpeed : std::uint8_t { low = 0, medium = 1, fast = 2, high = 3 };
enum class PinPull : std::uint8_t { none = 0, up = 1, down = 2 };

enum class PinRole : std::uint8_t {
  host_tx, host_rx,          // USART1: host link / telemetry
  seam_tx, seam_rx,          // USART2: seam tracker
  enc_right_a, enc_right_b,  // TIM3 CH1/CH2, encoder mode
  enc_left_a, enc_left_b,    // TIM4 CH1/CH2, encoder mode
  pwm_right_in1, pwm_right_in2, pwm_left_in1, pwm_left_in2,  // TIM1 CH1..CH4 (H-bridges)
  servo1, servo2, servo3,    // TIM5 CH1..CH3 (servo pulses)
  servo1_fb, servo2_fb, servo3_fb,  // ADC1 IN10..IN12 (servo feedback potentiometers)
  torch,                     // torch relay, push-pull output, low = off
};

struct PinConfig {
  PinRole role;
  Port port;
  std::uint8_t pin;  // 0..15
  PinMode mode;
  std::uint8_t af;   // alternate function number (mode == alternate), else 0
  PinSpeed speed;
  PinPull pull;
};

namespace pin_af {
constexpr std::uint8_t kTim1 = 1, kTim3to5 = 2, kUsart1to3 = 7;
}

constexpr std::array<PinConfig, 19> kBoardPins{{
    {PinRole::host_tx, Port::A, 9, PinMode::alternate, pin_af::kUsart1to3, PinSpeed::fast, PinPull::none},
    {PinRole::host_rx, Port::A, 10, PinMode::alternate, pin_af::kUsart1to3, PinSpeed::fast, PinPull::up},
    {PinRole::seam_tx, Port::D, 5, PinMode::alternate, pin_af::kUsart1to3, PinSpeed::fast, PinPull::none},
    {PinRole::seam_rx, Port::D, 6, PinMode::alternate, pin_af::kUsart1to3, PinSpeed::fast, PinPull::up},
    {PinRole::enc_right_a, Port::A, 6, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::up},
    {PinRole::enc_right_b, Port::A, 7, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::up},
    {PinRole::enc_left_a, Port::B, 6, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::up},
    {PinRole::enc_left_b, Port::B, 7, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::up},
    {PinRole::pwm_right_in1, Port::E, 9, PinMode::alternate, pin_af::kTim1, PinSpeed::medium, PinPull::none},
    {PinRole::pwm_right_in2, Port::E, 11, PinMode::alternate, pin_af::kTim1, PinSpeed::medium, PinPull::none},
    {PinRole::pwm_left_in1, Port::E, 13, PinMode::alternate, pin_af::kTim1, PinSpeed::medium, PinPull::none},
    {PinRole::pwm_left_in2, Port::E, 14, PinMode::alternate, pin_af::kTim1, PinSpeed::medium, PinPull::none},
    {PinRole::servo1, Port::A, 0, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::none},
    {PinRole::servo2, Port::A, 1, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::none},
    {PinRole::servo3, Port::A, 2, PinMode::alternate, pin_af::kTim3to5, PinSpeed::low, PinPull::none},
    {PinRole::servo1_fb, Port::C, 0, PinMode::analog, 0, PinSpeed::low, PinPull::none},
    {PinRole::servo2_fb, Port::C, 1, PinMode::analog, 0, PinSpeed::low, PinPull::none},
    {PinRole::servo3_fb, Port::C, 2, PinMode::analog, 0, PinSpeed::low, PinPull::none},
    {PinRole::torch, Port::B, 5, PinMode::output, 0, PinSpeed::low, PinPull::none},
}};

constexpr const PinConfig& pin_of(PinRole role) {
  for (const PinConfig& p : kBoardPins) {
    if (p.role == role) return p;
  }
  return kBoardPins[0];  // unreachable for a role in the table (checked below)
}

namespace detail {
template <std::size_t N>
constexpr bool pins_unique_and_valid(const std::array<PinConfig, N>& t) {
  for (std::size_t i = 0; i < N; ++i) {
    if (t[i].pin > 15u || t[i].af > 15u || t[i].port > Port::E) return false;
    if (t[i].mode != PinMode::alternate && t[i].af != 0u) return false;
    for (std::size_t j = i + 1; j < N; ++j) {
      if (t[i].port == t[j].port && t[i].pin == t[j].pin) return false;  // one pin, one role
      if (t[i].role == t[j].role) return false;
    }
  }
  return true;
}
}  // namespace detail
static_assert(detail::pins_unique_and_valid(kBoardPins));
static_assert(pin_of(PinRole::torch).pin == 5 && pin_of(PinRole::torch).port == Port::B);

// RCC AHB1ENR bits of the ports a table uses (GPIOAEN = bit 0 ... GPIOEEN = bit 4).
template <std::size_t N>
constexpr std::uint32_t gpio_clock_bits(const std::array<PinConfig, N>& t) {
  std::uint32_t bits = 0;
  for (const PinConfig& p : t) bits |= 1u << static_cast<std::uint32_t>(p.port);
  return bits;
}

// ports[i] is the register block of Port i (A..E). Pins whose mode is output are set low in
// BSRR before MODER makes them outputs.
template <class Bus = Mmio, std::size_t N>
void configure_pins(RccRegs& rcc, const std::array<GpioRegs*, 5>& ports, const std::array<PinConfig, N>& t) {
  Bus::write(rcc.AHB1ENR, Bus::read(rcc.AHB1ENR) | gpio_clock_bits(t));
  (void)Bus::read(rcc.AHB1ENR);  // read back: the port clocks run before the first GPIO access
  for (const PinConfig& p : t) {
    GpioRegs& g = *ports[static_cast<std::size_t>(p.port)];
    const std::uint32_t two = 2u * p.pin;
    const std::uint32_t m2 = 3u << two;
    if (p.mode == PinMode::output) Bus::write(g.BSRR, 1u << (p.pin + 16u));
    Bus::write(g.OTYPER, Bus::read(g.OTYPER) & ~(1u << p.pin));  // push-pull
    Bus::write(g.OSPEEDR, (Bus::read(g.OSPEEDR) & ~m2) | (static_cast<std::uint32_t>(p.speed) << two));
    Bus::write(g.PUPDR, (Bus::read(g.PUPDR) & ~m2) | (static_cast<std::uint32_t>(p.pull) << two));
    if (p.mode == PinMode::alternate) {
      // AF before MODER: the pin never drives another function on the way.
      Reg& afr = p.pin < 8u ? g.AFRL : g.AFRH;
      const std::uint32_t four = 4u * (p.pin & 7u);
      Bus::write(afr, (Bus::read(afr) & ~(0xFu << four)) | (std::uint32_t{p.af} << four));
    }
    Bus::write(g.MODER, (Bus::read(g.MODER) & ~m2) | (static_cast<std::uint32_t>(p.mode) << two));
  }
}

}  // namespace wmm::hal::stm32
