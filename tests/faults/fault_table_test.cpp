// One test per row of docs/faults.md's fault table. Every run: the paper scenario (20 s, fault at
// 10 s unless stated) through the firmware's lockstep node; the checks are the row's outcome.
#include "fault_run.hpp"

namespace wmm::faults_test {
namespace {

using fw::Cause;
using fw::State;
using nlohmann::json;

constexpr std::size_t kFaultTick = 1000;  // t = 10 s
constexpr std::size_t kGrace = 5;         // SupervisorLimits::seam_grace_ticks

json with_faults(json sc, json faults) {
  sc["faults"] = std::move(faults);
  return sc;
}

TEST(FaultTable, NoFaultTracksThroughout) {
  const FaultRun r = run(paper());
  expect_tracking_throughout(r);
  expect_no_silent_saturation(r);
  EXPECT_EQ(r.summary.events.size(), 1u) << events(r);  // "state tracking" at tick 0
}

// Row 1: one lost seam reading is ridden through on the last good one.
TEST(FaultTable, SeamInvalidOneTickIsRiddenThrough) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "seam_invalid", "start_s": 10.0, "duration_s": 0.01}])")));
  expect_tracking_throughout(r);
  expect_no_silent_saturation(r);
  EXPECT_NE(r.ticks[kFaultTick].fw_flags & wire::kFwSensorInvalid, 0u);
  EXPECT_EQ(r.ticks[kFaultTick + 1].fw_flags & wire::kFwSensorInvalid, 0u);
  EXPECT_LT(max_abs_seam_error(r, kFaultTick, r.ticks.size()), 1e-3);
}

// Row 2: lost for 0.5 s: safe stop after the grace, and it stays stopped when the seam returns.
TEST(FaultTable, SeamInvalidHalfSecondStopsAfterGrace) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "seam_invalid", "start_s": 10.0, "duration_s": 0.5}])")));
  EXPECT_EQ(first_in(r, State::safe_stop), kFaultTick + kGrace);
  expect_stopped_from(r, kFaultTick + kGrace, State::safe_stop, Cause::sensor_invalid);
  expect_no_silent_saturation(r);
}

// Row 3: lost for good.
TEST(FaultTable, SeamInvalidForGoodStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "seam_invalid", "start_s": 10.0}])")));
  EXPECT_EQ(first_in(r, State::safe_stop), kFaultTick + kGrace);
  expect_stopped_from(r, kFaultTick + kGrace, State::safe_stop, Cause::sensor_invalid);
}

// Row 4: one encoder jump of 5000 counts is ignored by the inner loop: no stop, no kick.
TEST(FaultTable, EncoderGlitchIsIgnored) {
  const FaultRun clean = run(paper_with_wheels());
  const FaultRun r = run(with_faults(paper_with_wheels(),
                                json::parse(R"([{"kind": "encoder_glitch", "start_s": 10.0, "wheel": "right", "counts": 5000}])")));
  expect_tracking_throughout(r);
  double diff = 0;
  for (std::size_t k = 0; k < r.ticks.size(); ++k) diff = std::max(diff, std::abs(r.ticks[k].e1 - clean.ticks[k].e1));
  EXPECT_LT(diff, 1e-6) << "the glitch moved the torch by " << diff << " m";
}

// Row 5: three jumps in a row: the encoder is not trusted any more.
TEST(FaultTable, EncoderGlitchingRepeatedlyStops) {
  const FaultRun r = run(with_faults(paper_with_wheels(), json::parse(R"([
      {"kind": "encoder_glitch", "start_s": 10.000, "wheel": "left", "counts": 3000},
      {"kind": "encoder_glitch", "start_s": 10.0005, "wheel": "left", "counts": 3000},
      {"kind": "encoder_glitch", "start_s": 10.0015, "wheel": "left", "counts": 3000}])")));
  // The third glitch is in the inner steps of tick 1000's period; tick 1001 sees the fault.
  EXPECT_EQ(first_in(r, State::safe_stop), kFaultTick + 1);
  expect_stopped_from(r, kFaultTick + 1, State::safe_stop, Cause::sensor_invalid);
}

// Row 6: an encoder that stops counting while the wheel is told to turn.
TEST(FaultTable, EncoderStuckStops) {
  const FaultRun r = run(with_faults(paper_with_wheels(), json::parse(R"([{"kind": "encoder_stuck", "start_s": 10.0, "wheel": "right"}])")));
  const auto stop = first_in(r, State::safe_stop);
  ASSERT_TRUE(stop) << events(r);
  EXPECT_GT(*stop, kFaultTick);
  EXPECT_LE(*stop, kFaultTick + 130) << "stuck encoder found only after " << (*stop - kFaultTick) << " ticks";
  expect_stopped_from(r, *stop, State::safe_stop, Cause::sensor_invalid);
}

// Row 7: the wheels slip (ground speed 50 % of commanded) for 3 s: the arm absorbs it.
TEST(FaultTable, WheelSlipIsAbsorbedByTheArm) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "wheel_slip", "start_s": 5.0, "duration_s": 3.0, "scale": 0.5}])")));
  expect_tracking_throughout(r);
  expect_no_silent_saturation(r);
  // The law cannot see slip: the torch lags (5.6 mm at most), then returns to the paper law's
  // steady 0.50 mm lag within 7 s of the slip's end.
  EXPECT_LT(max_abs_seam_error(r, tick_of(5.0), r.ticks.size()), 6e-3);
  EXPECT_LT(max_abs_seam_error(r, tick_of(15.0), r.ticks.size()), 0.55e-3);
}

// Row 8: joint 2's servo stuck from t = 1 s (during the initial correction).
TEST(FaultTable, ServoStuckStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "servo_stuck", "start_s": 1.0, "joint": 2}])")));
  const auto stop = first_in(r, State::safe_stop);
  ASSERT_TRUE(stop) << events(r);
  EXPECT_LE(*stop, tick_of(1.0) + 250);
  expect_stopped_from(r, *stop, State::safe_stop, Cause::servo);
}

// Row 9: joint 2's servo limited to 0.1 °/s from the start: it cannot follow the correction.
TEST(FaultTable, ServoAtRateLimitStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "servo_rate_limit", "start_s": 0.0, "joint": 2, "max_rate_deg_s": 0.1}])")));
  const auto stop = first_in(r, State::safe_stop);
  ASSERT_TRUE(stop) << events(r);
  EXPECT_LE(*stop, 150u);
  expect_stopped_from(r, *stop, State::safe_stop, Cause::servo);
}

// Row 9b: joint 1 limited to 1 °/s: half what the law asks at first; it lags, but keeps up.
TEST(FaultTable, ServoAtMildRateLimitKeepsTracking) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "servo_rate_limit", "start_s": 0.0, "joint": 1, "max_rate_deg_s": 1.0}])")));
  expect_tracking_throughout(r);
  EXPECT_LT(max_abs_seam_error(r, 0, r.ticks.size()), 11e-3);    // 6.1 mm without the limit
  EXPECT_LT(max_abs_seam_error(r, tick_of(15.0), r.ticks.size()), 0.7e-3);
}

// Row 10: the platform cannot move (wheels spin in place): the seam runs out of the arm's reach.
TEST(FaultTable, SeamOutOfReachStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "wheel_slip", "start_s": 5.0, "scale": 0.0}])")));
  const auto stop = first_in(r, State::safe_stop);
  ASSERT_TRUE(stop) << events(r);
  expect_stopped_from(r, *stop, State::safe_stop, Cause::seam_range);
  // It stops when e1 leaves the sensor's ±30 mm (plus the grace), not later.
  EXPECT_LT(std::abs(r.ticks[*stop].e1), 0.031);
  EXPECT_GT(std::abs(r.ticks[*stop].e1), 0.029);
}

// Row 11: the arm starts near its singularity (θ2 = −15°, |sin θ2| = 0.26).
TEST(FaultTable, ArmNearSingularityStops) {
  json sc = paper();
  sc["initial"]["joints_deg"] = {135, -15, 45};
  const FaultRun r = run(sc);
  EXPECT_EQ(first_in(r, State::safe_stop), 2u);  // max_reach_ticks = 2: the third tick out of reach
  expect_stopped_from(r, 2, State::safe_stop, Cause::reach);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(r.ticks[k].state, State::tracking);
}

// Row 12: estimates outside their physical bounds (L̂ = 0.3 m > 0.26 m): stop on the first tick.
TEST(FaultTable, EstimatesOutOfBoundsStop) {
  json sc = paper();
  sc["estimates"]["link_lengths_m"] = {0.3, 0.195, 0.195};
  const FaultRun r = run(sc);
  EXPECT_EQ(first_in(r, State::safe_stop), 0u);
  expect_stopped_from(r, 0, State::safe_stop, Cause::estimate);
}

// Row 13: an estimate at its bound that the adaptation pushes out: L̂1(0) = 0.2599 m (bound
// 0.26 m) on an arm whose true L1 is 0.3 m.
TEST(FaultTable, EstimatesPushedOutStop) {
  json sc = paper();
  sc["plant"]["link_lengths_m"] = {0.3, 0.2, 0.2};
  sc["estimates"]["link_lengths_m"] = {0.2599, 0.195, 0.195};
  const FaultRun r = run(sc);
  const auto stop = first_in(r, State::safe_stop);
  ASSERT_TRUE(stop) << events(r);
  EXPECT_LE(*stop, 10u);
  expect_stopped_from(r, *stop, State::safe_stop, Cause::estimate);
  // Before the stop every estimate the core used was inside its bounds (envelope.hpp).
  for (std::size_t k = 0; k < *stop; ++k) {
    for (double L : r.ticks[k].L_hat) {
      ASSERT_GE(L, 0.15) << "tick " << k;
      ASSERT_LE(L, 0.26) << "tick " << k;
    }
    ASSERT_GE(1 / r.ticks[k].r_hat, 25.0);
    ASSERT_LE(1 / r.ticks[k].r_hat, 50.0);
  }
  expect_no_silent_saturation(r);
}

// Row 14: two long ticks are counted, not acted on; three in a row latch the overrun fault.
TEST(FaultTable, TwoLongTicksAreCounted) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "tick_overrun", "start_s": 10.0, "duration_s": 0.02, "tick_s": 0.008}])")));
  expect_tracking_throughout(r);
  EXPECT_NE(r.ticks[kFaultTick].fw_flags & wire::kFwOverrun, 0u);
  EXPECT_NE(r.ticks[kFaultTick + 1].fw_flags & wire::kFwOverrun, 0u);
  EXPECT_EQ(r.ticks[kFaultTick + 2].fw_flags & wire::kFwOverrun, 0u);
}

TEST(FaultTable, TickOverrunFaults) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "tick_overrun", "start_s": 10.0, "duration_s": 0.03, "tick_s": 0.008}])")));
  EXPECT_TRUE(has_event(r, kFaultTick + 2, "error overrun")) << events(r);
  EXPECT_EQ(first_in(r, State::fault), kFaultTick + 3);
  expect_stopped_from(r, kFaultTick + 3, State::fault, Cause::overrun);
}

// Row 15: a corrupted sensor frame: no tick runs on it, the link fault stops the next one.
TEST(FaultTable, CorruptedFrameFaults) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "frame_corrupt", "start_s": 10.0, "duration_s": 0.01}])")));
  EXPECT_FALSE(r.ticks[kFaultTick].answered);
  EXPECT_TRUE(has_event(r, kFaultTick, "error corrupted frames")) << events(r);
  EXPECT_EQ(first_in(r, State::fault), kFaultTick + 1);
  expect_stopped_from(r, kFaultTick + 1, State::fault, Cause::link);
  EXPECT_EQ(r.summary.unanswered, 1u);
}

// Row 16: a lost sensor frame: the gap is seen on the next one.
TEST(FaultTable, MissingFrameFaults) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "frame_drop", "start_s": 10.0, "duration_s": 0.01}])")));
  EXPECT_FALSE(r.ticks[kFaultTick].answered);
  EXPECT_TRUE(has_event(r, kFaultTick + 1, "error sequence gap")) << events(r);
  EXPECT_EQ(first_in(r, State::fault), kFaultTick + 1);
  expect_stopped_from(r, kFaultTick + 1, State::fault, Cause::link);
}

// Rows 17-19: a reference outside the envelope is a bad seam reading (grace, then safe stop).
TEST(FaultTable, NegativeReferenceSpeedStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "reference", "start_s": 10.0, "duration_s": 1.0, "v_R_mps": -0.0075}])")));
  EXPECT_EQ(first_in(r, State::safe_stop), kFaultTick + kGrace);
  expect_stopped_from(r, kFaultTick + kGrace, State::safe_stop, Cause::seam_range);
}

TEST(FaultTable, HugeReferenceSpeedStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "reference", "start_s": 10.0, "v_R_mps": 1.0}])")));
  EXPECT_EQ(first_in(r, State::safe_stop), kFaultTick + kGrace);
  expect_stopped_from(r, kFaultTick + kGrace, State::safe_stop, Cause::seam_range);
}

TEST(FaultTable, ReferenceSpeedGlitchIsRiddenThrough) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "reference", "start_s": 10.0, "duration_s": 0.03, "v_R_mps": 1.0}])")));
  expect_tracking_throughout(r);
  EXPECT_LT(max_abs_seam_error(r, kFaultTick, r.ticks.size()), 1e-3);
}

TEST(FaultTable, CurvatureJumpInsideEnvelopeIsTracked) {
  // ω_R jumps from 0 to 0.05 rad/s (an arc of 0.15 m at 7.5 mm/s) for 2 s, as at an arc's start.
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "reference", "start_s": 10.0, "duration_s": 2.0, "omega_R_rad_s": 0.05}])")));
  expect_tracking_throughout(r);
  expect_no_silent_saturation(r);
}

TEST(FaultTable, CurvatureJumpOutsideEnvelopeStops) {
  const FaultRun r = run(with_faults(paper(), json::parse(R"([{"kind": "reference", "start_s": 10.0, "omega_R_rad_s": 2.0}])")));
  EXPECT_EQ(first_in(r, State::safe_stop), kFaultTick + kGrace);
  expect_stopped_from(r, kFaultTick + kGrace, State::safe_stop, Cause::seam_range);
}

}  // namespace
}  // namespace wmm::faults_test
