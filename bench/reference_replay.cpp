// The host's double reference over a replay file (docs/core.md "Replay file"), open loop, for the
// wheel laws paper and pe: tests/core/reference.hpp (written from the spec; Ĵ⁻¹ by a generic
// Gaussian solve) with its own estimates. Prints "o K w0 .. w6" per tick (θ̇1 θ̇2 θ̇3 v_Pd ω_Pd
// ω_rw ω_lw, %.17g) and "law NAME ticks N" after each law; tools/bench compares every variant
// of bench/tick_bench.cpp against it.
#include <array>
#include <cstdio>
#include <cstring>
#include <vector>

#include "../tests/core/reference.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/core/record.hpp"

namespace {

using namespace wmm::core;

template <class X>
double val(X x) {
  double s = 1.0;
  for (int i = 0; i < X::kFrac; ++i) s *= 0.5;
  return static_cast<double>(x.raw()) * s;
}

bool read_words(std::FILE* f, std::int32_t* w, std::size_t n) {
  std::vector<unsigned char> b(4 * n);
  if (std::fread(b.data(), 1, b.size(), f) != b.size()) return false;
  for (std::size_t i = 0; i < n; ++i) w[i] = record::word_at(b.data() + 4 * i);
  return true;
}

int run(const char* path, WheelLaw law, const char* name) {
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    std::fprintf(stderr, "reference_replay: cannot open %s\n", path);
    return 2;
  }
  record::HeaderWords h{};
  record::ConfigWords cw{};
  std::uint32_t ticks = 0;
  Config c;
  if (!read_words(f, h.data(), h.size()) || !record::valid_header(h, ticks) || !read_words(f, cw.data(), cw.size()) ||
      !record::decode(cw, c)) {
    std::fprintf(stderr, "reference_replay: bad replay file %s\n", path);
    return 3;
  }
  const ref::Gains g = {val(c.k14[0]), val(c.k14[1]), val(c.k14[2]), val(c.k14[3]), val(c.k5), val(c.k6),
                        {val(c.gamma[0]), val(c.gamma[1]), val(c.gamma[2])},
                        {val(c.gamma_p[0]), val(c.gamma_p[1])}, val(c.period)};
  ref::Est est = {{val(c.initial.links[0]), val(c.initial.links[1]), val(c.initial.links[2])},
                  val(c.initial.a1), val(c.initial.a2)};
  ref::Pe pe;
  pe.a10 = est.a1;
  pe.a20 = est.a2;
  pe.tau = val(c.pe.tau);
  pe.vn = val(c.pe.v_n);
  pe.lambda = val(c.pe.lambda);
  pe.lo = val(c.pe.lo);
  pe.hi = val(c.pe.hi);
  for (std::uint32_t k = 0; k < ticks; ++k) {
    record::InputWords iw{};
    if (!read_words(f, iw.data(), iw.size())) {
      std::fprintf(stderr, "reference_replay: file ends early\n");
      return 3;
    }
    const Inputs in = record::decode(iw);
    const ref::In r = {{val(in.theta[0]), val(in.theta[1]), val(in.theta[2])}, val(in.e1), val(in.e2), val(in.e3),
                       val(in.v_R), val(in.omega_R)};
    const ref::Tick t = ref::outputs(r, est, g);
    std::printf("o %u %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", k, t.thd[0], t.thd[1], t.thd[2], t.vP, t.wP, t.wr,
                t.wl);
    const auto L = ref::link_update(r, est, t, g, t.thd);
    if (law == WheelLaw::paper) {
      const auto a = ref::paper_update(est, t, g);
      est.a1 = a[0];
      est.a2 = a[1];
    } else if (law == WheelLaw::pe) {
      pe.update(r, t, g);
      est.a1 = pe.a1();
      est.a2 = pe.a2();
    }
    est.L = L;
  }
  std::fclose(f);
  std::printf("law %s ticks %u\n", name, ticks);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fputs("usage: reference_replay FILE   (double reference, laws paper then pe)\n", stderr);
    return 2;
  }
  if (const int rc = run(argv[1], WheelLaw::paper, "paper"); rc != 0) return rc;
  return run(argv[1], WheelLaw::pe, "pe");
}
