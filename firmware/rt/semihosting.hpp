#pragma once
// ARM semihosting (QEMU -semihosting-config enable=on,target=native): console output, host
// files and the exit code. Used by on-target tests, benchmarks and the PIL transport; the
// board image never calls it (a BKPT without a debugger would halt the core).
#include <cstddef>
#include <cstdint>

namespace wmm::rt {

// Writes bytes to the host's stdout.
void semihost_write(const char* data, std::size_t len);
// Writes a NUL-terminated string to the host's stdout.
void semihost_puts(const char* text);
// Opens a host file; mode as in SYS_OPEN (0 = "r", 1 = "rb", 4 = "w", 5 = "wb"). Returns -1 on error.
int semihost_open(const char* path, int mode);
// Returns the number of bytes NOT read/written, as SYS_READ/SYS_WRITE do.
std::size_t semihost_read(int fd, void* buf, std::size_t len);
std::size_t semihost_write_fd(int fd, const void* buf, std::size_t len);
void semihost_close(int fd);
// The command line QEMU passes (-semihosting-config ...,arg=A,arg=B gives "A B"), NUL-terminated
// in buf; returns its length, or -1 if it does not fit or there is none.
int semihost_cmdline(char* buf, std::size_t len);

// Small formatter helpers (no printf: it would pull in far more than we want).
void print_u32(std::uint32_t v);
void print_i64(std::int64_t v);
void print_hex32(std::uint32_t v);

}  // namespace wmm::rt

// Ends the QEMU run with this exit code (SYS_EXIT_EXTENDED).
extern "C" [[noreturn]] void wmm_rt_exit(int code);
// Bytes of main stack used since reset (stack watermark).
extern "C" std::uint32_t wmm_rt_stack_used();
