// Ideal plant: RK4 against the closed-form solution for constant set-points, its order,
// and the torch pose / seam error against hand computations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_util.hpp"
#include "wmm/sim/plant.hpp"

namespace wmm::sim {
namespace {

constexpr double pi = std::numbers::pi;

const Scenario::Plant kTruth{{0.2, 0.2, 0.2}, 0.025, 0.1};
const PlantState kStart{0.1, -0.2, 0.3, {2.0, -1.5, 0.7}};
const ActuatorCommand kCmd{{0.05, -0.02, 0.03}, 6.0, 2.0};  // v = 0.1 m/s, ω = 0.5 rad/s

// Exact solution of the platform and joints for constant set-points.
PlantState closed_form(double t) {
  const double v = kTruth.wheel_radius * (kCmd.omega_rw + kCmd.omega_lw) / 2;
  const double w = kTruth.wheel_radius * (kCmd.omega_rw - kCmd.omega_lw) / (2 * kTruth.half_wheelbase);
  PlantState s = kStart;
  s.Phi_P = kStart.Phi_P + w * t;
  s.X_P = kStart.X_P + v / w * (std::sin(s.Phi_P) - std::sin(kStart.Phi_P));
  s.Y_P = kStart.Y_P - v / w * (std::cos(s.Phi_P) - std::cos(kStart.Phi_P));
  for (std::size_t j = 0; j < 3; ++j) s.theta[j] = kStart.theta[j] + kCmd.theta_dot[j] * t;
  return s;
}

double position_error(const PlantState& a, const PlantState& b) { return std::hypot(a.X_P - b.X_P, a.Y_P - b.Y_P); }

TEST(Plant, WheelsMoveThePlatformWithTrueRadiusAndWheelbase) {
  const Plant p(kTruth, kStart, 1);
  EXPECT_DOUBLE_EQ(p.platform_speed(kCmd), 0.1);
  EXPECT_DOUBLE_EQ(p.platform_rate(kCmd), 0.5);
}

TEST(Plant, AgreesWithClosedFormOnConstantSetPoints) {
  Plant p(kTruth, kStart, 10);
  for (int k = 0; k < 100; ++k) p.advance(kCmd, 0.01);
  const PlantState exact = closed_form(1.0);
  // 1000 RK4 steps: truncation ~1e-17 per step, the rest is rounding.
  EXPECT_LT(position_error(p.state(), exact), 1e-12);
  EXPECT_NEAR(p.state().Phi_P, exact.Phi_P, 1e-12);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(p.state().theta[j], exact.theta[j], 1e-12);
}

TEST(Plant, Rk4IsFourthOrder) {
  // One long tick (ω·T = 1.5 rad) with 1, 2, 4 sub-steps: halving h divides the error by ~16.
  const double T = 3.0;
  const PlantState exact = closed_form(T);
  double prev = 0;
  for (int n : {1, 2, 4}) {
    Plant p(kTruth, kStart, n);
    p.advance(kCmd, T);
    const double err = position_error(p.state(), exact);
    if (n > 1) {
      const double ratio = prev / err;
      EXPECT_GT(ratio, 12.0) << n;
      EXPECT_LT(ratio, 20.0) << n;
    }
    prev = err;
  }
}

TEST(Plant, TorchPoseFromPlatformJointsAndTrueLinks) {
  const Plant p(kTruth, kStart, 1);
  const TorchPose E = p.torch();
  const auto& q = kStart.theta;
  // Joint positions chained by hand in the world frame.
  double x = kStart.X_P, y = kStart.Y_P, a = kStart.Phi_P;
  for (std::size_t j = 0; j < 3; ++j) {
    a += q[j];
    x += kTruth.links[j] * std::cos(a);
    y += kTruth.links[j] * std::sin(a);
  }
  EXPECT_NEAR(E.X, x, 1e-15);
  EXPECT_NEAR(E.Y, y, 1e-15);
  EXPECT_NEAR(E.Phi, a - pi / 2, 1e-15);
}

TEST(Plant, PaperInitialStateAndSeamError) {
  const Scenario sc = test::repo_scenario("paper-straight");
  const PlantState s0 = initial_state(sc);
  EXPECT_NEAR(s0.Phi_P, -15 * pi / 180, 1e-15);  // θ1+θ2+θ3 = π/2 at the start
  const Plant p(sc.plant, s0, 10);
  const TorchPose E = p.torch();
  EXPECT_NEAR(E.X, 0.275, 1e-15);
  EXPECT_NEAR(E.Y, 0.395, 1e-15);
  EXPECT_NEAR(E.Phi, -15 * pi / 180, 1e-15);
  // Seam starts 5 mm, 5 mm away in world axes, heading 0: rotate into the torch frame.
  const SeamError e = p.seam_error(0.280, 0.400, 0.0);
  const double c = std::cos(-15 * pi / 180), s = std::sin(-15 * pi / 180);
  EXPECT_NEAR(e.e1, c * 0.005 + s * 0.005, 1e-15);
  EXPECT_NEAR(e.e2, -s * 0.005 + c * 0.005, 1e-15);
  EXPECT_NEAR(e.e3, 15 * pi / 180, 1e-15);
  EXPECT_NEAR(e.e1, 3.5355339e-3, 1e-9);
  EXPECT_NEAR(e.e2, 6.1237244e-3, 1e-9);
}

TEST(Plant, HeadingErrorIsWrapped) {
  const Plant p(kTruth, {0, 0, 3.0, {pi / 2, 0, 0}}, 1);  // torch heading 3.0 rad
  EXPECT_NEAR(p.seam_error(0, 0, -3.0).e3, -6.0 + 2 * pi, 1e-15);
  EXPECT_NEAR(p.seam_error(0, 0, 3.0 + 2 * pi + 0.1).e3, 0.1, 1e-14);
  EXPECT_NEAR(wrap_angle(-pi), pi, 0.0);
  EXPECT_NEAR(wrap_angle(pi), pi, 0.0);
}

}  // namespace
}  // namespace wmm::sim
