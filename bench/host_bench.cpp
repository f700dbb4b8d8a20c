// Host speed (Google Benchmark): control ticks per second of the fixed-point core alone over the
// paper scenario's recorded inputs (both wheel laws), and simulated ticks per second of the SIL
// run (host_sim's runner, fixed backend, ideal plant, 10 RK4 sub-steps per tick). Figures only,
// not tests: tools/bench runs it and prints them.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "wmm/core/controller.hpp"
#include "wmm/core/record.hpp"
#include "wmm/sim/fixed_backend.hpp"
#include "wmm/sim/runner.hpp"
#include "wmm/sim/scenario.hpp"

namespace {

using namespace wmm::core;

struct Recording {
  Config config;
  std::vector<Inputs> inputs;
};

const Recording& recording() {
  static const Recording r = [] {
    Recording rec;
    std::FILE* f = std::fopen(WMM_BENCH_INPUTS, "rb");
    if (f == nullptr) throw std::runtime_error("cannot open " WMM_BENCH_INPUTS);
    auto words = [f](std::int32_t* w, std::size_t n) {
      unsigned char b[4 * 32];
      for (std::size_t i = 0; i < n; ++i) {
        if (std::fread(b, 1, 4, f) != 4) throw std::runtime_error("short replay file");
        w[i] = record::word_at(b);
      }
    };
    record::HeaderWords h{};
    record::ConfigWords cw{};
    std::uint32_t ticks = 0;
    words(h.data(), h.size());
    if (!record::valid_header(h, ticks)) throw std::runtime_error("bad replay header");
    words(cw.data(), cw.size());
    if (!record::decode(cw, rec.config)) throw std::runtime_error("bad replay config");
    for (std::uint32_t k = 0; k < ticks; ++k) {
      record::InputWords iw{};
      words(iw.data(), iw.size());
      rec.inputs.push_back(record::decode(iw));
    }
    std::fclose(f);
    return rec;
  }();
  return r;
}

void core_ticks(benchmark::State& state, WheelLaw law) {
  const Recording& rec = recording();
  Config c = rec.config;
  c.wheel_law = law;
  Controller ctl(c);
  std::size_t k = 0;
  for (auto _ : state) {
    const Outputs o = ctl.step(rec.inputs[k]);
    benchmark::DoNotOptimize(o);
    if (++k == rec.inputs.size()) {
      k = 0;
      ctl.reset();
    }
  }
  state.counters["ticks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_CoreTickPaper(benchmark::State& s) { core_ticks(s, WheelLaw::paper); }
void BM_CoreTickPe(benchmark::State& s) { core_ticks(s, WheelLaw::pe); }
BENCHMARK(BM_CoreTickPaper);
BENCHMARK(BM_CoreTickPe);

void sil_ticks(benchmark::State& state, const char* law) {
  wmm::sim::Scenario sc = wmm::sim::load_scenario(WMM_BENCH_SCENARIO);
  sc.wheel_law = std::string(law) == "pe" ? wmm::sim::WheelLaw::pe : wmm::sim::WheelLaw::paper;
  wmm::sim::RunOptions opt;
  opt.substeps = 10;
  double ticks = 0;
  for (auto _ : state) {
    wmm::sim::FixedBackend backend(sc);
    const wmm::sim::Summary s = wmm::sim::run(sc, backend, opt);
    ticks += s.ticks;
    benchmark::DoNotOptimize(s.r_hat);
  }
  state.counters["ticks_per_s"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
}
void BM_SilPaper(benchmark::State& s) { sil_ticks(s, "paper"); }
void BM_SilPe(benchmark::State& s) { sil_ticks(s, "pe"); }
BENCHMARK(BM_SilPaper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SilPe)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
