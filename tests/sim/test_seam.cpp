// Seam geometry against closed forms: lines, left and right arcs, junctions, the end.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_util.hpp"
#include "wmm/sim/seam.hpp"

namespace wmm::sim {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double kTol = 1e-12;

Segment line(double len) { return {Segment::Kind::line, len, 0, 0}; }
Segment arc(double radius, double angle) { return {Segment::Kind::arc, radius * std::abs(angle), radius, angle}; }

TEST(Seam, LineGoesStraightAhead) {
  const Seam seam({1.0, 2.0, pi / 6}, {line(2.0)});
  const SeamPoint p = seam.at(1.5);
  EXPECT_NEAR(p.x, 1.0 + 1.5 * std::cos(pi / 6), kTol);
  EXPECT_NEAR(p.y, 2.0 + 1.5 * std::sin(pi / 6), kTol);
  EXPECT_NEAR(p.heading, pi / 6, kTol);
  EXPECT_EQ(p.curvature, 0.0);
  EXPECT_FALSE(p.beyond_end);
  EXPECT_DOUBLE_EQ(seam.length(), 2.0);
}

TEST(Seam, LeftArcTurnsAboutItsCentre) {
  const Seam seam({0, 0, 0}, {line(1.0), arc(0.5, pi / 2)});
  const SeamPoint p = seam.at(1.0 + 0.5 * pi / 4);  // 45° into the arc, centre (1, 0.5)
  EXPECT_NEAR(p.x, 1.0 + 0.5 * std::sin(pi / 4), kTol);
  EXPECT_NEAR(p.y, 0.5 - 0.5 * std::cos(pi / 4), kTol);
  EXPECT_NEAR(p.heading, pi / 4, kTol);
  EXPECT_DOUBLE_EQ(p.curvature, 2.0);
}

TEST(Seam, RightArcTurnsTheOtherWay) {
  const Seam seam({0, 0, 0}, {line(1.0), arc(0.5, -pi / 2)});
  const SeamPoint p = seam.at(1.0 + 0.5 * pi / 4);  // centre (1, −0.5)
  EXPECT_NEAR(p.x, 1.0 + 0.5 * std::sin(pi / 4), kTol);
  EXPECT_NEAR(p.y, -0.5 + 0.5 * std::cos(pi / 4), kTol);
  EXPECT_NEAR(p.heading, -pi / 4, kTol);
  EXPECT_DOUBLE_EQ(p.curvature, -2.0);
}

TEST(Seam, JunctionBelongsToTheNextSegmentAndIsTangent) {
  const Seam seam({0, 0, 0}, {line(1.0), arc(0.5, pi / 2), line(0.3)});
  const SeamPoint j = seam.at(1.0);
  EXPECT_DOUBLE_EQ(j.curvature, 2.0);
  EXPECT_NEAR(j.x, 1.0, kTol);
  EXPECT_NEAR(j.y, 0.0, kTol);
  const SeamPoint before = seam.at(1.0 - 1e-7), after = seam.at(1.0 + 1e-7);
  EXPECT_EQ(before.curvature, 0.0);
  EXPECT_NEAR(after.x - before.x, 2e-7, 1e-12);
  EXPECT_NEAR(after.heading - before.heading, 2e-7, 1e-9);
  // Arc → line junction: heading π/2 at (1.5, 0.5), then straight up.
  const double s2 = 1.0 + 0.5 * pi / 2;
  const SeamPoint k = seam.at(s2);
  EXPECT_EQ(k.curvature, 0.0);
  EXPECT_NEAR(k.x, 1.5, kTol);
  EXPECT_NEAR(k.y, 0.5, kTol);
  EXPECT_NEAR(k.heading, pi / 2, kTol);
  const SeamPoint up = seam.at(s2 + 0.2);
  EXPECT_NEAR(up.x, 1.5, kTol);
  EXPECT_NEAR(up.y, 0.7, kTol);
}

TEST(Seam, HeadingIsContinuousPastPi) {
  const Seam seam({0, 0, 0}, {arc(0.1, 1.5 * pi)});
  EXPECT_NEAR(seam.at(0.1 * 1.25 * pi).heading, 1.25 * pi, kTol);  // not wrapped to −0.75π
}

TEST(Seam, EndStopsTheReference) {
  const Seam seam({0, 0, 0}, {line(0.1), arc(0.2, -pi / 2)});
  const double L = 0.1 + 0.2 * pi / 2;
  EXPECT_NEAR(seam.length(), L, kTol);
  const double speed = 0.01;
  const Reference before = reference_at(seam, speed, (L - 1e-6) / speed);
  EXPECT_DOUBLE_EQ(before.v, speed);
  EXPECT_DOUBLE_EQ(before.omega, -speed / 0.2);
  for (double t : {L / speed, L / speed + 1.0, 1000.0}) {
    const Reference r = reference_at(seam, speed, t);
    EXPECT_EQ(r.v, 0.0);
    EXPECT_EQ(r.omega, 0.0);
    EXPECT_NEAR(r.x, 0.3, kTol);
    EXPECT_NEAR(r.y, -0.2, kTol);
    EXPECT_NEAR(r.heading, -pi / 2, kTol);
  }
}

TEST(Seam, ScenarioSeamStartsAtTorchPlusOffset) {
  const Scenario sc = test::repo_scenario("paper-straight");
  const Reference r0 = reference_at(seam_of(sc), sc.speed, 0.0);
  EXPECT_NEAR(r0.x, 0.280, kTol);
  EXPECT_NEAR(r0.y, 0.400, kTol);
  EXPECT_NEAR(r0.heading, 0.0, kTol);
  EXPECT_DOUBLE_EQ(r0.v, 0.0075);
  EXPECT_EQ(r0.omega, 0.0);
  const Reference r10 = reference_at(seam_of(sc), sc.speed, 10.0);
  EXPECT_NEAR(r10.x, 0.280 + 0.075, kTol);
  EXPECT_NEAR(r10.y, 0.400, kTol);
}

}  // namespace
}  // namespace wmm::sim
