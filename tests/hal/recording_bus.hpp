#pragma once
// A bus for the board backends that records every register write (where, what, in order) on
// ordinary memory standing in for the peripherals.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wmm/hal/stm32/regs.hpp"

namespace wmm::hal::test {

struct Write {
  const volatile void* reg;
  std::uint32_t value;
};

struct RecordingBus {
  static inline std::vector<Write> log;
  static void write(stm32::Reg& r, std::uint32_t v) {
    log.push_back({&r, v});
    r = v;
  }
  static std::uint32_t read(const stm32::Reg& r) { return r; }
};

// Byte offset of a register inside its block, to compare write sequences readably.
template <class Block>
std::ptrdiff_t offset_in(const Block& b, const volatile void* reg) {
  return static_cast<const volatile char*>(reg) - reinterpret_cast<const volatile char*>(&b);
}

}  // namespace wmm::hal::test
