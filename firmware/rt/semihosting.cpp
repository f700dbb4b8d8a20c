#include "semihosting.hpp"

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
  const std::uint32_t args[3] = {reinterpret_cast<std::uintptr_t>(path),
                                 static_cast<std::uint32_t>(mode),
                                 static_cast<std::uint32_t>(length(path))};
  return static_cast<int>(semihost_call(SYS_OPEN, args));
}

std::size_t semihost_read(int fd, void* buf, std::size_t len) {
  const std::uint32_t args[3] = {static_cast<std::uint32_t>(fd),
                                 reinterpret_cast<std::uintptr_t>(buf),
                                 static_cast<std::uint32_t>(len)};
  return semihost_call(SYS_READ, args);
}

std::size_t semihost_write_fd(int fd, const void* buf, std::size_t len) {
  const std::uint32_t args[3] = {static_cast<std::uint32_t>(fd),
                                 reinterpret_cast<std::uintptr_t>(buf),
                                 static_cast<std::uint32_t>(len)};
  return semihost_call(SYS_WRITE, args);
}

int semihost_cmdline(char* buf, std::size_t len) {
  std::uint32_t args[2] = {reinterpret_cast<std::uintptr_t>(buf), static_cast<std::uint32_t>(len)};
  if (semihost_call(SYS_GET_CMDLINE, args) != 0u) return -1;
  return static_cast<int>(args[1]);
}

void semihost_close(int fd) {
  const std::uint32_t args[1] = {static_cast<std::uint32_t>(fd)};
  semihost_call(SYS_CLOSE, args);
}

void semihost_write(const char* data, std::size_t len) {
  static int stdout_fd = -1;
  if (stdout_fd < 0) stdout_fd = semihost_open(":tt", 4);  // ":tt" mode "w" is stdout
  semihost_write_fd(stdout_fd, data, len);
}

void semihost_puts(const char* text) { semihost_write(text, length(text)); }

void print_u32(std::uint32_t v) {
  char buf[10];
  int n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  char out[10];
  for (int i = 0; i < n; ++i) out[i] = buf[n - 1 - i];
  semihost_write(out, static_cast<std::size_t>(n));
}

void print_i64(std::int64_t v) {
  char buf[20];
  int n = 0;
  const bool negative = v < 0;
  // Work in unsigned so that INT64_MIN is printed correctly.
  std::uint64_t u = negative ? (~static_cast<std::uint64_t>(v) + 1u) : static_cast<std::uint64_t>(v);
  do {
    buf[n++] = static_cast<char>('0' + static_cast<int>(u % 10u));
    u /= 10u;
  } while (u != 0u);
  char out[21];
  int m = 0;
  if (negative) out[m++] = '-';
  for (int i = n - 1; i >= 0; --i) out[m++] = buf[i];
  semihost_write(out, static_cast<std::size_t>(m));
}

void print_hex32(std::uint32_t v) {
  char out[8];
  for (int i = 0; i < 8; ++i) {
    const std::uint32_t nib = (v >> (28 - 4 * i)) & 0xFu;
    out[i] = static_cast<char>(nib < 10u ? '0' + nib : 'a' + (nib - 10u));
  }
  semihost_write(out, 8);
}

}  // namespace wmm::rt

extern "C" [[noreturn]] void wmm_rt_exit(int code) {
  const std::uint32_t args[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  semihost_call(SYS_EXIT_EXTENDED, args);
  for (;;) {
  }
}
