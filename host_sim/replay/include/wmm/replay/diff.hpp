#pragma once
// Two flight-recorder logs side by side (`wmm-replay diff`, docs/telemetry.md): the keys of their
// core Configs that differ, under the names of the robot files (docs/robot.md), and the figures
// of each run: ticks, duration, settling time and seam errors as the simulator's summary defines
// them (wmm/sim/runner.hpp), final estimates, supervisor events and ticks per state.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wmm/replay/log_io.hpp"

namespace wmm::replay {

const char* law_name(core::WheelLaw l);       // "paper", "pe", "frozen"
const char* source_name(wire::LogSource s);  // "board", "qemu", "host simulator", "PIL run (host side)"
std::string build_of(const wire::LogHeader& h);
// T of the segment that record belongs to (0.01 s without a segment).
double period_of(const LogContents& c, std::size_t record);

// One key of the core Config, as a robot file spells it.
struct ConfigKey {
  std::string key;    // robot-file key: "gains.k[0]", "adaptation.wheel_law", "estimates.wheel_radius_m"
  std::string name;   // short name: "k1", "wheel_law", "r_hat0"
  std::string unit;   // "1/s", "m", "" (none)
  bool numeric = true;
  double a = 0, b = 0;          // SI values (booleans 0/1; numeric only)
  std::string text_a, text_b;   // as printed: the shortest decimal that tells A and B apart
  bool differs = false;         // the Config words differ
};

// Every key of the core Config (control_period_s, gains, adaptation, pe, initial estimates,
// robustness), in the order of docs/robot.md. The initial r̂ and b̂ come from â1 = 1/r̂ and
// â2 = b̂/r̂, the words the Config holds; they differ when those words do.
std::vector<ConfigKey> config_keys(const core::Config& a, const core::Config& b);

// Supervisor states of LogRecord::state: boot .. fault (wire::state_name), then "unknown".
constexpr std::size_t kStates = 7;

struct StateChange {
  std::uint32_t tick = 0;
  std::uint8_t from = 0xFF, to = 0;  // from 0xFF: the first record
};

// One log's figures. Seam errors are the logged ones (the controller's inputs): for a run on the
// ideal plant these are the simulator's true errors quantised, so they agree with its
// summary.json to 2^-34 m; with sensor models they are the measurements.
struct LogFigures {
  std::string build;
  wire::LogSource source = wire::LogSource::host_sim;
  std::size_t segments = 0;
  std::size_t ticks = 0;  // records in the log
  std::uint32_t first_tick = 0, last_tick = 0;
  double period = 0;    // T of the last segment
  double duration = 0;  // (last tick − first tick)·T, s
  std::size_t gaps = 0, missing_frames = 0, frame_errors = 0;
  // sim::SettlingClock over every record in order (tick, its segment's T, e1, e2, e3).
  std::optional<double> settling_time;
  std::array<double, 3> max_abs{};  // max |e1|, |e2| (m), |e3| (rad) over every record
  std::array<double, 3> steady{};   // the same over the last ceil(ticks/10) records
  std::array<double, 3> final{};    // e1, e2, e3 of the last record
  // Estimates of the last record where the core ran (Outputs::used), r̂ = 1/â1, b̂ = â2/â1.
  std::array<double, 3> L_hat{};
  double r_hat = 0, b_hat = 0;
  std::vector<StateChange> events;
  std::array<std::size_t, kStates> state_ticks{};  // records in each state; they sum to ticks
};

LogFigures log_figures(const LogContents& c);

// The printed comparison of `wmm-replay diff` (names are the two files as given); throws
// std::invalid_argument when a log has no header.
std::string diff_text(const std::string& name_a, const LogContents& a, const std::string& name_b, const LogContents& b);
// The same, machine-readable (`--json`): "configuration", "a", "b", "difference".
std::string diff_json(const std::string& name_a, const LogContents& a, const std::string& name_b, const LogContents& b);
// t, e1, e2, e3 (m, m, rad) of every record: the plot's input.
void write_seam_errors_csv(const std::string& path, const LogContents& c);

}  // namespace wmm::replay
