#pragma once
// A `wmm-robot/1` file (docs/robot.md): everything the board needs and nothing about a simulated
// plant: the control period, gains, adaptation and its wheel law, initial estimates, robustness
// options and the supervisor's limits. Loaded strictly (every key checked, "FILE: /json/pointer:
// problem"), and checked against everything core::validate and the board's scheduler refuse,
// so a file that loads is a file the board accepts.
#include <array>
#include <cstdint>
#include <string>

#include "wmm/core/interface.hpp"
#include "wmm/sim/scenario.hpp"
#include "wmm/wire/board_limits.hpp"

namespace wmm::sim {

// The supervisor's limits and the wheel loop's encoder checks, in the file's units; the board
// receives them as wire::BoardLimits (board_limits()), and the defaults are that struct's. Ticks are control ticks unless named periods (1 ms, the
// inner wheel loop).
struct SupervisorSettings {
  bool auto_start = false;              // track without an operator start
  std::uint16_t arm_ticks = 50;         // valid ticks in armed before tracking may start
  std::uint16_t seam_ride_through_ticks = 5;  // bad seam readings ridden through on the last good one
  double reach_limit = 0.3;             // rad, |θi − θi*| beyond which the arm is out of reach
  std::uint16_t max_reach_ticks = 2;    // ticks out of reach before safe_stop
  double following_limit = 0.02;        // rad, |θd,i − θi| beyond which a servo is not following
  std::uint16_t max_following_ticks = 10;
  std::uint16_t max_saturated_ticks = 100;
  std::uint16_t max_singular_ticks = 100;
  std::int32_t encoder_glitch_counts = 64;      // counts in one 1 ms period above which a sample is a glitch
  std::uint16_t encoder_glitch_periods = 3;     // glitches in a row that make an encoder fault
  std::uint16_t encoder_stuck_periods = 500;    // 1 ms periods without a count (while driven) that make one
  double encoder_stuck_min_speed = 0.05;        // rad/s, set-point below which silence is not stuck
  friend bool operator==(const SupervisorSettings&, const SupervisorSettings&) = default;
};

struct Robot {
  std::string file;  // as given to load_robot, for messages
  std::string name;
  double period = 0;  // s
  std::array<double, 6> k{};
  std::array<double, 3> gamma{};
  std::array<double, 2> gamma_p{};
  WheelLaw wheel_law = WheelLaw::pe;
  PeParams pe;
  Scenario::Estimates estimates;
  RobustnessOptions robustness;
  SupervisorSettings supervisor;
};

// Reads and checks a robot file; throws ScenarioError. board_checks = false skips what only the
// board refuses (fixed-point words, core::validate, the scheduler): for testing the board's own
// refusal (wmm-station upload --skip-board-checks).
[[nodiscard]] Robot load_robot(const std::string& path, bool board_checks = true);
[[nodiscard]] Robot parse_robot(const std::string& text, const std::string& file, bool board_checks = true);

// A scenario's controller settings as a robot (supervisor: the board's defaults), checked as a
// robot file is (the board's refusals; messages name the scenario file); throws ScenarioError.
[[nodiscard]] Robot robot_of(const Scenario& sc);

// The core Config of a robot (the words the board receives).
[[nodiscard]] core::Config core_config(const Robot& robot);
// The limits of a robot's Config frame (its supervisor block as fixed-point words).
[[nodiscard]] wire::BoardLimits board_limits(const Robot& robot);

}  // namespace wmm::sim
