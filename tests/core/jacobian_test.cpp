// The closed-form joint-rate solve θ̇_d = Ĵ⁻¹·(ẋ, ẏ, φ̇): Ĵ·θ̇_d reproduces (ẋ, ẏ, φ̇), the rates
// match a generic double inverse, and the singularity guard replaces sin θ2 by ±threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support.hpp"
#include "wmm/core/laws.hpp"

namespace wmm::core::test {
namespace {

struct JacobianTest : ::testing::Test {
  std::mt19937_64 rng{777};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
};

// Ĵ⁻¹ of the double reference by solving Ĵ·x = unit vectors (Gaussian elimination).
std::array<std::array<double, 3>, 3> generic_inverse(const std::array<std::array<double, 3>, 3>& J) {
  std::array<std::array<double, 3>, 3> inv{};
  for (std::size_t c = 0; c < 3; ++c) {
    std::array<double, 3> e{};
    e[c] = 1.0;
    const auto x = ref::solve(J, e);
    for (std::size_t r = 0; r < 3; ++r) inv[r][c] = x[r];
  }
  return inv;
}

TEST_F(JacobianTest, RatesMatchGenericInverseForJointsAnywhere) {
  Saturation sat;
  const Robustness rob;
  int checked = 0;
  while (checked < 3000) {
    const std::array<double, 3> th = {uni(-ref::kPi, ref::kPi), uni(-ref::kPi, ref::kPi), uni(-ref::kPi, ref::kPi)};
    if (std::fabs(std::sin(th[1])) < 0.05) continue;  // the geometry envelope
    ++checked;
    const Inputs in = inputs(th, 0, 0, 0, 0, 0);
    const std::array<Length, 3> L = {to_fixed<Length>(uni(0.12, 0.3), "L1"), to_fixed<Length>(uni(0.12, 0.3), "L2"),
                                     to_fixed<Length>(uni(0.12, 0.3), "L3")};
    // Small enough that the rates stay inside Rate (±32 rad/s) down to |sin θ2| = 0.05.
    const ArmTarget target{to_fixed<Speed>(uni(-0.05, 0.05), "xd"), to_fixed<Speed>(uni(-0.05, 0.05), "yd"),
                           to_fixed<Rate>(uni(-0.2, 0.2), "pd")};
    const JointRates j = joint_rates(joint_trig(in.theta), L, target, rob, sat);
    EXPECT_FALSE(j.guarded);
    const auto inv = generic_inverse(ref::jacobian(in_of(in).th, est_of({L, {}, {}}).L));
    const std::array<double, 3> v = {to_double(target.x_dot), to_double(target.y_dot), to_double(target.phi_dot)};
    // The bound the former entry-by-entry test allowed each Ĵ⁻¹ entry (relative 4e-8 over
    // |sin θ2|, plus two lsb of the Q22/Q23 entries), carried through the product with v, plus
    // one lsb of the rate; θ̇3 = φ̇ − θ̇1 − θ̇2 carries those of rows 1 and 2.
    const double s = 1.0 / std::fabs(std::sin(in_of(in).th[1]));
    std::array<double, 3> tol{};
    for (std::size_t r = 0; r < 2; ++r) {
      for (std::size_t c = 0; c < 3; ++c) {
        const double lsb = c < 2 ? std::ldexp(1.0, -22) : std::ldexp(1.0, -23);
        tol[r] += (4e-8 * s * std::fabs(inv[r][c]) + 4e-8 * s * 8.4 + 2 * lsb) * std::fabs(v[c]);
      }
      tol[r] += to_double(Rate::lsb());
    }
    tol[2] = tol[0] + tol[1] + to_double(Rate::lsb());
    for (std::size_t r = 0; r < 3; ++r) {
      double exact = 0;
      for (std::size_t c = 0; c < 3; ++c) exact += inv[r][c] * v[c];
      EXPECT_NEAR(to_double(j.rates[r]), exact, tol[r]) << "row " << r;
    }
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(JacobianTest, SolveReproducesTorchVelocity) {
  Saturation sat;
  const Robustness rob;
  for (int n = 0; n < 5000; ++n) {
    const std::array<double, 3> th = {kHome[0] + uni(-0.3, 0.3), kHome[1] + uni(-0.3, 0.3), kHome[2] + uni(-0.3, 0.3)};
    const Inputs in = inputs(th, 0, 0, 0, 0, 0);
    const std::array<Length, 3> L = {to_fixed<Length>(uni(0.12, 0.3), "L1"), to_fixed<Length>(uni(0.12, 0.3), "L2"),
                                     to_fixed<Length>(uni(0.12, 0.3), "L3")};
    const ArmTarget target{to_fixed<Speed>(uni(-1, 1), "xd"), to_fixed<Speed>(uni(-1, 1), "yd"),
                           to_fixed<Rate>(uni(-3, 3), "pd")};
    const std::array<Rate, 3> thd = joint_rates(joint_trig(in.theta), L, target, rob, sat).rates;
    const auto J = ref::jacobian(in_of(in).th, est_of({L, {}, {}}).L);
    const std::array<double, 3> v = {to_double(target.x_dot), to_double(target.y_dot), to_double(target.phi_dot)};
    for (std::size_t r = 0; r < 3; ++r) {
      double s = 0;
      for (std::size_t c = 0; c < 3; ++c) s += J[r][c] * to_double(thd[c]);
      // Ĵ entries ≤ 0.9 m times the θ̇ error (entries ~1e-7 relative on |θ̇| ≤ 10 rad/s).
      EXPECT_NEAR(s, v[r], 3e-6) << "row " << r;
    }
    // Row 3 of Ĵ is exact by construction (θ̇3 = φ̇ − θ̇1 − θ̇2 before rounding).
    EXPECT_NEAR(to_double(thd[0]) + to_double(thd[1]) + to_double(thd[2]), v[2], 3 * to_double(Rate::lsb()));
  }
  EXPECT_EQ(sat.count(), 0u);
}

TEST_F(JacobianTest, SingularityGuardSubstitutesThreshold) {
  Saturation sat;
  Robustness rob;
  rob.singularity_guard = true;
  rob.sin_theta2_min = Unit::from(0.05);
  const std::array<Length, 3> L = {Length::from(0.2), Length::from(0.2), Length::from(0.2)};
  const ArmTarget along_x{Speed::from(0.01), Speed::zero(), Rate::zero()};
  for (const double th2 : {0.0, 0.01, -0.01, -0.049, ref::kPi - 0.02}) {
    const Inputs in = inputs({2.0, th2, 0.5}, 0, 0, 0, 0, 0);
    const JointRates j = joint_rates(joint_trig(in.theta), L, along_x, rob, sat);
    EXPECT_TRUE(j.guarded) << th2;
    // θ̇1 = ẋ·c12/(L̂1·s) with s = ±0.05 in place of sin θ2 (the former entry bound 1e-5 1/m times ẋ).
    const double s = std::sin(th2) >= 0 ? 0.05 : -0.05;
    EXPECT_NEAR(to_double(j.rates[0]), 0.01 * std::cos(2.0 + th2) / (0.2 * s), 1e-7) << th2;
  }
  const Inputs far = inputs({2.0, 0.3, 0.5}, 0, 0, 0, 0, 0);
  EXPECT_FALSE(joint_rates(joint_trig(far.theta), L, along_x, rob, sat).guarded);
  EXPECT_EQ(sat.count(), 0u);
  // Without the guard, the exact singularity saturates (and says so) instead of dividing by 0.
  const Inputs singular = inputs({2.0, 0.0, 0.5}, 0, 0, 0, 0, 0);
  Saturation s2;
  (void)joint_rates(joint_trig(singular.theta), L, along_x, Robustness{}, s2);
  EXPECT_GT(s2.count(), 0u);
}

}  // namespace
}  // namespace wmm::core::test
