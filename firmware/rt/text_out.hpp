#pragma once
// Buffered text with our own number formatting (no printf: it would pull in far more than we
// want), byte for byte the same on the host and the target, for the benchmark, replay and
// identity programs. Write receives each full buffer and every flush().
#include <cstddef>
#include <cstdint>

namespace wmm::rt {

template <void (*Write)(const char*, std::size_t), std::size_t kSize = 4096>
class TextOut {
 public:
  TextOut& text(const char* s) {
    while (*s != '\0') put(*s++);
    return *this;
  }
  TextOut& number(std::int64_t v) {
    char tmp[21];
    int n = 0;
    std::uint64_t u = v < 0 ? ~static_cast<std::uint64_t>(v) + 1u : static_cast<std::uint64_t>(v);
    do {
      tmp[n++] = static_cast<char>('0' + static_cast<int>(u % 10u));
      u /= 10u;
    } while (u != 0u);
    if (v < 0) put('-');
    while (n > 0) put(tmp[--n]);
    return *this;
  }
  TextOut& hex(std::uint64_t v, int digits = 16) {
    for (int i = digits - 1; i >= 0; --i) put("0123456789abcdef"[(v >> (4 * i)) & 0xFu]);
    return *this;
  }
  TextOut& put(char c) {
    if (len_ == kSize) flush();
    buf_[len_++] = c;
    return *this;
  }
  void line() {  // a newline, then everything out
    put('\n');
    flush();
  }
  void flush() {
    Write(buf_, len_);
    len_ = 0;
  }

 private:
  char buf_[kSize];
  std::size_t len_ = 0;
};

// Ascending insertion sort: min / median / max of a benchmark's few thousand counts.
inline void sort_ascending(std::uint32_t* v, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) {
    const std::uint32_t x = v[i];
    std::size_t j = i;
    while (j > 0 && v[j - 1] > x) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = x;
  }
}

}  // namespace wmm::rt
