#pragma once
// A `wmm-scenario/1` or `wmm-scenario/2` file (control-law.md §7), loaded strictly:
// every key checked, angles converted from degrees, defaults filled in for the optional keys.
// Version 2 adds the optional `models` block (sensor and actuator models, docs/scenarios.md);
// every model key defaults to the ideal plant, and version 1 means exactly the ideal plant.
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmm::sim {

enum class WheelLaw { paper, pe, frozen };

[[nodiscard]] const char* to_string(WheelLaw law);

// Any problem with a scenario file; what() reads "FILE: /json/pointer: problem".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Pose2 {
  double x = 0, y = 0, heading = 0;  // m, m, rad
};

struct Segment {
  enum class Kind { line, arc };
  Kind kind = Kind::line;
  double length = 0;  // line: its length (m)
  double radius = 0;  // arc: radius (m)
  double angle = 0;   // arc: turn angle (rad), positive = left
};

struct PeParams {
  double tau = 0.5;       // s
  double v_n = 0.0075;    // m/s
  double lambda = 5.0;    // 1/s
  double lo = 0.7, hi = 1.4;
};

// The core's robustness options in SI units (core::Robustness; all off: the paper law exactly).
// Scenarios without a robot file have them all off; a robot file (docs/robot.md) may set them.
struct RobustnessOptions {
  bool project_links = false;
  double link_min = 0.05, link_max = 1.0;  // m
  bool singularity_guard = false;
  double sin_theta2_min = 0.05;
  bool limit_joint_rates = false;
  double joint_rate_max = 2.0;  // rad/s
  bool limit_wheel_rates = false;
  double wheel_rate_max = 60.0;  // rad/s
  [[nodiscard]] bool any() const { return project_links || singularity_guard || limit_joint_rates || limit_wheel_rates; }
};

// Sensor and actuator models of `wmm-scenario/2` (host_sim/include/wmm/sim/models.hpp runs them).
// Every default is the ideal plant of control-law.md §5.
struct Models {
  // Wheel motors: first-order speed response to duty, driven by the firmware's inner PI loop
  // (fw::WheelSpeedPi) on encoder counts. time_constant == 0: no motor model, the wheel turns at
  // its set-point exactly (the other wheel keys then have no effect).
  struct Wheels {
    double time_constant = 0;      // s
    double max_speed = 100;        // rad/s at full duty (steady state), saturation with the PI's duty limit
    std::uint32_t counts_per_rev = 2000;  // encoder (the firmware's default)
    double inner_period = 0.001;   // s, the PI and encoder rate (SysTick, 1 kHz)
  } wheels;
  // Joint servos: the rate set-point integrates into a position set-point; the joint follows it
  // with a first-order lag, limited in rate and position; feedback quantised.
  struct Servos {
    double time_constant = 0;  // s; 0 = no lag
    double max_rate = std::numeric_limits<double>::infinity();  // rad/s
    std::array<std::array<double, 2>, 3> limits{{{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()},
                                                 {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()},
                                                 {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}}};  // rad
    double resolution = 0;     // rad, feedback quantum; 0 = exact
  } servos;
  // Seam sensor (e1, e2, e3 as the controller receives them).
  struct SeamSensor {
    double resolution = 0;          // m, quantum of e1, e2; 0 = exact
    double noise = 0;               // m, standard deviation of white Gaussian noise on e1, e2
    double heading_resolution = 0;  // rad
    double heading_noise = 0;       // rad
    std::uint32_t latency_ticks = 0;  // the reading of tick k reaches the controller at k + latency
    double dropout = 0;             // probability per tick that no reading arrives (the last one is held)
    std::uint64_t seed = 1;
  } seam_sensor;
  // Wheel slip: the ground speed of each wheel is scale × r × ω during [start, end).
  struct Slip {
    double right = 1, left = 1;
    double start = 0, end = std::numeric_limits<double>::infinity();  // s
  } slip;

  [[nodiscard]] bool wheels_on() const { return wheels.time_constant > 0; }
  [[nodiscard]] bool servos_on() const;
  [[nodiscard]] bool sensor_on() const;
  [[nodiscard]] bool slip_on() const { return right_or_left_slips(); }
  [[nodiscard]] bool ideal() const { return !wheels_on() && !servos_on() && !sensor_on() && !slip_on(); }

 private:
  [[nodiscard]] bool right_or_left_slips() const { return slip.right != 1.0 || slip.left != 1.0; }
};

// One injected fault of `wmm-scenario/2`'s `faults` list or a `wmm-faults/1` file
// (docs/faults.md): active on the ticks with start <= t < end.
struct Fault {
  enum class Kind {
    seam_invalid,      // the seam reading is flagged invalid (sensor lost lock)
    encoder_glitch,    // the encoder count jumps by `value` counts at start (once)
    encoder_stuck,     // the encoder stops counting
    wheel_slip,        // the wheel's ground speed is `value` × r × ω
    servo_stuck,       // the joint does not move
    servo_rate_limit,  // the joint moves at most `value` rad/s
    reference,         // the reference the controller receives is replaced (v_R, ω_R)
    tick_overrun,      // the firmware's tick takes `value` s
    frame_corrupt,     // the sensor frame to the firmware has a flipped byte
    frame_drop,        // the sensor frame to the firmware is lost
  };
  Kind kind = Kind::seam_invalid;
  double start = 0, end = std::numeric_limits<double>::infinity();  // s
  int wheel = -1;  // 0 right, 1 left, -1 both
  std::size_t joint = 0;  // 0..2
  double value = 0;
  double v_R = std::numeric_limits<double>::quiet_NaN();      // reference: NaN = unchanged
  double omega_R = std::numeric_limits<double>::quiet_NaN();
  [[nodiscard]] bool active(double t) const { return t >= start && t < end; }
  [[nodiscard]] bool on_wheel(std::size_t w) const { return wheel < 0 || static_cast<std::size_t>(wheel) == w; }
};

[[nodiscard]] const char* to_string(Fault::Kind k);
// True for faults only the firmware's supervisor can act on (sitl and pil backends).
[[nodiscard]] bool needs_firmware(Fault::Kind k);

struct Scenario {
  std::string file;  // as given to load_scenario, for messages
  int schema_version = 1;
  std::string name;
  double duration = 0;  // s
  double period = 0;    // s

  struct Plant {
    std::array<double, 3> links{};
    double wheel_radius = 0, half_wheelbase = 0;
  } plant;

  std::array<double, 3> joints0{};  // rad
  Pose2 torch0;                     // world, rad

  Pose2 seam_offset;  // added to torch0 to get the seam start
  double speed = 0;   // m/s along the seam
  std::vector<Segment> segments;

  std::array<double, 6> k{};
  std::array<double, 3> gamma{};
  std::array<double, 2> gamma_p{};
  WheelLaw wheel_law = WheelLaw::paper;
  PeParams pe;

  struct Estimates {
    std::array<double, 3> links{};
    double wheel_radius = 0, half_wheelbase = 0;
  } estimates;
  RobustnessOptions robustness;  // from a robot file only (all off otherwise)
  std::string robot_file;        // the robot file the controller settings came from ("" = inline)

  Models models;  // wmm-scenario/2 only; all ideal for version 1
  std::vector<Fault> faults;  // wmm-scenario/2 only; none for version 1

  // Number of ticks N = duration / period (rows k = 0..N of a trace).
  [[nodiscard]] std::uint32_t ticks() const;
};

// Reads and validates a scenario file; throws ScenarioError.
[[nodiscard]] Scenario load_scenario(const std::string& path);
// Same from JSON text; `file` only names the source in messages.
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& file);
// A `wmm-faults/1` file ({"schema": "wmm-faults/1", "faults": [...]}), checked against the
// scenario it will run with (encoder faults need its wheel model); throws ScenarioError.
[[nodiscard]] std::vector<Fault> parse_faults(const std::string& text, const std::string& file, const Scenario& sc);
[[nodiscard]] std::vector<Fault> load_faults(const std::string& path, const Scenario& sc);

}  // namespace wmm::sim
