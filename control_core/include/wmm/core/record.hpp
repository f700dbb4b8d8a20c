#pragma once
// Binary record of a controller run (docs/core.md, "Replay file"): a Config and per-tick Inputs
// as raw int32 words, little-endian. Written by the host (tests/core tool, wmm-sim), read by the
// replay program on host and on the Cortex-M (semihosting), so both see identical words.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wmm/core/interface.hpp"

namespace wmm::core::record {

inline constexpr std::uint32_t kMagic = 0x31524D57u;  // bytes "WMR1"
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::size_t kHeaderWords = 4;  // magic, version, config words, tick count
inline constexpr std::size_t kConfigWords = 29;
inline constexpr std::size_t kInputWords = 8;   // θ1 θ2 θ3 e1 e2 e3 v_R ω_R

using ConfigWords = std::array<std::int32_t, kConfigWords>;
using InputWords = std::array<std::int32_t, kInputWords>;

[[nodiscard]] ConfigWords encode(const Config& config);
// False if a word cannot be a Config (unknown wheel law, unknown robustness bits).
[[nodiscard]] bool decode(const ConfigWords& words, Config& config);
[[nodiscard]] InputWords encode(const Inputs& inputs);
[[nodiscard]] Inputs decode(const InputWords& words);

// Little-endian bytes <-> words (the file's byte order whatever the machine's).
[[nodiscard]] constexpr std::int32_t word_at(const unsigned char* p) {
  return static_cast<std::int32_t>(std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
                                   (std::uint32_t{p[3]} << 24));
}
constexpr void put_word(unsigned char* p, std::int32_t w) {
  const auto u = static_cast<std::uint32_t>(w);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(u >> (8 * i));
}

}  // namespace wmm::core::record
