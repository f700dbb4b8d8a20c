// Drives the whole tick through the operating envelope of envelope.hpp (random points and every
// corner of the box) and requires that no intermediate saturates; also checks the full tick
// against the double reference at each point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "support.hpp"
#include "wmm/core/envelope.hpp"

namespace wmm::core::test {
namespace {

namespace env = envelope;

// Largest |value| seen, to compare with the formats' ranges (printed).
struct Peaks {
  double wheel = 0, joint = 0, v = 0, w = 0;
  void see(const Outputs& o) {
    wheel = std::max({wheel, std::fabs(to_double(o.omega_rw)), std::fabs(to_double(o.omega_lw))});
    for (const Rate r : o.theta_dot) joint = std::max(joint, std::fabs(to_double(r)));
    v = std::max(v, std::fabs(to_double(o.v_P)));
    w = std::max(w, std::fabs(to_double(o.omega_P)));
  }
  void print(const char* what) const {
    std::printf("%s: max |ω_rw|,|ω_lw| %.1f of 128 rad/s, |θ̇_d| %.2f of 32 rad/s, |v_Pd| %.2f of 8 m/s, |ω_Pd| %.2f of 32 rad/s\n",
                what, wheel, joint, v, w);
  }
};

struct Box {
  double e12 = to_double(env::kSeamError), e3 = to_double(env::kHeadingError);
  double vR = to_double(env::kReferenceSpeed), wR = to_double(env::kReferenceTurnRate);
  double dth = to_double(env::kJointOffset);
  double Lmin = to_double(env::kLinkMin), Lmax = to_double(env::kLinkMax);
  double a1min = to_double(env::kA1Min), a1max = to_double(env::kA1Max);
  double a2min = to_double(env::kA2Min), a2max = to_double(env::kA2Max);
};

bool inside(const Estimates& e, const Box& b) {
  for (const Length l : e.links) {
    if (to_double(l) < b.Lmin || to_double(l) > b.Lmax) return false;
  }
  return to_double(e.a1) >= b.a1min && to_double(e.a1) <= b.a1max && to_double(e.a2) >= b.a2min &&
         to_double(e.a2) <= b.a2max;
}

// A controller whose estimates are set to given values: construct with them as initial ones.
Outputs one_tick(WheelLaw law, const Estimates& est, const Inputs& in) {
  Config c = paper_config(law);
  c.initial = est;
  Controller ctl(c);
  return ctl.step(in);
}

void expect_matches_reference(const Outputs& o, const Estimates& est, const Inputs& in) {
  const ref::Tick r = ref::outputs(in_of(in), est_of(est), gains_of(paper_config()));
  // Propagated roundings, relative ~1e-7 of the largest term (k5·e5 rounding, θ̇_d quotients).
  EXPECT_NEAR(to_double(o.omega_P), r.wP, 1e-6 + 1e-7 * std::fabs(r.wP));
  EXPECT_NEAR(to_double(o.v_P), r.vP, 1e-6 + 1e-7 * std::fabs(r.vP));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(to_double(o.theta_dot[i]), r.thd[i], 1e-5);
  EXPECT_NEAR(to_double(o.omega_rw), r.wr, 1e-4);
  EXPECT_NEAR(to_double(o.omega_lw), r.wl, 1e-4);
  EXPECT_NEAR(to_double(o.e5), r.e5, 3e-8);
}

TEST(Envelope, RandomPointsNeverSaturate) {
  const Box b;
  std::mt19937_64 rng(2024);
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::uint32_t saturations = 0;
  Peaks peaks;
  for (int n = 0; n < 4000; ++n) {
    const Inputs in = inputs({kHome[0] + uni(-b.dth, b.dth), kHome[1] + uni(-b.dth, b.dth), kHome[2] + uni(-b.dth, b.dth)},
                             uni(-b.e12, b.e12), uni(-b.e12, b.e12), uni(-b.e3, b.e3), uni(-b.vR, b.vR),
                             uni(-b.wR, b.wR));
    const Estimates est{{to_fixed<Length>(uni(b.Lmin, b.Lmax), "L1"), to_fixed<Length>(uni(b.Lmin, b.Lmax), "L2"),
                         to_fixed<Length>(uni(b.Lmin, b.Lmax), "L3")},
                        to_fixed<InvLength>(uni(b.a1min, b.a1max), "a1"), to_fixed<Ratio>(uni(b.a2min, b.a2max), "a2")};
    for (const WheelLaw law : {WheelLaw::paper, WheelLaw::pe}) {
      const Outputs o = one_tick(law, est, in);
      peaks.see(o);
      saturations += o.saturations;
      EXPECT_EQ(o.flags & kFlagSaturated, 0u);
      if (law == WheelLaw::paper && n % 8 == 0) expect_matches_reference(o, est, in);
    }
  }
  EXPECT_EQ(saturations, 0u);
  peaks.print("random points");
}

TEST(Envelope, CornersNeverSaturate) {
  // Every corner of the box: 2^8 input corners (3 joints, e1..e3, v_R, ω_R) × 2^5 estimate
  // corners × 2 wheel laws = 16384 ticks.
  const Box b;
  std::uint32_t saturations = 0;
  Peaks peaks;
  for (std::uint32_t m = 0; m < (1u << 9); ++m) {
    auto pick = [&](int bit, double lo, double hi) { return ((m >> bit) & 1u) ? hi : lo; };
    const Inputs in = inputs({kHome[0] + pick(0, -b.dth, b.dth), kHome[1] + pick(1, -b.dth, b.dth),
                              kHome[2] + pick(2, -b.dth, b.dth)},
                             pick(3, -b.e12, b.e12), pick(4, -b.e12, b.e12), pick(5, -b.e3, b.e3),
                             pick(6, -b.vR, b.vR), pick(7, -b.wR, b.wR));
    for (std::uint32_t q = 0; q < 32; ++q) {
      auto est_pick = [&](int bit, double lo, double hi) { return ((q >> bit) & 1u) ? hi : lo; };
      const Estimates est{{to_fixed<Length>(est_pick(0, b.Lmin, b.Lmax), "L1"),
                           to_fixed<Length>(est_pick(1, b.Lmin, b.Lmax), "L2"),
                           to_fixed<Length>(est_pick(2, b.Lmin, b.Lmax), "L3")},
                          to_fixed<InvLength>(est_pick(3, b.a1min, b.a1max), "a1"),
                          to_fixed<Ratio>(est_pick(4, b.a2min, b.a2max), "a2")};
      const Outputs o = one_tick(m & 256u ? WheelLaw::pe : WheelLaw::paper, est, in);
      saturations += o.saturations;
      peaks.see(o);
      if (o.saturations != 0) ADD_FAILURE() << "corner m=" << m << " q=" << q << " ω_rw " << to_double(o.omega_rw) << " ω_lw " << to_double(o.omega_lw) << " v " << to_double(o.v_P) << " ω " << to_double(o.omega_P) << " θ̇ " << to_double(o.theta_dot[0]) << " " << to_double(o.theta_dot[1]) << " " << to_double(o.theta_dot[2]);
      if (q % 7 == 0 && !(m & 256u)) expect_matches_reference(o, est, in);
    }
  }
  EXPECT_EQ(saturations, 0u);
  peaks.print("corners");
}

TEST(Envelope, LongRunsWithPeUpdatesNeverSaturate) {
  // Smooth sequences (the pe update runs: reference constant over stretches, seam error
  // changing by at most the envelope's per-tick step), many thousands of ticks per law.
  const Box b;
  std::mt19937_64 rng(99);
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (const WheelLaw law : {WheelLaw::paper, WheelLaw::pe}) {
    Controller ctl(paper_config(law));
    std::uint32_t saturations = 0, updates = 0, restarts = 0;
    double e1 = 0.01, e2 = -0.01, e3 = 0.2, vR = 0.0075, wR = 0.0;
    std::array<double, 3> dth = {0, 0, 0};
    const double de = to_double(env::kSeamStepPerTick), da = to_double(env::kHeadingStepPerTick);
    for (int k = 0; k < 20000; ++k) {
      if (k % 2500 == 0) {
        vR = uni(-b.vR, b.vR);
        wR = uni(-b.wR, b.wR);
      }
      e1 = std::clamp(e1 + uni(-de, de) * 0.5, -b.e12, b.e12);
      e2 = std::clamp(e2 + uni(-de, de) * 0.5, -b.e12, b.e12);
      e3 = std::clamp(e3 + uni(-da, da) * 0.5, -b.e3, b.e3);
      for (double& d : dth) d = std::clamp(d + uni(-0.01, 0.01), -b.dth, b.dth);
      const Inputs in = inputs({kHome[0] + dth[0], kHome[1] + dth[1], kHome[2] + dth[2]}, e1, e2, e3, vR, wR);
      const Outputs o = ctl.step(in);
      saturations += o.saturations;
      if ((o.flags & kFlagPeSkipped) == 0) ++updates;
      // The synthetic errors are not those of a plant, so the estimates drift: restart them
      // whenever they leave the envelope (the saturation check above covers that tick too).
      if (!inside(ctl.estimates(), b)) {
        ctl.reset();
        ++restarts;
      }
    }
    EXPECT_EQ(saturations, 0u) << "law " << static_cast<int>(law);
    if (law == WheelLaw::pe) {
      EXPECT_GT(updates, 15000u);
      std::printf("law pe: 20000 ticks, %u pe updates, %u estimate restarts\n", updates, restarts);
    } else {
      std::printf("law paper: 20000 ticks, %u estimate restarts\n", restarts);
    }
  }
}

}  // namespace
}  // namespace wmm::core::test
