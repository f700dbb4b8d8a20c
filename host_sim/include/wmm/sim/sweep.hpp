#pragma once
// `wmm-sim sweep`: one scenario run many times over grids and distributions of true
// parameters, initial errors, gains and sensor noise, declared in a `wmm-sweep/1` JSON file
// (docs/sweeps.md), on a pool of std::threads, one summary row per run.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

// One swept variable: a grid (every value, a cartesian product with the other grids) or a
// distribution sampled per run; `relative` multiplies the scenario's value instead of replacing it.
struct SweepVariable {
  std::string name;  // one of sweep_variable_names()
  enum class Kind { grid, uniform, normal } kind = Kind::uniform;
  std::vector<double> values;  // grid values, or {lo, hi} / {mean, sd}
  bool relative = false;       // value = nominal × sample (add: false → value = sample, or nominal + sample for offsets)
};

// "grid", "uniform" or "normal", as in the sweep file.
const char* to_string(SweepVariable::Kind kind);

struct SweepSpec {
  std::string file;
  Scenario base;
  std::uint32_t samples = 1;  // random draws per grid point
  std::uint64_t seed = 1;
  std::optional<WheelLaw> wheel_law;
  std::string controller;     // empty: the default backend
  double converged_below = 2e-4;  // m: converged = max |e1|,|e2| over the last `steady_window` s below this
  double steady_window = 10;      // s
  std::vector<SweepVariable> variables;

  [[nodiscard]] std::uint64_t runs() const;  // grid points × samples (saturating at 2^64 - 1, never wrapping)
};

// Names the sweep file may use in "variables" (what they set is in docs/sweeps.md).
[[nodiscard]] const std::vector<std::string>& sweep_variable_names();

// Throws ScenarioError("FILE: /json/pointer: problem") like the scenario loader.
[[nodiscard]] SweepSpec load_sweep(const std::string& path);
[[nodiscard]] SweepSpec parse_sweep(const std::string& text, const std::string& file);

// The scenario of run i (deterministic in spec.seed and i) and the values of its variables.
[[nodiscard]] Scenario sweep_scenario(const SweepSpec& spec, std::uint64_t i, std::vector<double>& values);

struct SweepRow {
  std::uint64_t run = 0;
  std::vector<double> values;  // one per variable
  std::optional<double> settling_time;
  double steady_error = 0;  // max |e1|,|e2| over the last steady_window seconds, m
  double e1_final = 0, e2_final = 0, e3_final = 0;
  double r_err = 0, b_err = 0, L_err_worst = 0;  // relative, final
  std::uint32_t flagged_ticks = 0;
  bool converged = false;
  std::string error;  // a run that failed (core refused the config, non-finite state): why
};

[[nodiscard]] SweepRow sweep_run(const SweepSpec& spec, std::uint64_t i);

[[nodiscard]] std::string sweep_csv_header(const SweepSpec& spec);
[[nodiscard]] std::string sweep_csv_row(const SweepRow& r);

struct SweepOptions {
  unsigned jobs = 0;                     // 0: std::thread::hardware_concurrency()
  std::uint64_t shard = 0, shards = 1;  // this process runs i with i % shards == shard
  std::function<void(std::uint64_t done, std::uint64_t total)> on_progress;  // from the calling thread
};

// Runs this shard's runs on `jobs` threads; rows in run order.
[[nodiscard]] std::vector<SweepRow> run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace wmm::sim
