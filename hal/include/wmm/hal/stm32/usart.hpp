#pragma once
// USART (polled): 8N1, oversampling by 16. Reception never blocks; overrun errors are counted.
#include <cstddef>
#include <cstdint>

#include "wmm/hal/roles.hpp"
#include "wmm/hal/stm32/regs.hpp"

namespace wmm::hal::stm32 {

namespace usart_bits {
constexpr std::uint32_t kSrOre = 1u << 3, kSrRxne = 1u << 5, kSrTc = 1u << 6, kSrTxe = 1u << 7;
constexpr std::uint32_t kCr1Re = 1u << 2, kCr1Te = 1u << 3, kCr1Rxneie = 1u << 5, kCr1Ue = 1u << 13;
}  // namespace usart_bits

template <class Bus = Mmio>
class Usart {
 public:
  explicit Usart(UsartRegs& r) : r_(r) {}

  // Baud divisor rounded to nearest (BRR holds mantissa.fraction in sixteenths).
  void start(std::uint32_t pclk_hz, std::uint32_t baud) {
    using namespace usart_bits;
    Bus::write(r_.CR1, 0);
    Bus::write(r_.BRR, (pclk_hz + baud / 2u) / baud);
    Bus::write(r_.CR2, 0);
    Bus::write(r_.CR3, 0);
    Bus::write(r_.CR1, kCr1Ue | kCr1Te | kCr1Re);
  }

  void write(const std::uint8_t* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      while ((Bus::read(r_.SR) & usart_bits::kSrTxe) == 0u) {
      }
      Bus::write(r_.DR, p[i]);
    }
  }

  bool read(std::uint8_t& b) {
    const std::uint32_t sr = Bus::read(r_.SR);
    if ((sr & usart_bits::kSrOre) != 0u) ++overruns_;  // cleared by the DR read below
    if ((sr & usart_bits::kSrRxne) == 0u) return false;
    b = static_cast<std::uint8_t>(Bus::read(r_.DR) & 0xFFu);
    return true;
  }

  // RXNE raises the USART's interrupt line, so that a core sleeping in WFI wakes on a byte.
  void enable_rx_interrupt() { Bus::write(r_.CR1, Bus::read(r_.CR1) | usart_bits::kCr1Rxneie); }

  [[nodiscard]] std::uint32_t overruns() const { return overruns_; }

 private:
  UsartRegs& r_;
  std::uint32_t overruns_ = 0;
};
static_assert(hal::SerialLink<Usart<>>);

}  // namespace wmm::hal::stm32
