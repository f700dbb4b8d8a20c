// SIL against the double reference: every repo scenario under both adaptive wheel laws must
// agree within the brief's tolerances; the fixed backend also keeps V1 from rising; the
// input record holds exactly the words the core was fed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "closed_loop_checks.hpp"
#include "sim_test_util.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/double_controller.hpp"
#include "wmm/sim/fixed_backend.hpp"
#include "wmm/sim/input_record.hpp"
#include "wmm/sim/quantize.hpp"
#include "wmm/sim/runner.hpp"

namespace wmm::sim {
namespace {

namespace fs = std::filesystem;

using test::trace_of;

struct Deltas {
  double seam = 0, config = 0, heading = 0, links = 0, wheel = 0;  // max |Δ| over the run
};

Deltas compare(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b) {
  Deltas d;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const TraceRow &x = a[k], &y = b[k];
    d.seam = std::max({d.seam, std::abs(x.e[0] - y.e[0]), std::abs(x.e[1] - y.e[1])});
    d.config = std::max({d.config, std::abs(x.e[3] - y.e[3]), std::abs(x.e[4] - y.e[4])});
    d.heading = std::max({d.heading, std::abs(x.e[2] - y.e[2]), std::abs(x.e[5] - y.e[5])});
    for (std::size_t i = 0; i < 3; ++i) d.links = std::max(d.links, std::abs(x.L_hat[i] - y.L_hat[i]));
    d.wheel = std::max({d.wheel, std::abs(x.r_hat - y.r_hat), std::abs(x.b_hat - y.b_hat)});
  }
  return d;
}

TEST(FixedVsDouble, EveryScenarioAndWheelLawAgree) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(WMM_SCENARIO_DIR)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 6u);
  std::printf("%-20s %-5s %12s %12s %12s %12s %12s\n", "scenario", "law", "e1,e2 [um]", "e4,e5 [um]", "e3,e6 [rad]",
              "L_hat [m]", "r,b_hat [m]");
  for (const auto& f : files) {
    for (WheelLaw law : {WheelLaw::paper, WheelLaw::pe}) {
      Scenario sc = load_scenario(f.string());
      // Ideal plant only: with encoder quantisation a 1e-8 difference in a wheel set-point moves
      // an encoder edge by a tick, and the runs part by more than these bounds (both are right).
      if (!sc.models.ideal()) continue;
      sc.wheel_law = law;
      DoubleController reference(sc);
      FixedBackend fixed(sc);
      const auto a = trace_of(sc, reference), b = trace_of(sc, fixed);
      ASSERT_EQ(a.size(), b.size());
      const Deltas d = compare(a, b);
      std::printf("%-20s %-5s %12.4f %12.4f %12.2e %12.2e %12.2e\n", sc.name.c_str(), to_string(law), d.seam * 1e6,
                  d.config * 1e6, d.heading, d.links, d.wheel);
      EXPECT_LE(d.seam, 10e-6) << sc.name << " " << to_string(law);
      EXPECT_LE(d.config, 10e-6) << sc.name << " " << to_string(law);
      EXPECT_LE(d.heading, 1e-4) << sc.name << " " << to_string(law);
      EXPECT_LE(d.links, 1e-5) << sc.name << " " << to_string(law);
      EXPECT_LE(d.wheel, 1e-5) << sc.name << " " << to_string(law);
    }
  }
}

// As the double test in test_double_controller.cpp, plus the core's word rounding: an output
// LSB (1.5e-8 rad/s on θ̇_d) moves the torch ~1e-10 m per tick, against |E_E| ≲ 1e-4 once
// the rounding can matter, so a rise of ~1e-14 is the most rounding can explain.
constexpr double kFixedV1RiseBound = 1e-14;

// Issue 3's closed-loop figures, asserted on the fixed-point core itself (not only through
// its agreement with the double reference).
TEST(FixedClosedLoop, PaperLawSettlesAtTheSection4aLag) {
  const Scenario sc = test::repo_scenario("paper-straight");
  FixedBackend fixed(sc);
  test::expect_section4a_lag(sc, trace_of(sc, fixed), "fixed");
}

TEST(FixedClosedLoop, PeLawMeetsTheIssueFigures) {
  const Scenario sc = test::repo_scenario("paper-straight-pe");
  ASSERT_EQ(sc.wheel_law, WheelLaw::pe);
  FixedBackend fixed(sc);
  test::expect_pe_figures(sc, trace_of(sc, fixed), "fixed");
}

TEST(FixedVsDouble, LyapunovV1NeverRisesWithExactEstimates) {
  Scenario sc = test::repo_scenario("paper-straight");
  sc.estimates.links = sc.plant.links;
  sc.estimates.wheel_radius = sc.plant.wheel_radius;
  sc.estimates.half_wheelbase = sc.plant.half_wheelbase;
  sc.wheel_law = WheelLaw::frozen;
  sc.duration = 30.0;
  FixedBackend fixed(sc);
  const auto rows = trace_of(sc, fixed);
  const auto v1 = [&sc](const TraceRow& r) {
    double v = 0.5 * (r.e[0] * r.e[0] + r.e[1] * r.e[1] + r.e[2] * r.e[2]);
    for (std::size_t i = 0; i < 3; ++i) v += 0.5 * sc.gamma[i] * std::pow(r.L_hat[i] - sc.plant.links[i], 2);
    return v;
  };
  double rise = -1e300;
  for (std::size_t k = 1; k < rows.size(); ++k) rise = std::max(rise, v1(rows[k]) - v1(rows[k - 1]));
  std::printf("fixed: largest one-tick rise of V1 = %.3e (bound %.0e)\n", rise, kFixedV1RiseBound);
  EXPECT_LE(rise, kFixedV1RiseBound);
}

TEST(FixedVsDouble, RawWordsAreReported) {
  const Scenario sc = test::repo_scenario("paper-straight");
  FixedBackend fixed(sc);
  const TickOutput out = fixed.step({0, sc.joints0, 0.0035, 0.0061, 0.26, 0.0075, 0.0});
  ASSERT_TRUE(out.raw.has_value());
  EXPECT_EQ(out.raw->theta_dot[0], to_fixed<core::Rate>(out.theta_dot[0], "θ̇1").raw());
  EXPECT_EQ(out.raw->a1, to_fixed<core::InvLength>(1.0 / 0.027, "â1").raw());
  EXPECT_NEAR(out.r_hat, 0.027, 1e-9);
}

TEST(InputRecord, CliRecordHoldsTheQuantisedInputsOfEveryTick) {
  const fs::path dir = test::scratch("record");
  std::string output;
  const fs::path rec = dir / "inputs.bin";
  const int status = test::run_wmm_sim("run " + test::scenario_path("slow-tick") + " --out " + (dir / "out").string() +
                                           " --controller fixed --quiet --record-inputs " + rec.string(),
                                       output, dir);
  ASSERT_EQ(status, 0) << output;
  const InputRecord record = read_input_record(rec.string());
  const auto& inputs = record.inputs;
  ASSERT_EQ(inputs.size(), 1201u);
  // Re-run in-process and compare every word with quantize_inputs of the same tick.
  const Scenario sc = test::repo_scenario("slow-tick");
  FixedBackend fixed(sc);
  RunOptions opt;
  std::size_t k = 0, mismatches = 0;
  opt.on_tick = [&](const TickInput& in, const TickOutput&) {
    const core::Inputs q = quantize_inputs(in);
    const core::Inputs& r = inputs.at(k++);
    mismatches += q.theta != r.theta || q.e1 != r.e1 || q.e2 != r.e2 || q.e3 != r.e3 || q.v_R != r.v_R ||
                  q.omega_R != r.omega_R;
  };
  (void)run(sc, fixed, opt);
  EXPECT_EQ(k, inputs.size());
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(inputs[0].v_R, to_fixed<core::Speed>(0.0075, "v_R"));
  // The Config words are the scenario's, so a replay computes what SIL computed.
  EXPECT_EQ(record.config.period, to_fixed<core::Period>(0.05, "T"));
  EXPECT_EQ(record.config.k5, core_config(sc).k5);
  EXPECT_EQ(record.config.initial.a1, core_config(sc).initial.a1);
  EXPECT_EQ(record.config.wheel_law, core::WheelLaw::paper);
}

}  // namespace
}  // namespace wmm::sim

namespace wmm::sim {
namespace {

// The pe update is skipped on the first tick and where the reference changes (control-law.md §4b step 1):
// on the corner that is k = 0 and the two junctions; the summary counts them per flag.
TEST(FixedVsDouble, PeSkipsAreFlaggedAtStartAndJunctions) {
  Scenario sc = test::repo_scenario("corner");
  sc.wheel_law = WheelLaw::pe;
  FixedBackend fixed(sc);
  std::vector<double> skipped_at;
  RunOptions opt;
  opt.on_row = [&](const TraceRow& r) {
    if (r.flags & core::kFlagPeSkipped) skipped_at.push_back(r.t);
  };
  const Summary s = run(sc, fixed, opt);
  ASSERT_EQ(skipped_at.size(), 3u);
  EXPECT_EQ(skipped_at[0], 0.0);
  EXPECT_NEAR(skipped_at[1], 0.15 / 0.0075, 0.01);                           // line → arc
  EXPECT_NEAR(skipped_at[2], (0.15 + 0.05 * std::numbers::pi / 2) / 0.0075, 0.01);  // arc → line
  EXPECT_EQ(s.flag_ticks[6], 3u);
  EXPECT_EQ(flag_name(6), "pe_skipped");
  EXPECT_EQ(s.flagged_ticks, 3u);
}

}  // namespace
}  // namespace wmm::sim

#ifdef WMM_CORE_REPLAY_EXE
namespace wmm::sim {
namespace {

// The core's replay program, fed the record of a closed-loop SIL run, must print exactly the
// raw output words SIL saw, tick for tick (what the ARM identity test then extends to QEMU).
TEST(InputRecord, CoreReplayReproducesSilWordForWord) {
  for (const char* name : {"paper-straight", "paper-straight-pe"}) {
    const fs::path dir = test::scratch(std::string("replay_") + name);
    const fs::path rec = dir / "inputs.bin";
    std::string output;
    ASSERT_EQ(test::run_wmm_sim("run " + test::scenario_path(name) + " --out " + (dir / "out").string() +
                                    " --quiet --record-inputs " + rec.string(),
                                output, dir),
              0)
        << output;
    const std::string replay_out = (dir / "replay.txt").string();
    ASSERT_EQ(std::system((std::string(WMM_CORE_REPLAY_EXE) + " " + rec.string() + " > " + replay_out).c_str()), 0);

    const Scenario sc = test::repo_scenario(name);
    FixedBackend fixed(sc);
    std::ifstream replay(replay_out);
    std::size_t ticks = 0, mismatches = 0;
    RunOptions opt;
    opt.on_tick = [&](const TickInput&, const TickOutput& out) {
      const RawOutputs& r = *out.raw;
      std::ostringstream want;
      want << ticks;
      for (std::int32_t w : {r.theta_dot[0], r.theta_dot[1], r.theta_dot[2], r.v_P, r.omega_P, r.omega_rw,
                             r.omega_lw, r.e4, r.e5, r.e6, r.links[0], r.links[1], r.links[2], r.a1, r.a2}) {
        want << ' ' << w;
      }
      want << ' ' << r.flags << ' ' << r.saturations;
      std::string line;
      std::getline(replay, line);
      if (line != want.str() && mismatches++ == 0) ADD_FAILURE() << name << " tick " << ticks << ":\n" << line << "\n" << want.str();
      ++ticks;
    };
    (void)run(sc, fixed, opt);
    std::string end;
    std::getline(replay, end);
    EXPECT_EQ(end.rfind("end ticks " + std::to_string(ticks), 0), 0u) << end;
    EXPECT_EQ(mismatches, 0u) << name;
    std::printf("%s: core_replay matches SIL on all %zu ticks\n", name, ticks);
  }
}

}  // namespace
}  // namespace wmm::sim
#endif
