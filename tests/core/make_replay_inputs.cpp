// Writes a synthetic replay file (docs/core.md, "Replay file") for the bit-identity test until
// the simulator records the paper scenario: 60 s at T = 10 ms of decaying seam errors with a
// small deterministic ripple, joints moving near home, a straight seam, an arc (ω_R = 0.05 rad/s),
// straight again and the seam end (v_R = 0), with the paper's gains and estimates.
// Usage: core_make_replay_inputs OUT.bin [ticks]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "support.hpp"
#include "wmm/core/record.hpp"

using namespace wmm::core;

namespace {

// Deterministic ripple in [−1, 1] (an LCG, so the file is the same on every machine).
struct Ripple {
  std::uint32_t state = 12345u;
  double next() {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / static_cast<double>(1u << 23) - 1.0;
  }
};

void append(std::vector<unsigned char>& bytes, std::int32_t w) {
  unsigned char b[4];
  record::put_word(b, w);
  bytes.insert(bytes.end(), b, b + 4);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fputs("usage: core_make_replay_inputs OUT.bin [ticks (default 6000)]\n", stderr);
    return 2;
  }
  const long ticks = argc == 3 ? std::strtol(argv[2], nullptr, 10) : 6000;
  if (ticks <= 0 || ticks > 10'000'000) {
    std::fprintf(stderr, "core_make_replay_inputs: ticks must be in 1..10000000, not '%s'\n", argv[2]);
    return 2;
  }
  try {
    const Config cfg = paper_config(WheelLaw::paper);
    std::vector<unsigned char> bytes;
    for (const std::int32_t w : record::header(static_cast<std::uint32_t>(ticks))) append(bytes, w);
    for (const std::int32_t w : record::encode(cfg)) append(bytes, w);
    Ripple ripple;
    const double T = 0.01;
    for (long k = 0; k < ticks; ++k) {
      const double t = T * static_cast<double>(k);
      const double d = std::exp(-t / 4.0);
      const double vR = t < 55.0 ? 0.0075 : 0.0;
      const double wR = (t >= 20.0 && t < 35.0) ? 0.05 : 0.0;
      const Inputs in = test::inputs(
          {test::kHome[0] + 0.06 * std::sin(0.5 * t) * d + 0.01 * std::sin(0.11 * t),
           test::kHome[1] + 0.04 * std::sin(0.3 * t + 0.4), test::kHome[2] - 0.05 * std::sin(0.2 * t)},
          0.005 * d * std::cos(0.7 * t) + 2e-5 * ripple.next(), 0.005 * d * std::sin(0.9 * t) + 2e-5 * ripple.next(),
          0.26 * d * std::cos(0.3 * t) + 2e-4 * ripple.next(), vR, wR);
      for (const std::int32_t w : record::encode(in)) append(bytes, w);
    }
    std::FILE* f = std::fopen(argv[1], "wb");
    if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
      std::fprintf(stderr, "core_make_replay_inputs: cannot write %s\n", argv[1]);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "core_make_replay_inputs: %s\n", e.what());
    return 1;
  }
  return 0;
}
