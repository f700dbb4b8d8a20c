#pragma once
// Little-endian field packing with explicit shifts, so host and Cortex-M agree on every byte.
#include <cstddef>
#include <cstdint>

namespace wmm::wire {

class ByteWriter {
 public:
  constexpr ByteWriter(std::uint8_t* data, std::size_t cap) : data_(data), cap_(cap) {}
  constexpr void u8(std::uint8_t v) {
    if (pos_ < cap_) data_[pos_] = v;
    ++pos_;
  }
  constexpr void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  constexpr void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  constexpr void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  // False if more was written than fits; nothing past cap was touched.
  [[nodiscard]] constexpr bool ok() const { return pos_ <= cap_; }
  [[nodiscard]] constexpr std::size_t size() const { return pos_; }

 private:
  std::uint8_t* data_;
  std::size_t cap_;
  std::size_t pos_ = 0;
};

class ByteReader {
 public:
  constexpr ByteReader(const std::uint8_t* data, std::size_t len) : data_(data), len_(len) {}
  constexpr std::uint8_t u8() {
    if (pos_ >= len_) {
      overrun_ = true;
      return 0;
    }
    return data_[pos_++];
  }
  constexpr std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | static_cast<std::uint16_t>(u8() << 8));
  }
  constexpr std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t{u8()} << (8 * i);
    return v;
  }
  constexpr std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  // True when every byte was consumed and none was missing.
  [[nodiscard]] constexpr bool exact() const { return !overrun_ && pos_ == len_; }

 private:
  const std::uint8_t* data_;
  std::size_t len_;
  std::size_t pos_ = 0;
  bool overrun_ = false;
};

}  // namespace wmm::wire
