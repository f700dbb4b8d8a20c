#include "wmm/sim/progress.hpp"

#include <chrono>
#include <cstdio>
#include <unistd.h>

namespace wmm::sim {

std::function<void(std::uint32_t, std::uint32_t)> progress_on_stderr(std::string label) {
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0;
  int last_percent = -1;
  return [=](std::uint32_t k, std::uint32_t n) mutable {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (last_percent < 0 && s < 0.5) return;
    const int p = n == 0 ? 100 : static_cast<int>(100.0 * k / n);
    if (p == last_percent || (!tty && p % 10 != 0 && k != n)) return;
    last_percent = p;
    const double rate = s > 0 ? k / s : 0.0;
    const double left = rate > 0 ? (n - k) / rate : 0.0;
    std::fprintf(stderr, tty ? "\r%s %3d%% (%.0f ticks/s, %.0f s left)  " : "%s %d%% (%.0f ticks/s, %.0f s left)\n",
                 label.c_str(), p, rate, left);
    if (tty && k == n) std::fputc('\n', stderr);
  };
}

}  // namespace wmm::sim
