#pragma once
// Consistent Overhead Byte Stuffing: the encoded block holds no 0x00, so 0x00 delimits frames
// and a receiver that lost sync recovers at the next delimiter.
#include <cstddef>
#include <cstdint>

namespace wmm::wire {

// Worst-case encoded size of n bytes (without the delimiter).
constexpr std::size_t cobs_max_encoded(std::size_t n) { return n + n / 254u + 1u; }

// Encodes src into dst; returns the encoded length, or 0 if cap is below cobs_max_encoded(n).
constexpr std::size_t cobs_encode(const std::uint8_t* src, std::size_t n, std::uint8_t* dst,
                                  std::size_t cap) {
  if (cap < cobs_max_encoded(n)) return 0;
  std::size_t code_at = 0;
  std::size_t out = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (src[i] == 0u) {
      dst[code_at] = code;
      code_at = out++;
      code = 1;
    } else {
      dst[out++] = src[i];
      // A full block ends without an implied zero; open the next one only if data follows.
      if (++code == 0xFFu && i + 1u < n) {
        dst[code_at] = code;
        code_at = out++;
        code = 1;
      }
    }
  }
  dst[code_at] = code;
  return out;
}

// Decodes n encoded bytes (no delimiter) into dst; dst may equal src (decoding in place).
// Returns false on a 0x00 inside the block, a block running past the end, or dst too small.
constexpr bool cobs_decode(const std::uint8_t* src, std::size_t n, std::uint8_t* dst,
                           std::size_t cap, std::size_t& out_len) {
  std::size_t in = 0;
  std::size_t out = 0;
  while (in < n) {
    const std::uint8_t code = src[in++];
    if (code == 0u) return false;
    for (std::uint8_t i = 1; i < code; ++i) {
      if (in >= n || src[in] == 0u || out >= cap) return false;
      dst[out++] = src[in++];
    }
    if (code != 0xFFu && in < n) {
      if (out >= cap) return false;
      dst[out++] = 0;
    }
  }
  out_len = out;
  return true;
}

}  // namespace wmm::wire
