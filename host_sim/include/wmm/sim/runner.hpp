#pragma once
// Plant and controller in lockstep (control-law.md §4, §5, §7): one trace row per tick k = 0..N,
// sampled before the tick's outputs are applied, and a summary of the run.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

struct TraceRow {
  double t = 0;
  std::array<double, 6> e{};  // e1..e6
  std::array<double, 3> L_hat{};
  double r_hat = 0, b_hat = 0;
  double X_E = 0, Y_E = 0, Phi_E = 0;
  double X_P = 0, Y_P = 0, Phi_P = 0;
  double X_R = 0, Y_R = 0, Phi_R = 0;
  std::array<double, 3> theta{};
  std::array<double, 3> theta_dot_cmd{};
  double v_P_cmd = 0, omega_P_cmd = 0, omega_rw_cmd = 0, omega_lw_cmd = 0;
  double v_R = 0, omega_R = 0;  // extra: the reference velocity given to the controller
  std::uint32_t flags = 0;      // extra: wmm::core::Flag bits (0 for the double reference)
  std::uint8_t fw_state = 3;    // extra: the firmware's supervisor state (tracking without one)
  std::uint32_t fw_flags = 0;   // extra: wire::kFw* bits of the tick's actuator frame
};

// One column of the trace CSV: its header name and its value in a row (an integer column, the
// flag and state words, is written as an unsigned integer, the others as the shortest text that
// reads back to the same double).
struct TraceColumn {
  const char* name;
  double (*value)(const TraceRow&);
  bool integer = false;
};

// The trace's columns, control-law.md §7 order first, then the extras: TraceWriter writes the
// header and every row from this one list.
[[nodiscard]] const std::array<TraceColumn, 36>& trace_columns();

struct ErrorStats {
  double initial = 0, max_abs = 0, final = 0;
};

struct Summary {
  std::string scenario, controller;
  WheelLaw wheel_law = WheelLaw::paper;
  std::uint32_t ticks = 0;
  double period = 0, duration = 0;
  std::array<ErrorStats, 6> errors{};
  // First t from which |e1|,|e2| < 1e-4 m and |e3| < 1e-3 rad hold to the end.
  std::optional<double> settling_time;
  std::array<double, 3> L_hat{}, L_true{};
  double r_hat = 0, r_true = 0, b_hat = 0, b_true = 0;
  std::uint32_t flagged_ticks = 0;              // ticks with any flag set
  std::array<std::uint32_t, 32> flag_ticks{};  // ticks with flag bit i set (wmm::core::Flag)
  // With the firmware's supervisor (sitl, pil): its final state and what it reported.
  bool supervised = false;
  std::uint8_t final_state = 3;
  std::uint32_t unanswered = 0;      // ticks without an actuator frame
  std::vector<FirmwareEvent> events;
  std::vector<Fault> faults;
};

// Name of a wmm::core::Flag bit ("bit<i>" for bits the core does not define).
[[nodiscard]] std::string flag_name(unsigned bit);

inline constexpr double kSettleSeam = 1e-4;     // m, |e1| and |e2|
inline constexpr double kSettleHeading = 1e-3;  // rad, |e3|

// k·T as a reader writes it: k/(1/T) when 1/T is a whole number (3.82 s, not 3.8200000000000003).
[[nodiscard]] double report_time(std::uint32_t k, double period);

// Summary::settling_time, tick by tick: add every tick's seam error in order; time() is the first
// tick's report_time from which |e1|,|e2| < kSettleSeam and |e3| < kSettleHeading held to the last
// tick added (none while the last one is outside). run() and wmm-replay diff both use it.
class SettlingClock {
 public:
  void add(std::uint32_t k, double period, double e1, double e2, double e3);
  [[nodiscard]] std::optional<double> time() const { return since_; }

 private:
  std::optional<double> since_;
};

struct RunOptions {
  int substeps = 10;
  std::function<void(const TraceRow&)> on_row;                     // every row, in order
  std::function<void(const TickInput&, const TickOutput&)> on_tick;  // every controller call
  std::function<void(std::uint32_t k, std::uint32_t N)> on_progress;  // now and then
};

[[nodiscard]] Summary run(const Scenario& sc, ControllerBackend& backend, const RunOptions& options);

// Trace CSV writer: header on construction, one line per row.
class TraceWriter {
 public:
  explicit TraceWriter(const std::string& path);
  void write(const TraceRow& row);
  void close();  // flushes; throws std::runtime_error on a write failure

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

[[nodiscard]] std::string summary_json(const Summary& s);
[[nodiscard]] std::string summary_table(const Summary& s);

}  // namespace wmm::sim
