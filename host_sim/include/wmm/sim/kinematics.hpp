#pragma once
// Arm and platform geometry of control-law.md §1, in double precision.
#include <array>
#include <cmath>
#include <numbers>

namespace wmm::sim {

using Joints = std::array<double, 3>;
using Links = std::array<double, 3>;

// Torch tip in the platform (moving) frame.
struct ArmPoint {
  double x = 0, y = 0;
};

[[nodiscard]] inline ArmPoint arm_tip(const Joints& q, const Links& L) {
  const double a1 = q[0], a12 = q[0] + q[1], a123 = q[0] + q[1] + q[2];
  return {L[0] * std::cos(a1) + L[1] * std::cos(a12) + L[2] * std::cos(a123),
          L[0] * std::sin(a1) + L[1] * std::sin(a12) + L[2] * std::sin(a123)};
}

// Torch heading relative to the platform heading: θ1+θ2+θ3 − π/2.
[[nodiscard]] inline double torch_relative_heading(const Joints& q) {
  return q[0] + q[1] + q[2] - std::numbers::pi / 2;
}

// D = L1·sin(3π/4) + L2·sin(π/4) + L3, the home-pose reach.
[[nodiscard]] inline double home_reach(const Links& L) {
  return (L[0] + L[1]) * (std::numbers::sqrt2 / 2) + L[2];
}

// Wraps an angle to (−π, π].
[[nodiscard]] inline double wrap_angle(double a) {
  const double two_pi = 2 * std::numbers::pi;
  double w = std::remainder(a, two_pi);  // [−π, π]
  if (w <= -std::numbers::pi) w += two_pi;
  return w;
}

}  // namespace wmm::sim
