// Instructions per call of the wmm/fixed functions, counted by TIM2 under QEMU -icount shift=0
// (one timer count per instruction). Prints min / median / max over varied inputs, minus the
// cost of an empty measurement. Speed figures are printed, never asserted.
#include <cstdint>

#include "semihosting.hpp"
#include "text_out.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/fixed/math.hpp"

namespace {

using namespace wmm::fx;

// TIM2 counts instructions under QEMU -icount shift=0 (the HAL's counter; QEMU has no RCC to set up).
wmm::hal::stm32::TimerCycleCounter<> tim2() {
  namespace st = wmm::hal::stm32;
  return st::TimerCycleCounter<>(st::block<st::TimRegs>(st::addr::kTim2));
}
void timer_start() { tim2().start(); }
inline std::uint32_t now() { return tim2().now(); }

constexpr int kRuns = 301;

struct Rng {  // splitmix64
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
  }
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(next())); }
  std::int32_t any_scale() { return i32() >> static_cast<int>(next() % 31u); }
};

// Keeps the compiler from moving work across the timer reads: `v` changes "after" t0, and the
// results are "used" before t1.
template <class T>
inline void opaque(T& v) { asm volatile("" : "+r"(v) : : "memory"); }
template <class T>
inline void consume(const T& v) { asm volatile("" : : "r"(v) : "memory"); }

std::uint32_t g_counts[kRuns];
std::int32_t g_a[kRuns], g_b[kRuns];

void pad(const char* s, int width) {
  int n = 0;
  while (s[n] != '\0') ++n;
  wmm::rt::semihost_puts(s);
  for (; n < width; ++n) wmm::rt::semihost_puts(" ");
}
void pad_u32(std::uint32_t v, int width) {
  int digits = 1;
  for (std::uint32_t x = v; x >= 10u; x /= 10u) ++digits;
  for (; digits < width; ++digits) wmm::rt::semihost_puts(" ");
  wmm::rt::print_u32(v);
}

std::uint32_t g_overhead = 0;

void report(const char* name) {
  for (int i = 0; i < kRuns; ++i) g_counts[i] = g_counts[i] > g_overhead ? g_counts[i] - g_overhead : 0u;
  wmm::rt::sort_ascending(g_counts, kRuns);
  pad(name, 34);
  pad_u32(g_counts[0], 6);
  pad_u32(g_counts[kRuns / 2], 8);
  pad_u32(g_counts[kRuns - 1], 6);
  wmm::rt::semihost_puts("\n");
}

// Measures f(a[i], b[i]) for every input pair.
template <class Fn>
void measure(Fn f) {
  for (int i = 0; i < kRuns; ++i) {
    std::int32_t a = g_a[i], b = g_b[i];
    const std::uint32_t t0 = now();
    opaque(a);
    opaque(b);
    f(a, b);
    const std::uint32_t t1 = now();
    g_counts[i] = t1 - t0;
  }
}

}  // namespace

int main() {
  timer_start();
  Rng rng{0xBE7C4u};
#if defined(__ARM_ARCH_7EM__)
  wmm::rt::semihost_puts("fixed bench, Cortex-M4 (instructions per call, TIM2 @ icount shift=0)\n");
#else
  wmm::rt::semihost_puts("fixed bench, Cortex-M3 (instructions per call, TIM2 @ icount shift=0)\n");
#endif

  // Cost of the measurement itself (two timer reads), subtracted from every figure.
  measure([](std::int32_t, std::int32_t) {});
  wmm::rt::sort_ascending(g_counts, kRuns);
  g_overhead = g_counts[0];
  wmm::rt::semihost_puts("empty measurement: ");
  wmm::rt::print_u32(g_overhead);
  wmm::rt::semihost_puts(" (subtracted)\n");
  // Calibration: 100 NOPs must read as 100 counts, or the table is not in instructions.
  measure([](std::int32_t, std::int32_t) { asm volatile(".rept 100\n\tnop\n\t.endr"); });
  wmm::rt::sort_ascending(g_counts, kRuns);
  wmm::rt::semihost_puts("calibration, 100 nops: ");
  wmm::rt::print_u32(g_counts[0] - g_overhead);
  wmm::rt::semihost_puts(" .. ");
  wmm::rt::print_u32(g_counts[kRuns - 1] - g_overhead);
  wmm::rt::semihost_puts("\n");
  pad("function", 34);
  wmm::rt::semihost_puts("   min  median   max\n");

  Saturation sat;
  for (int i = 0; i < kRuns; ++i) g_a[i] = rng.i32();  // any angle in ±8 rad
  measure([](std::int32_t a, std::int32_t) {
    const SinCos r = sincos(Fixed<28, unit::Radian>::from_raw(a));
    consume(r.sin);
    consume(r.cos);
  });
  report("sincos (Q28 rad)");

  for (int i = 0; i < kRuns; ++i) {
    g_a[i] = rng.any_scale();
    g_b[i] = rng.any_scale();
  }
  measure([](std::int32_t y, std::int32_t x) {
    const auto r = atan2(Fixed<29, unit::Metre>::from_raw(y), Fixed<29, unit::Metre>::from_raw(x));
    consume(r);
  });
  report("atan2 (Q29 m -> Q28 rad)");

  for (int i = 0; i < kRuns; ++i) g_a[i] = rng.any_scale() & INT32_MAX;
  measure([&sat](std::int32_t a, std::int32_t) {
    const auto r = sqrt(Fixed<30>::from_raw(a), sat);
    consume(r);
  });
  report("sqrt (Q30)");

  // |x| in [1/128, 4) m, so that 1/x fits Q24 and the full Newton path runs.
  for (int i = 0; i < kRuns; ++i) {
    const auto mag = static_cast<std::int32_t>((rng.next() & 0x1FFFFFFFu) | 0x20000000u) >> (rng.next() % 7u);
    g_a[i] = (rng.next() & 1u) != 0u ? -mag : mag;
  }
  measure([&sat](std::int32_t a, std::int32_t) {
    const auto r = recip_round<Fixed<24, unit::PerMetre>>(Fixed<29, unit::Metre>::from_raw(a), sat);
    consume(r);
  });
  report("reciprocal (Q29 m -> Q24 1/m)");

  for (int i = 0; i < kRuns; ++i) {
    g_a[i] = rng.i32();
    g_b[i] = rng.i32();
  }
  measure([](std::int32_t a, std::int32_t b) {
    const auto r = wrap_angle(Fixed<28, unit::Radian>::from_raw(a) + Fixed<28, unit::Radian>::from_raw(b));
    consume(r);
  });
  report("wrap_angle (sum of two Q28)");

  for (int i = 0; i < kRuns; ++i) {
    g_a[i] = rng.any_scale();
    g_b[i] = rng.any_scale();
    if (g_b[i] == 0) g_b[i] = 1;
  }
  measure([&sat](std::int32_t a, std::int32_t b) {
    const auto r = div<Fixed<24>>(Fixed<29>::from_raw(a), Fixed<28>::from_raw(b), sat);
    consume(r);
  });
  report("div (fixed.hpp, 64-bit division)");
  measure([&sat](std::int32_t a, std::int32_t b) {
    const auto r = mul_round<Fixed<24>>(Fixed<29>::from_raw(a), Fixed<28>::from_raw(b), sat);
    consume(r);
  });
  report("mul (fixed.hpp)");

  wmm::rt::semihost_puts("saturations seen: ");
  wmm::rt::print_u32(sat.count());
  wmm::rt::semihost_puts("\nbench done\n");
  return 0;
}
