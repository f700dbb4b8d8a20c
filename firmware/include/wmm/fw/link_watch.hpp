#pragma once
// Firmware-side link timeout (QEMU image): while tracking, no frame from the host for
// kLinkTimeoutPeriods control periods is a link fault. Time comes from a free-running 32-bit
// counter; expired() accumulates the wrap-safe differences between calls, so it must be called
// at least once per counter wrap (4.29 s at QEMU's 1 GHz TIM2): the USART link wakes every
// 10 ms for this.
#include <cstdint>

#include "wmm/core/controller.hpp"

namespace wmm::fw {

// 500 periods = 5 s at the paper's 10 ms. PIL runs QEMU without -icount, so this is host time:
// generous, for slow or loaded hosts (the host side gives up after 2 s per tick anyway).
constexpr std::uint32_t kLinkTimeoutPeriods = 500;

// Counter counts in `periods` control periods of length t (t.raw() in 2^-30 s).
constexpr std::uint64_t timeout_counts(core::Period t, std::uint32_t counter_hz, std::uint32_t periods) {
  const std::int64_t raw = t.raw();
  if (raw <= 0) return 0;
  const std::uint64_t per = (static_cast<std::uint64_t>(raw) * counter_hz) >> 30;  // < 2^61 for T ≤ 2 s
  return per * periods;
}

class LinkWatch {
 public:
  // limit 0: never expires.
  void set_limit(std::uint64_t counts) { limit_ = counts; }
  // A frame arrived (or the watch is not armed): quiet time starts again from now.
  void restart(std::uint32_t now) {
    last_ = now;
    quiet_ = 0;
  }
  // True once the quiet time since restart() reaches the limit.
  bool expired(std::uint32_t now) {
    quiet_ += static_cast<std::uint32_t>(now - last_);
    last_ = now;
    return limit_ != 0u && quiet_ >= limit_;
  }
  [[nodiscard]] std::uint64_t quiet() const { return quiet_; }
  [[nodiscard]] std::uint64_t limit() const { return limit_; }

 private:
  std::uint64_t limit_ = 0, quiet_ = 0;
  std::uint32_t last_ = 0;
};

}  // namespace wmm::fw
