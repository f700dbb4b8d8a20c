// wmm-scenario/2 sensor and actuator models: closed forms, quantisation, seeded noise, latency,
// dropouts, servo limits, slip, the firmware's PI on the host, and that the ideal defaults and
// version-1 files give the ideal plant's trace unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "sim_test_util.hpp"
#include "wmm/sim/backends.hpp"
#include "wmm/sim/models.hpp"
#include "wmm/sim/runner.hpp"

namespace wmm::sim {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;

TEST(Models, MotorStepResponseIsTheClosedForm) {
  const double tau = 0.02, max_speed = 100, h = 0.001;
  WheelMotor m(tau, max_speed);
  for (int i = 1; i <= 200; ++i) {
    (void)m.step(5000, h);
    const double t = i * h;
    const double w = 50 * (1 - std::exp(-t / tau));
    const double a = 50 * (t - tau * (1 - std::exp(-t / tau)));
    ASSERT_NEAR(m.speed(), w, 1e-9) << "t = " << t;
    ASSERT_NEAR(m.angle(), a, 1e-9) << "t = " << t;
  }
  // Saturation: the speed never exceeds max_speed · duty / full scale.
  for (int i = 0; i < 1000; ++i) (void)m.step(hal::kDutyFull, h);
  EXPECT_NEAR(m.speed(), max_speed, 1e-6);
  EXPECT_LE(m.speed(), max_speed);
}

TEST(Models, EncoderQuantisesToWholeCounts) {
  const Encoder e(1000);
  EXPECT_EQ(e.counts(0.0), 0);
  EXPECT_EQ(e.counts(2 * kPi), 1000);
  EXPECT_EQ(e.counts(2 * kPi / 1000 * 0.999), 0);
  EXPECT_EQ(e.counts(2 * kPi / 1000 * 1.001), 1);
  EXPECT_EQ(e.counts(-2 * kPi / 1000 * 0.5), -1);  // floor, as a counter that moved back past an edge
  EXPECT_NEAR(e.counts_per_rad(), 1000 / (2 * kPi), 1e-12);
}

TEST(Models, WheelDriveRunsTheFirmwarePi) {
  // The host drives the motor model with the firmware's own class, not a copy.
  static_assert(std::is_same_v<std::remove_cvref_t<decltype(std::declval<WheelDrive>().pi())>, fw::WheelSpeedPi>);
  Models::Wheels w;
  w.time_constant = 0.02;
  w.counts_per_rev = 1000;
  const fw::WheelPiConfig c = wheel_pi_config(w);
  EXPECT_EQ(c.kp, fw::WheelPiConfig{}.kp);
  EXPECT_EQ(c.ki, fw::WheelPiConfig{}.ki);
  EXPECT_EQ(c.duty_max, fw::WheelPiConfig{}.duty_max);
  EXPECT_FLOAT_EQ(c.counts_per_rad, static_cast<float>(1000 / (2 * kPi)));
  // Same PI, same motor, stepped by hand: the drive gives the same speeds.
  WheelDrive d(w);
  fw::WheelSpeedPi pi(c);
  WheelMotor m(0.02, 100);
  const Encoder e(1000);
  for (int i = 0; i < 500; ++i) {
    const double sp = i < 250 ? 12.0 : -3.0;
    const double mean = m.step(pi.update(static_cast<float>(sp), e.counts(m.angle())), 0.001);
    ASSERT_EQ(d.step(sp), mean) << i;
  }
  // It tracks a slow set-point on average (the encoder gives a count every few periods).
  WheelDrive slow(w);
  double angle0 = 0;
  for (int i = 0; i < 3000; ++i) {
    (void)slow.step(0.3);
    if (i == 999) angle0 = slow.motor().angle();
  }
  EXPECT_NEAR((slow.motor().angle() - angle0) / 2.0, 0.3, 0.01);
}

TEST(Models, ServoLagRateAndPositionLimits) {
  Models::Servos s;
  s.time_constant = 0.05;
  Servo lag(s, 0, 0.0);
  // A step of the set-point (a huge rate over one step, then zero) decays as exp(-t/τ).
  (void)lag.step(1.0 / 0.001, 0.001);
  for (int i = 1; i < 100; ++i) (void)lag.step(0.0, 0.001);
  EXPECT_NEAR(lag.position(), 1 - std::exp(-0.1 / 0.05), 1e-12);

  s.time_constant = 0;
  s.max_rate = 0.5;
  Servo rate(s, 1, 0.0);
  for (int i = 0; i < 1000; ++i) (void)rate.step(2.0, 0.001);
  EXPECT_NEAR(rate.position(), 0.5, 1e-12);  // 1 s at the 0.5 rad/s limit
  EXPECT_NEAR(rate.setpoint(), 2.0, 1e-9);

  s.max_rate = std::numeric_limits<double>::infinity();
  s.limits[2] = {-0.2, 0.3};
  Servo pos(s, 2, 0.0);
  for (int i = 0; i < 1000; ++i) (void)pos.step(1.0, 0.001);
  EXPECT_DOUBLE_EQ(pos.position(), 0.3);
  for (int i = 0; i < 1000; ++i) (void)pos.step(-1.0, 0.001);
  EXPECT_DOUBLE_EQ(pos.position(), -0.2);

  s.resolution = 0.01;
  const Servo q(s, 0, 0.0);
  EXPECT_DOUBLE_EQ(q.feedback(0.123), 0.12);
  EXPECT_DOUBLE_EQ(q.feedback(-0.126), -0.13);
}

std::vector<SeamError> readings(const Models::SeamSensor& c, int n, SeamError (*truth)(int)) {
  SeamSensor s(c);
  std::vector<SeamError> out;
  for (int k = 0; k < n; ++k) out.push_back(s.measure(truth(k)));
  return out;
}

SeamError zero(int) { return {}; }
SeamError ramp(int k) { return {1e-3 * k, -1e-3 * k, 1e-4 * k}; }

TEST(Models, SeamNoiseIsSeededAndReproducible) {
  Models::SeamSensor c;
  c.noise = 1e-5;
  const auto a = readings(c, 20000, zero), b = readings(c, 20000, zero);
  c.seed = 2;
  const auto other = readings(c, 20000, zero);
  double sum = 0, sq = 0;
  int same_as_other = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].e1, b[i].e1);
    ASSERT_EQ(a[i].e2, b[i].e2);
    same_as_other += a[i].e1 == other[i].e1;
    sum += a[i].e1;
    sq += a[i].e1 * a[i].e1;
    EXPECT_EQ(a[i].e3, 0.0);  // heading noise off
  }
  EXPECT_EQ(same_as_other, 0);
  const double n = static_cast<double>(a.size());
  EXPECT_NEAR(sum / n, 0.0, 3 * 1e-5 / std::sqrt(n) * 2);
  EXPECT_NEAR(std::sqrt(sq / n), 1e-5, 0.03e-5);
}

TEST(Models, SeamResolutionQuantises) {
  Models::SeamSensor c;
  c.resolution = 1e-4;
  c.heading_resolution = 1e-3;
  SeamSensor s(c);
  const SeamError r = s.measure({0.01234, -0.00016, 0.0126});
  EXPECT_NEAR(r.e1, 0.0123, 1e-15);
  EXPECT_NEAR(r.e2, -0.0002, 1e-15);
  EXPECT_NEAR(r.e3, 0.013, 1e-15);
}

TEST(Models, SeamLatencyIsWholeTicks) {
  Models::SeamSensor c;
  c.latency_ticks = 3;
  const auto r = readings(c, 50, ramp);
  for (int k = 0; k < 50; ++k) {
    const SeamError want = ramp(std::max(0, k - 3));
    EXPECT_EQ(r[static_cast<std::size_t>(k)].e1, want.e1) << k;
    EXPECT_EQ(r[static_cast<std::size_t>(k)].e3, want.e3) << k;
  }
}

TEST(Models, SeamDropoutsHoldTheLastReading) {
  Models::SeamSensor c;
  c.dropout = 0.3;
  SeamSensor s(c);
  int held = 0;
  SeamError last{};
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const SeamError r = s.measure(ramp(k));
    if (k > 0 && r.e1 == last.e1) {
      ++held;
    } else {
      EXPECT_EQ(r.e1, ramp(k).e1);  // not dropped: the fresh reading
    }
    last = r;
  }
  EXPECT_EQ(static_cast<std::uint32_t>(held), s.dropped());
  EXPECT_NEAR(held / static_cast<double>(n), 0.3, 0.015);
  // Reproducible: the same seed drops the same ticks.
  SeamSensor again(c);
  for (int k = 0; k < n; ++k) (void)again.measure(ramp(k));
  EXPECT_EQ(again.dropped(), s.dropped());
}

TEST(Models, SlipScalesInsideItsWindow) {
  Models::Slip s;
  s.right = 0.9;
  s.start = 10;
  s.end = 20;
  EXPECT_EQ(slip_scale(s, true, 9.999), 1.0);
  EXPECT_EQ(slip_scale(s, true, 10.0), 0.9);
  EXPECT_EQ(slip_scale(s, false, 15.0), 1.0);
  EXPECT_EQ(slip_scale(s, true, 20.0), 1.0);
}

std::string trace_of(const Scenario& sc, const std::string& controller) {
  auto backend = make_backend(controller, sc);
  std::ostringstream text;
  RunOptions opt;
  opt.on_row = [&text](const TraceRow& r) {
    text << r.t;
    for (double e : r.e) text << ',' << e;
    text << ',' << r.r_hat << ',' << r.X_P << ',' << r.Y_P << ',' << r.Phi_P << ',' << r.theta[0] << ',' << r.omega_rw_cmd
         << '\n';
  };
  text.precision(17);
  (void)run(sc, *backend, opt);
  return text.str();
}

TEST(Models, IdealModelsAndVersionOneGiveTheIdealTrace) {
  const Scenario v1 = test::repo_scenario("paper-straight");
  json j = json::parse(test::read_text(test::scenario_path("paper-straight")));
  j["schema"] = "wmm-scenario/2";
  j["models"] = json::parse(
      R"({"wheels": {"encoder_counts_per_rev": 500}, "servos": {"time_constant_s": 0}, "seam_sensor": {"seed": 9}, "slip": {"window_s": [1, 2]}})");
  const Scenario v2 = parse_scenario(j.dump(), "v2.json");
  ASSERT_TRUE(v2.models.ideal());
  EXPECT_EQ(trace_of(v1, default_backend()), trace_of(v2, default_backend()));
}

TEST(Models, SlipMovesThePlatformLess) {
  Scenario sc = test::repo_scenario("paper-straight");
  sc.duration = 2;
  const std::string ideal = trace_of(sc, "double");
  sc.models.slip.right = sc.models.slip.left = 0.8;
  EXPECT_NE(trace_of(sc, "double"), ideal);
}

}  // namespace
}  // namespace wmm::sim

namespace wmm::sim {
namespace {

// Issue 6, done-when: realistic defaults (1,000 counts/rev encoders, 10 µm seam noise, 20 ms
// motor lag), the paper scenario with pe keeps |e1|, |e2| < 0.2 mm after 15 s.
TEST(Realistic, PaperScenarioWithPeStaysWithinPoint2MmAfter15s) {
  const Scenario sc = test::repo_scenario("paper-straight-realistic");
  ASSERT_EQ(sc.wheel_law, WheelLaw::pe);
  ASSERT_EQ(sc.models.wheels.counts_per_rev, 1000u);
  ASSERT_DOUBLE_EQ(sc.models.wheels.time_constant, 0.02);
  ASSERT_DOUBLE_EQ(sc.models.seam_sensor.noise, 1e-5);
  auto backend = make_backend(default_backend(), sc);
  double worst1 = 0, worst2 = 0;
  RunOptions opt;
  opt.on_row = [&](const TraceRow& r) {
    if (r.t < 15.0) return;
    worst1 = std::max(worst1, std::abs(r.e[0]));
    worst2 = std::max(worst2, std::abs(r.e[1]));
  };
  const Summary s = run(sc, *backend, opt);
  std::printf("[ realistic ] %s, after 15 s: max |e1| = %.4f mm, max |e2| = %.4f mm; r_hat error %+.3f %%\n",
              backend->name().c_str(), worst1 * 1e3, worst2 * 1e3, 100 * (s.r_hat - s.r_true) / s.r_true);
  EXPECT_LT(worst1, 0.2e-3);
  EXPECT_LT(worst2, 0.2e-3);
}

}  // namespace
}  // namespace wmm::sim
