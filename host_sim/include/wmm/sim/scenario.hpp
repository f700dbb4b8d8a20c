#pragma once
// A `wmm-scenario/1` file (control-law spec section 7), loaded strictly: every key checked,
// angles converted from degrees, defaults filled in for the optional keys.
#include <array>
#include <cstdint>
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

struct Scenario {
  std::string file;  // as given to load_scenario, for messages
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

  // Number of ticks N = duration / period (rows k = 0..N of a trace).
  [[nodiscard]] std::uint32_t ticks() const;
};

// Reads and validates a scenario file; throws ScenarioError.
[[nodiscard]] Scenario load_scenario(const std::string& path);
// Same from JSON text; `file` only names the source in messages.
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& file);

}  // namespace wmm::sim
