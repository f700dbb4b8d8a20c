#include "semihosting.hpp"

#include <array>

namespace {

enum : std::uint32_t {
  SYS_OPEN = 0x01,
  SYS_CLOSE = 0x02,
  SYS_WRITE = 0x05,
  SYS_READ = 0x06,
  SYS_GET_CMDLINE = 0x15,
  SYS_EXIT_EXTENDED = 0x20,
};
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

// Semihosting passes addresses as 32-bit words in its argument blocks (ARM DUI 0471).
std::uint32_t address(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast): the semihosting ABI's pointer-as-word
}

template <std::size_t N>
using Args = std::array<std::uint32_t, N>;

std::uint32_t semihost_call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

std::size_t length(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}

}  // namespace

namespace wmm::rt {

int semihost_open(const char* path, int mode) {
  const Args<3> args{address(path), static_cast<std::uint32_t>(mode), static_cast<std::uint32_t>(length(path))};
  return static_cast<int>(semihost_call(SYS_OPEN, args.data()));
}

std::size_t semihost_read(int fd, void* buf, std::size_t len) {
  const Args<3> args{static_cast<std::uint32_t>(fd), address(buf), static_cast<std::uint32_t>(len)};
  return semihost_call(SYS_READ, args.data());
}

std::size_t semihost_write_fd(int fd, const void* buf, std::size_t len) {
  const Args<3> args{static_cast<std::uint32_t>(fd), address(buf), static_cast<std::uint32_t>(len)};
  return semihost_call(SYS_WRITE, args.data());
}

int semihost_cmdline(char* buf, std::size_t len) {
  Args<2> args{address(buf), static_cast<std::uint32_t>(len)};
  if (semihost_call(SYS_GET_CMDLINE, args.data()) != 0u) return -1;
  return static_cast<int>(args[1]);
}

void semihost_close(int fd) {
  const Args<1> args{static_cast<std::uint32_t>(fd)};
  semihost_call(SYS_CLOSE, args.data());
}

void semihost_write(const char* data, std::size_t len) {
  static int stdout_fd = -1;
  if (stdout_fd < 0) stdout_fd = semihost_open(":tt", 4);  // ":tt" mode "w" is stdout
  semihost_write_fd(stdout_fd, data, len);
}

void semihost_puts(const char* text) { semihost_write(text, length(text)); }

void print_u32(std::uint32_t v) {
  std::array<char, 10> buf{};
  std::size_t n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  std::array<char, 10> out{};
  for (std::size_t i = 0; i < n; ++i) out[i] = buf[n - 1 - i];
  semihost_write(out.data(), n);
}

void print_i64(std::int64_t v) {
  std::array<char, 20> buf{};
  std::size_t n = 0;
  const bool negative = v < 0;
  // Work in unsigned so that INT64_MIN is printed correctly.
  std::uint64_t u = negative ? (~static_cast<std::uint64_t>(v) + 1u) : static_cast<std::uint64_t>(v);
  do {
    buf[n++] = static_cast<char>('0' + static_cast<int>(u % 10u));
    u /= 10u;
  } while (u != 0u);
  std::array<char, 21> out{};
  std::size_t m = 0;
  if (negative) out[m++] = '-';
  for (std::size_t i = n; i > 0; --i) out[m++] = buf[i - 1];
  semihost_write(out.data(), m);
}

void print_hex32(std::uint32_t v) {
  std::array<char, 8> out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint32_t nib = (v >> (28u - 4u * i)) & 0xFu;
    out[i] = static_cast<char>(nib < 10u ? '0' + nib : 'a' + (nib - 10u));
  }
  semihost_write(out.data(), out.size());
}

}  // namespace wmm::rt

extern "C" [[noreturn]] void wmm_rt_exit(int code) {
  const Args<2> args{kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  semihost_call(SYS_EXIT_EXTENDED, args.data());
  for (;;) {
  }
}
