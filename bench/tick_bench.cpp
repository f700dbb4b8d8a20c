// Instructions per control tick on the Cortex-M over a recorded input sequence (docs/core.md
// "Replay file", read through semihosting), for the wheel laws paper and pe, counted by TIM2
// under QEMU -icount shift=0 (one count per instruction). One source, three variants
// (WMM_BENCH_VARIANT): 0 the fixed-point core (wmm::core::Controller), 1 the float law of
// bench/float_law.hpp in double, 2 the same in float. Only step() is timed; reading and
// converting the inputs and printing the outputs happen outside the measurement.
//
// Output: per tick "o K w0 .. w6" (θ̇1 θ̇2 θ̇3 v_Pd ω_Pd ω_rw ω_lw; the fixed variant prints raw
// words in decimal, the float ones the IEEE bits in hex), then per law
// "count VARIANT LAW min A median B max C ticks N", read by tools/bench.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "float_law.hpp"
#include "semihosting.hpp"
#include "text_out.hpp"
#include "wmm/hal/stm32/timing.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/core/record.hpp"

#ifndef WMM_BENCH_VARIANT
#error "WMM_BENCH_VARIANT must be 0 (fixed), 1 (double) or 2 (float)"
#endif

namespace {

using namespace wmm::core;

// TIM2 counts instructions under QEMU -icount shift=0 (the HAL's counter; QEMU has no RCC to set up).
wmm::hal::stm32::TimerCycleCounter<> tim2() {
  namespace st = wmm::hal::stm32;
  return st::TimerCycleCounter<>(st::block<st::TimRegs>(st::addr::kTim2));
}
void timer_start() { tim2().start(); }
inline std::uint32_t now() { return tim2().now(); }

wmm::rt::TextOut<wmm::rt::semihost_write> g_out;  // buffered: semihosting calls are slow

int g_fd = -1;
bool read_words(std::int32_t* words, std::size_t count) {
  unsigned char bytes[4 * 32];
  while (count > 0) {
    const std::size_t n = count < 32 ? count : 32;
    if (wmm::rt::semihost_read(g_fd, bytes, 4 * n) != 0) return false;
    for (std::size_t i = 0; i < n; ++i) words[i] = record::word_at(bytes + 4 * i);
    words += n;
    count -= n;
  }
  return true;
}

constexpr std::uint32_t kMaxTicks = 8192;
std::uint32_t g_counts[kMaxTicks];

#if WMM_BENCH_VARIANT != 0
#if WMM_BENCH_VARIANT == 1
using Real = double;
constexpr const char* kVariant = "double";
#else
using Real = float;
constexpr const char* kVariant = "float";
#endif
using wmm::bench::FloatConfig;
using wmm::bench::FloatController;
using wmm::bench::FloatInputs;

template <class X>
Real val(X x) {
  double s = 1.0;
  for (int i = 0; i < X::kFrac; ++i) s *= 0.5;
  return static_cast<Real>(static_cast<double>(x.raw()) * s);  // exact in double, then rounded once
}

FloatConfig<Real> float_config(const Config& c, WheelLaw law) {
  FloatConfig<Real> f;
  f.period = val(c.period);
  f.k1 = val(c.k14[0]);
  f.k2 = val(c.k14[1]);
  f.k3 = val(c.k14[2]);
  f.k4 = val(c.k14[3]);
  f.k5 = val(c.k5);
  f.k6 = val(c.k6);
  for (std::size_t i = 0; i < 3; ++i) f.gamma[i] = val(c.gamma[i]);
  f.gamma_p = {val(c.gamma_p[0]), val(c.gamma_p[1])};
  f.law = static_cast<wmm::bench::Law>(static_cast<int>(law));
  f.tau = val(c.pe.tau);
  f.v_n = val(c.pe.v_n);
  f.lambda = val(c.pe.lambda);
  f.lo = val(c.pe.lo);
  f.hi = val(c.pe.hi);
  for (std::size_t i = 0; i < 3; ++i) f.L0[i] = val(c.initial.links[i]);
  f.a1_0 = val(c.initial.a1);
  f.a2_0 = val(c.initial.a2);
  return f;
}

FloatInputs<Real> float_inputs(const Inputs& in) {
  FloatInputs<Real> f;
  for (std::size_t i = 0; i < 3; ++i) f.theta[i] = val(in.theta[i]);
  f.e1 = val(in.e1);
  f.e2 = val(in.e2);
  f.e3 = val(in.e3);
  f.v_R = val(in.v_R);
  f.omega_R = val(in.omega_R);
  return f;
}

void print_real(Real r) {
  if constexpr (sizeof(Real) == 8) {
    std::uint64_t b = 0;
    std::memcpy(&b, &r, 8);
    g_out.hex(b, 16);
  } else {
    std::uint32_t b = 0;
    std::memcpy(&b, &r, 4);
    g_out.hex(b, 8);
  }
}
#else
constexpr const char* kVariant = "fixed";
#endif

int run(WheelLaw law, const char* law_name, const char* inputs) {
  g_fd = wmm::rt::semihost_open(inputs, 1);
  if (g_fd < 0) {
    wmm::rt::semihost_puts("tick_bench: cannot open ");
    wmm::rt::semihost_puts(inputs);
    wmm::rt::semihost_puts("\n");
    return 2;
  }
  record::HeaderWords header{};
  std::uint32_t ticks = 0;
  record::ConfigWords cw{};
  Config config;
  if (!read_words(header.data(), header.size()) || !record::valid_header(header, ticks) ||
      !read_words(cw.data(), cw.size()) || !record::decode(cw, config)) {
    wmm::rt::semihost_puts("tick_bench: not a replay file (docs/core.md \"Replay file\")\n");
    return 3;
  }
  if (ticks > kMaxTicks) {
    wmm::rt::semihost_puts("tick_bench: the recording has more than 8192 ticks (the image's limit)\n");
    return 3;
  }
  config.wheel_law = law;
#if WMM_BENCH_VARIANT == 0
  Controller ctl(config);
  std::uint32_t saturations = 0;
#else
  FloatController<Real> ctl(float_config(config, law));
#endif
  for (std::uint32_t k = 0; k < ticks; ++k) {
    record::InputWords iw{};
    if (!read_words(iw.data(), iw.size())) {
      wmm::rt::semihost_puts("tick_bench: file ends early\n");
      return 3;
    }
#if WMM_BENCH_VARIANT == 0
    const Inputs in = record::decode(iw);
    const std::uint32_t t0 = now();
    const Outputs o = ctl.step(in);
    const std::uint32_t t1 = now();
    saturations += o.saturations;
    const std::int32_t w[7] = {o.theta_dot[0].raw(), o.theta_dot[1].raw(), o.theta_dot[2].raw(), o.v_P.raw(),
                               o.omega_P.raw(),      o.omega_rw.raw(),     o.omega_lw.raw()};
    g_out.text("o ");
    g_out.number(k);
    for (const std::int32_t x : w) {
      g_out.put(' ');
      g_out.number(x);
    }
#else
    const FloatInputs<Real> in = float_inputs(record::decode(iw));
    const std::uint32_t t0 = now();
    const auto o = ctl.step(in);
    const std::uint32_t t1 = now();
    const Real w[7] = {o.theta_dot[0], o.theta_dot[1], o.theta_dot[2], o.v_P, o.omega_P, o.omega_rw, o.omega_lw};
    g_out.text("o ");
    g_out.number(k);
    for (const Real x : w) {
      g_out.put(' ');
      print_real(x);
    }
#endif
    g_out.put('\n');
    g_counts[k] = t1 - t0;
  }
  wmm::rt::semihost_close(g_fd);
  wmm::rt::sort_ascending(g_counts, ticks);
  g_out.text("count ");
  g_out.text(kVariant);
  g_out.put(' ');
  g_out.text(law_name);
  g_out.text(" min ");
  g_out.number(g_counts[0]);
  g_out.text(" median ");
  g_out.number(g_counts[ticks / 2]);
  g_out.text(" max ");
  g_out.number(g_counts[ticks - 1]);
  g_out.text(" ticks ");
  g_out.number(ticks);
#if WMM_BENCH_VARIANT == 0
  g_out.text(" saturations ");
  g_out.number(saturations);
#endif
  g_out.put('\n');
  g_out.flush();
  return 0;
}

}  // namespace

int main() {
  timer_start();
  const std::uint32_t a = now();
  const std::uint32_t b = now();
  g_out.text("tick_bench ");
  g_out.text(kVariant);
#if defined(__ARM_FP)
  g_out.text(" cortex-m4");
#else
  g_out.text(" cortex-m3");
#endif
  g_out.text(" empty ");
  g_out.number(b - a);
  g_out.put('\n');
  // Options on the command line (-semihosting-config ...,arg=law=pe,arg=inputs=FILE): one law
  // (tools/profile-tick), another recording (tools/bench --recording). Words without "=" (QEMU
  // passes the kernel's path when there are no args) are ignored.
  static char cmdline[512] = {};
  const char* law = "";
  const char* inputs = WMM_BENCH_INPUTS;
  if (wmm::rt::semihost_cmdline(cmdline, sizeof(cmdline)) > 0) {
    char* word = cmdline;
    for (char* c = cmdline;; ++c) {
      const bool end = *c == '\0';
      if (*c == ' ' || end) {
        *c = '\0';
        if (std::strncmp(word, "law=", 4) == 0) law = word + 4;
        if (std::strncmp(word, "inputs=", 7) == 0) inputs = word + 7;
        word = c + 1;
      }
      if (end) break;
    }
  }
  const bool want_paper = law[0] == '\0' || std::strcmp(law, "paper") == 0;
  const bool want_pe = law[0] == '\0' || std::strcmp(law, "pe") == 0;
  if (!want_paper && !want_pe) {
    wmm::rt::semihost_puts("tick_bench: law= must be paper or pe\n");
    return 2;
  }
  if (want_paper) {
    if (const int rc = run(WheelLaw::paper, "paper", inputs); rc != 0) return rc;
  }
  if (want_pe) {
    if (const int rc = run(WheelLaw::pe, "pe", inputs); rc != 0) return rc;
  }
  g_out.text("stack ");
  g_out.number(wmm_rt_stack_used());
  g_out.text("\nend\n");
  g_out.flush();
  return 0;
}
