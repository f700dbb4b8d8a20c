// Double reference controller: closed-loop identities of the spec (exact model gives
// Ė_E = −K·E_E, wheel commands realise the platform command), the paper-law lag, the pe
// identifier's convergence, and V1 never rising with exact estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "closed_loop_checks.hpp"
#include "sim_test_util.hpp"
#include "wmm/sim/double_controller.hpp"
#include "wmm/sim/plant.hpp"
#include "wmm/sim/runner.hpp"
#include "wmm/sim/seam.hpp"

namespace wmm::sim {
namespace {

constexpr double pi = std::numbers::pi;

Scenario exact_estimates(Scenario sc) {
  sc.estimates.links = sc.plant.links;
  sc.estimates.wheel_radius = sc.plant.wheel_radius;
  sc.estimates.half_wheelbase = sc.plant.half_wheelbase;
  return sc;
}

using test::trace_of;

// With the model exact, the commanded velocities make the seam error decay as −K·E_E
// (control-law.md §4 step 1); checked by moving plant and reference a microsecond.
void expect_error_rate_is_minus_K_E(const Scenario& sc, const Seam& seam, double t0) {
  PlantState s0 = initial_state(sc);
  s0.theta[1] += 0.2;  // off home, so that e4..e6 ≠ 0 and the platform law matters too
  Plant plant(sc.plant, s0, 4);
  const Reference r0 = reference_at(seam, sc.speed, t0);
  const SeamError e0 = plant.seam_error(r0.x, r0.y, r0.heading);
  DoubleController ctl(sc);
  const TickOutput out = ctl.step({0, plant.state().theta, e0.e1, e0.e2, e0.e3, r0.v, r0.omega});
  const double dt = 1e-6;
  plant.advance({out.theta_dot, out.omega_rw, out.omega_lw}, dt);
  const Reference r1 = reference_at(seam, sc.speed, t0 + dt);
  const SeamError e1 = plant.seam_error(r1.x, r1.y, r1.heading);
  const double rate[3] = {(e1.e1 - e0.e1) / dt, (e1.e2 - e0.e2) / dt, (e1.e3 - e0.e3) / dt};
  const double want[3] = {-sc.k[0] * e0.e1, -sc.k[1] * e0.e2, -sc.k[2] * e0.e3};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rate[i], want[i], 1e-6 * (1 + std::abs(want[i]))) << "e" << i + 1;
}

TEST(DoubleController, ExactModelGivesErrorRateMinusKE) {
  const Scenario sc = exact_estimates(test::repo_scenario("paper-straight"));
  expect_error_rate_is_minus_K_E(sc, seam_of(sc), 0.0);
  // On an arc (ω_R ≠ 0): a seam that is all arc, starting at the same place.
  const Seam arc({0.28, 0.40, 0.0}, {{Segment::Kind::arc, 0.3, 0.3, 1.0}});
  expect_error_rate_is_minus_K_E(sc, arc, 5.0);
}

TEST(DoubleController, WheelCommandsRealiseThePlatformCommand) {
  const Scenario sc = exact_estimates(test::repo_scenario("paper-straight"));
  DoubleController ctl(sc);
  const TickOutput out = ctl.step({0, {2.2, -1.4, 0.9}, 0.003, -0.002, 0.1, 0.0075, 0.02});
  const double r = sc.plant.wheel_radius, b = sc.plant.half_wheelbase;
  EXPECT_NEAR(r * (out.omega_rw + out.omega_lw) / 2, out.v_P, 1e-15);
  EXPECT_NEAR(r * (out.omega_rw - out.omega_lw) / (2 * b), out.omega_P, 1e-14);
  EXPECT_NEAR(out.e6, 2.2 - 1.4 + 0.9 - pi / 2, 1e-15);
  EXPECT_EQ(out.r_hat, r);
}

TEST(DoubleController, PaperLawLagsOnStraightSeam) {
  const Scenario sc = test::repo_scenario("paper-straight");
  DoubleController ctl(sc);
  test::expect_section4a_lag(sc, trace_of(sc, ctl), "double");
}

TEST(DoubleController, PeLawConvergesOnStraightSeam) {
  const Scenario sc = test::repo_scenario("paper-straight-pe");
  ASSERT_EQ(sc.wheel_law, WheelLaw::pe);
  DoubleController ctl(sc);
  test::expect_pe_figures(sc, trace_of(sc, ctl), "double");
  EXPECT_EQ(ctl.pe_clips(), 0u);
}

TEST(DoubleController, FrozenLawKeepsWheelEstimates) {
  Scenario sc = test::repo_scenario("paper-straight");
  sc.wheel_law = WheelLaw::frozen;
  sc.duration = 5.0;
  DoubleController ctl(sc);
  for (const TraceRow& r : trace_of(sc, ctl)) {
    EXPECT_DOUBLE_EQ(r.r_hat, sc.estimates.wheel_radius);
    EXPECT_DOUBLE_EQ(r.b_hat, sc.estimates.half_wheelbase);
  }
}

// V1 = ½|E_E|² + ½·Σ γi·L̃i²; continuous-time V̇1 = −E_EᵀK·E_E < 0. Allowed per-tick rise:
// rounding only — about 16 ulps of V1(0) ≈ 0.035 (the O(T²) terms of the discrete tick
// are dominated by −T·E_EᵀK·E_E on this run and show no rise).
constexpr double kV1RiseBound = 1e-15;

double v1(const TraceRow& r, const Scenario& sc) {
  double v = 0.5 * (r.e[0] * r.e[0] + r.e[1] * r.e[1] + r.e[2] * r.e[2]);
  for (std::size_t i = 0; i < 3; ++i) {
    const double d = r.L_hat[i] - sc.plant.links[i];
    v += 0.5 * sc.gamma[i] * d * d;
  }
  return v;
}

double max_v1_rise(const Scenario& sc, ControllerBackend& backend) {
  const auto rows = trace_of(sc, backend);
  double rise = -1e300;
  for (std::size_t k = 1; k < rows.size(); ++k) rise = std::max(rise, v1(rows[k], sc) - v1(rows[k - 1], sc));
  return rise;
}

Scenario lyapunov_scenario() {
  Scenario sc = exact_estimates(test::repo_scenario("paper-straight"));
  sc.wheel_law = WheelLaw::frozen;
  sc.duration = 30.0;
  return sc;
}

TEST(DoubleController, LyapunovV1NeverRisesWithExactEstimates) {
  const Scenario sc = lyapunov_scenario();
  DoubleController ctl(sc);
  const double rise = max_v1_rise(sc, ctl);
  std::printf("double: largest one-tick rise of V1 = %.3e (bound %.0e)\n", rise, kV1RiseBound);
  EXPECT_LE(rise, kV1RiseBound);
}

}  // namespace
}  // namespace wmm::sim

namespace wmm::sim {
namespace {

// Platform law and adaptation of one tick against the spec's formulas worked by hand, with
// inputs chosen so that most terms vanish (the Jacobian part is covered by the −K·E test).
TEST(DoubleController, PlatformLawAndUpdatesByHand) {
  Scenario sc = test::repo_scenario("paper-straight");
  const double k1 = sc.k[0], k4 = sc.k[3], k5 = sc.k[4], k6 = sc.k[5], T = sc.period;
  const double L = 0.195, D = L * std::sqrt(2.0) + L;  // L̂ all equal: D̂ = L̂(sin 3π/4 + sin π/4) + L̂
  const Joints q{3 * pi / 4 + 0.05, -pi / 2, pi / 4 + 0.02};
  // x̂_E, ŷ_E chained by hand.
  const double x = L * (std::cos(q[0]) + std::cos(q[0] + q[1]) + std::cos(q[0] + q[1] + q[2]));
  const double y = L * (std::sin(q[0]) + std::sin(q[0] + q[1]) + std::sin(q[0] + q[1] + q[2]));
  const double e6 = 0.07, e1 = 0.002;  // θ1+θ2+θ3 − π/2
  DoubleController ctl(sc);
  // E_E = (e1, 0, 0), v_R = ω_R = 0: ω_E = 0, u = v_E = k1·e1, w = 0.
  const TickOutput out = ctl.step({0, q, e1, 0.0, 0.0, 0.0, 0.0});
  EXPECT_NEAR(out.e4, x, 1e-15);
  EXPECT_NEAR(out.e5, y - D, 1e-15);
  EXPECT_NEAR(out.e6, e6, 1e-15);
  const double w_Pd = k5 * (y - D) * k1 * e1 + k6 * std::sin(e6);
  const double v_Pd = D * w_Pd + k1 * e1 * std::cos(e6) + k4 * x;
  EXPECT_NEAR(out.omega_P, w_Pd, 1e-15);
  EXPECT_NEAR(out.v_P, v_Pd, 1e-15);
  EXPECT_NEAR(out.omega_rw, (v_Pd + 0.11 * w_Pd) / 0.027, 1e-12);
  EXPECT_NEAR(out.omega_lw, (v_Pd - 0.11 * w_Pd) / 0.027, 1e-12);
  // The torch heading rate φ̇ = ω_E − ω_Pd is the sum of the joint rates (Ĵ's last row).
  EXPECT_NEAR(out.theta_dot[0] + out.theta_dot[1] + out.theta_dot[2], -w_Pd, 1e-13);

  // Updates, seen in the next tick's estimates: links (eq. 29) and paper wheel law (47, 48).
  const TickOutput next = ctl.step({1, q, 0.0, 0.0, 0.0, 0.0, 0.0});
  const double beta[3] = {q[1] + q[2], q[2], 0.0};
  double Omega = w_Pd;
  for (std::size_t i = 0; i < 3; ++i) {
    Omega += out.theta_dot[i];
    EXPECT_NEAR(next.L_hat[i], L + T / sc.gamma[i] * Omega * e1 * std::cos(beta[i]), 1e-15) << i;
  }
  const double a1 = 1 / 0.027 + T * sc.gamma_p[0] * x * v_Pd;
  const double a2 = 0.11 / 0.027 + T * sc.gamma_p[1] * w_Pd * (e6 - x * D);
  EXPECT_NEAR(next.r_hat, 1 / a1, 1e-15);
  EXPECT_NEAR(next.b_hat, a2 / a1, 1e-15);
}

}  // namespace
}  // namespace wmm::sim
