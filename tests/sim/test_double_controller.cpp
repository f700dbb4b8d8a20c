// Double reference controller: closed-loop identities of the spec (exact model gives
// Ė_E = −K·E_E, wheel commands realise the platform command), the paper-law lag, the pe
// identifier's convergence, and V1 never rising with exact estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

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

std::vector<TraceRow> trace_of(const Scenario& sc, ControllerBackend& backend) {
  std::vector<TraceRow> rows;
  RunOptions opt;
  opt.on_row = [&rows](const TraceRow& r) { rows.push_back(r); };
  (void)run(sc, backend, opt);
  return rows;
}

// With the model exact, the commanded velocities make the seam error decay as −K·E_E
// (spec section 4 step 1); checked by moving plant and reference a microsecond.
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
  const auto rows = trace_of(sc, ctl);
  const TraceRow& end = rows.back();
  // Section 4a: e1 ≈ v_R·(r̂/r − 1)/k1, about 0.5 mm; e2, e3 go to zero.
  const double predicted = sc.speed * (end.r_hat / sc.plant.wheel_radius - 1) / sc.k[0];
  std::printf("paper-straight, paper law: e1(60 s) = %.4f mm, v_R(r̂/r−1)/k1 = %.4f mm, r̂ = %.4f mm\n",
              end.e[0] * 1e3, predicted * 1e3, end.r_hat * 1e3);
  EXPECT_GT(end.e[0], 0.4e-3);
  EXPECT_LT(end.e[0], 0.6e-3);
  EXPECT_NEAR(end.e[0], predicted, 0.05 * predicted);
  // Steady: e1 changes by less than 1 µm over the last 10 s.
  EXPECT_NEAR(rows[rows.size() - 1001].e[0], end.e[0], 1e-6);
  EXPECT_LT(std::abs(end.e[1]), 1e-5);
  EXPECT_LT(std::abs(end.e[2]), 1e-5);
}

TEST(DoubleController, PeLawConvergesOnStraightSeam) {
  const Scenario sc = test::repo_scenario("paper-straight-pe");
  ASSERT_EQ(sc.wheel_law, WheelLaw::pe);
  DoubleController ctl(sc);
  const auto rows = trace_of(sc, ctl);
  double max_e12 = 0, max_e3 = 0;
  for (const TraceRow& r : rows) {
    if (r.t < 10.0 - 1e-9) continue;
    max_e12 = std::max({max_e12, std::abs(r.e[0]), std::abs(r.e[1])});
    max_e3 = std::max(max_e3, std::abs(r.e[2]));
  }
  const double r_err = (rows.back().r_hat - sc.plant.wheel_radius) / sc.plant.wheel_radius;
  std::printf("paper-straight-pe: from 10 s max |e1|,|e2| = %.2e m, max |e3| = %.2e rad; r̂(60 s) error %+.4f %%\n",
              max_e12, max_e3, 100 * r_err);
  EXPECT_LT(max_e12, 1e-4);
  EXPECT_LT(max_e3, 1e-3);
  EXPECT_LT(std::abs(r_err), 0.01);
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
