// libFuzzer target: the sweep-file loader (wmm::sim::parse_sweep) on arbitrary text, as a file in
// the repository's sweeps/ folder (so "../scenarios/NAME.json" loads that scenario): it either
// returns a spec whose runs and variables satisfy the loader's checks or throws ScenarioError with
// a message naming the sweep file or its scenario file; any other exception or a crash is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wmm/sim/backends.hpp"
#include "wmm/sim/runner.hpp"
#include "wmm/sim/sweep.hpp"

namespace s = wmm::sim;

// The fuzz build links the loader's sources alone (sweep.cpp, scenario.cpp), not the runner and
// the backends: the loader asks backends() for the controller names, so this stands in for
// host_sim/src/backends.cpp with the names wmm-sim has; running a sweep is not fuzzed, and the
// functions it needs abort if ever called.
std::vector<s::BackendInfo> s::backends() {
  return {{"double", "double-precision reference"}, {"fixed", "fixed-point core"}, {"pil", "firmware under QEMU"}};
}
std::string s::default_backend() { std::abort(); }
std::unique_ptr<s::ControllerBackend> s::make_backend(const std::string&, const Scenario&) { std::abort(); }
s::Summary s::run(const Scenario&, ControllerBackend&, const RunOptions&) { std::abort(); }

namespace {
// tests/fuzz/sweep_loader_fuzz.cpp → the repository root (run_fuzz.sh compiles absolute paths).
const std::string kSweepFile = [] {
  std::string f = __FILE__;
  for (int up = 0; up < 3; ++up) f = f.substr(0, f.find_last_of('/'));
  return f + "/sweeps/fuzz.json";
}();
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const s::SweepSpec sp = s::parse_sweep(text, kSweepFile);
    if (sp.samples < 1 || sp.runs() < 1 || sp.runs() > 100000000ull) std::abort();
    if (!(sp.steady_window > 0) || sp.steady_window > sp.base.duration) std::abort();
    for (const s::SweepVariable& v : sp.variables) {
      if (v.values.empty()) std::abort();
      for (double x : v.values) {
        if (!std::isfinite(x)) std::abort();
      }
      if (v.kind != s::SweepVariable::Kind::grid && v.values.size() != 2) std::abort();
    }
  } catch (const s::ScenarioError& e) {
    // Names the sweep file, or the scenario file it refers to (an absolute path either way).
    const std::string m = e.what();
    if (m.rfind(kSweepFile + ": ", 0) != 0 && (m.empty() || m[0] != '/' || m.find(": ") == std::string::npos)) std::abort();
  }
  return 0;
}
