// The closed-form Ĵ⁻¹ and the joint-rate solve: Ĵ·θ̇_d reproduces (ẋ, ẏ, φ̇), the entries match a
// generic double inverse, and the singularity guard replaces sin θ2 by ±threshold.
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

TEST_F(JacobianTest, EntriesMatchGenericInverseForJointsAnywhere) {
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
    const JacobianInverse j = jacobian_inverse(joint_trig(in.theta), L, rob, sat);
    EXPECT_FALSE(j.guarded);
    const auto inv = generic_inverse(ref::jacobian(in_of(in).th, est_of({L, {}, {}}).L));
    for (std::size_t r = 0; r < 2; ++r) {
      // Relative: sin/cos 1e-8 over |sin θ2| ≥ 0.05, reciprocals ~1e-8, two roundings to Q22/Q23.
      const double s = 1.0 / std::fabs(std::sin(in_of(in).th[1]));
      for (std::size_t c = 0; c < 2; ++c) {
        EXPECT_NEAR(to_double(j.xy[r][c]), inv[r][c], 4e-8 * s * std::fabs(inv[r][c]) + 4e-8 * s * 8.4 +
                                                          2 * to_double(JinvEntry::lsb()))
            << "row " << r << " col " << c;
      }
      EXPECT_NEAR(to_double(j.phi[r]), inv[r][2], 4e-8 * s * std::fabs(inv[r][2]) + 4e-8 * s * 8.4 +
                                                     2 * to_double(JinvAngle::lsb()));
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
    const std::array<Rate, 3> thd = joint_rates(jacobian_inverse(joint_trig(in.theta), L, rob, sat), target, sat);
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
  for (const double th2 : {0.0, 0.01, -0.01, -0.049, ref::kPi - 0.02}) {
    const Inputs in = inputs({2.0, th2, 0.5}, 0, 0, 0, 0, 0);
    const JacobianInverse j = jacobian_inverse(joint_trig(in.theta), L, rob, sat);
    EXPECT_TRUE(j.guarded) << th2;
    // Row 1 is c12/(L̂1·s) with s = ±0.05 in place of sin θ2.
    const double s = std::sin(th2) >= 0 ? 0.05 : -0.05;
    EXPECT_NEAR(to_double(j.xy[0][0]), std::cos(2.0 + th2) / (0.2 * s), 1e-5) << th2;
  }
  const Inputs far = inputs({2.0, 0.3, 0.5}, 0, 0, 0, 0, 0);
  EXPECT_FALSE(jacobian_inverse(joint_trig(far.theta), L, rob, sat).guarded);
  EXPECT_EQ(sat.count(), 0u);
  // Without the guard, the exact singularity saturates (and says so) instead of dividing by 0.
  const Inputs singular = inputs({2.0, 0.0, 0.5}, 0, 0, 0, 0, 0);
  Saturation s2;
  (void)jacobian_inverse(joint_trig(singular.theta), L, Robustness{}, s2);
  EXPECT_GT(s2.count(), 0u);
}

}  // namespace
}  // namespace wmm::core::test
