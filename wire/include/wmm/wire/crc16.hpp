#pragma once
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor); check value of
// "123456789" is 0x29B1. Bitwise: frames are short and a table would cost 512 bytes of flash.
#include <cstddef>
#include <cstdint>

namespace wmm::wire {

constexpr std::uint16_t kCrcInit = 0xFFFFu;

constexpr std::uint16_t crc16_update(std::uint16_t crc, std::uint8_t byte) {
  std::uint32_t c = crc ^ (std::uint32_t{byte} << 8u);  // unsigned throughout: no int promotion
  for (int i = 0; i < 8; ++i) {
    c = (c & 0x8000u) != 0u ? ((c << 1u) ^ 0x1021u) : (c << 1u);
  }
  return static_cast<std::uint16_t>(c & 0xFFFFu);
}

constexpr std::uint16_t crc16(const std::uint8_t* data, std::size_t len, std::uint16_t crc = kCrcInit) {
  for (std::size_t i = 0; i < len; ++i) crc = crc16_update(crc, data[i]);
  return crc;
}

}  // namespace wmm::wire
