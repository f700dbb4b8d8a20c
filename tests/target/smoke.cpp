// The start-up code ran (data copied, bss zeroed) and semihosting reaches the host.
#include <cstdint>

#include "semihosting.hpp"

namespace {
std::uint32_t g_initialised = 0x1234'5678u;
std::uint32_t g_zeroed;
}  // namespace

int main() {
  if (g_initialised != 0x1234'5678u || g_zeroed != 0u) {
    wmm::rt::semihost_puts("start-up failed to initialise RAM\n");
    return 1;
  }
  wmm::rt::semihost_puts("smoke ok, stack used ");
  wmm::rt::print_u32(wmm_rt_stack_used());
  wmm::rt::semihost_puts(" bytes\n");
  return 0;
}
