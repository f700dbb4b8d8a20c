// Flight-recorder logs on the host: the reader facing damaged logs (exact byte offsets, never a
// crash), gaps with their exact missing ranges, the replay's bit-for-bit verdict and what-if.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "wmm/core/controller.hpp"
#include "wmm/core/paper_config.hpp"
#include "wmm/replay/diff.hpp"
#include "wmm/replay/log_io.hpp"
#include "wmm/replay/replay.hpp"
#include "wmm/sim/quantize.hpp"
#include "wmm/sim/runner.hpp"

namespace w = wmm::wire;
namespace core = wmm::core;
namespace rp = wmm::replay;

namespace {


// A log as a controller run writes it: n ticks of smooth inputs near home.
struct LoggedRun {
  w::LogHeader header;
  std::vector<w::LogRecord> records;
};

LoggedRun make_run(std::size_t n, const core::Config& c = core::paper_config()) {
  LoggedRun run;
  run.header.config = c;
  run.header.source = w::LogSource::host_sim;
  core::Controller ctl(c);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    core::Inputs in;
    in.theta = {core::Angle::from_raw(static_cast<std::int32_t>((2.356 + 0.01 * std::sin(t)) * (1 << 28))),
                core::Angle::from(-1.5708), core::Angle::from(0.7854)};
    in.e1 = core::SeamError::from_raw(static_cast<std::int32_t>(0.005 * std::exp(-t) * 8589934592.0));
    in.e2 = core::SeamError::from_raw(static_cast<std::int32_t>(0.005 * std::cos(t) * 8589934592.0));
    in.e3 = core::Angle::from_raw(static_cast<std::int32_t>(0.2 * std::exp(-t) * (1 << 28)));
    in.v_R = core::Speed::from(0.0075);
    in.omega_R = core::Rate::zero();
    const core::Outputs o = ctl.step(in);
    run.records.push_back(w::make_log_record(static_cast<std::uint32_t>(k), in, {0, 0}, w::kValidAll, o, true, 3, 0));
  }
  return run;
}

rp::LogContents parse(const std::vector<std::uint8_t>& b) { return rp::parse_log(b.data(), b.size()); }

}  // namespace

TEST(Replay, CleanLogMatchesBitForBit) {
  const LoggedRun run = make_run(300);
  const auto c = parse(rp::encode_log(run.header, run.records));
  ASSERT_TRUE(c.issues.empty());
  ASSERT_EQ(c.records.size(), 300u);
  const rp::ReplayResult r = rp::run_replay(c, {});
  EXPECT_EQ(r.ticks.size(), 300u);
  EXPECT_FALSE(r.first_mismatch);
  EXPECT_FALSE(r.stopped_at_gap);
}

TEST(Replay, ATamperedOutputIsTheFirstDivergingTick) {
  LoggedRun run = make_run(100);
  run.records[37].theta_dot[1] += 1;  // one LSB
  run.records[60].a1 += 1;
  const auto c = parse(rp::encode_log(run.header, run.records));
  const rp::ReplayResult r = rp::run_replay(c, {});
  ASSERT_TRUE(r.first_mismatch);
  EXPECT_EQ(c.records[r.ticks[*r.first_mismatch].record].tick, 37u);
  EXPECT_EQ(rp::field_list(r.ticks[*r.first_mismatch].mismatch_mask), "theta2_dot");
  EXPECT_EQ(r.mismatched_ticks, 2u);
  EXPECT_EQ(r.field_mismatches[13], 1u);  // a1_hat
}

TEST(Replay, ChangedGainGivesADifferentTrace) {
  const LoggedRun run = make_run(200);
  const auto c = parse(rp::encode_log(run.header, run.records));
  rp::ReplayOptions o;
  o.modify = [](core::Config& cfg) { rp::apply_setting(cfg, "k1=1.5"); };
  const rp::ReplayResult r = rp::run_replay(c, o);
  ASSERT_TRUE(r.first_mismatch);
  EXPECT_GT(r.mismatched_ticks, 150u);
  core::Config cfg = core::paper_config();
  EXPECT_THROW(rp::apply_setting(cfg, "k9=1"), std::invalid_argument);
  EXPECT_THROW(rp::apply_setting(cfg, "k1=abc"), std::invalid_argument);
  rp::apply_setting(cfg, "r=0.025");
  EXPECT_NEAR(wmm::sim::to_double(cfg.initial.a1), 40.0, 1e-6);
  EXPECT_NEAR(wmm::sim::to_double(cfg.initial.a2), 0.11 / 0.025, 1e-6);
}

TEST(Replay, GapIsReportedWithTheExactMissingRangeAndStopsTheReplay) {
  const LoggedRun run = make_run(50);
  auto bytes = rp::encode_log(run.header, {});
  // Records 0..19 with seq 1..20, then records 30..49 with seq 31..50: seq 21..30, ticks 20..29 lost.
  std::vector<w::LogRecord> a(run.records.begin(), run.records.begin() + 20);
  std::vector<w::LogRecord> b(run.records.begin() + 30, run.records.end());
  auto first = rp::encode_log(run.header, a);
  auto second = rp::encode_log(run.header, b, 30);
  // Drop the second copy's header frame (seq 30): the stream goes on at seq 31.
  const auto header_end = std::find(second.begin(), second.end(), std::uint8_t{0}) + 1;
  first.insert(first.end(), header_end, second.end());
  const auto c = parse(first);
  ASSERT_EQ(c.gaps.size(), 1u);
  EXPECT_EQ(c.gaps[0].first_seq, 21u);
  EXPECT_EQ(c.gaps[0].last_seq, 30u);
  EXPECT_EQ(c.gaps[0].frames, 10u);
  ASSERT_TRUE(c.gaps[0].ticks_known);
  EXPECT_EQ(c.gaps[0].first_tick, 20u);
  EXPECT_EQ(c.gaps[0].last_tick, 29u);
  EXPECT_EQ(rp::describe(c.gaps[0]).rfind("missing seq 21..30 (10 frames lost), ticks 20..29", 0), 0u);

  const rp::ReplayResult stop = rp::run_replay(c, {});
  EXPECT_TRUE(stop.stopped_at_gap);
  EXPECT_EQ(stop.ticks.size(), 20u);
  EXPECT_FALSE(stop.first_mismatch);
  rp::ReplayOptions go;
  go.continue_across_gaps = true;
  const rp::ReplayResult on = rp::run_replay(c, go);
  EXPECT_FALSE(on.stopped_at_gap);
  EXPECT_EQ(on.gaps_crossed, 1u);
  EXPECT_EQ(on.ticks.size(), 40u);
  EXPECT_TRUE(on.first_mismatch);  // the missed updates show after the gap
}

TEST(Replay, TicksWithoutRecordsButNoLostFrameAreSaidToBeSo) {
  const LoggedRun run = make_run(50);
  // Records of ticks 0..19 and 30..49 in one stream: every sequence number present, ticks 20..29 not.
  std::vector<w::LogRecord> kept(run.records.begin(), run.records.begin() + 20);
  kept.insert(kept.end(), run.records.begin() + 30, run.records.end());
  const auto c = parse(rp::encode_log(run.header, kept));
  ASSERT_EQ(c.gaps.size(), 1u);
  EXPECT_EQ(c.gaps[0].frames, 0u);
  EXPECT_EQ(rp::describe(c.gaps[0]).rfind("no record for ticks 20..29 (no frame lost: the firmware did not run them)", 0), 0u)
      << rp::describe(c.gaps[0]);
}

TEST(Replay, CorruptedFrameBecomesAGapAndNamesItsOffset) {
  const LoggedRun run = make_run(10);
  auto bytes = rp::encode_log(run.header, run.records);
  const auto c0 = parse(bytes);
  const std::size_t off = c0.record_offsets[4];
  bytes[off + 20] ^= 0x04;
  const auto c = parse(bytes);
  EXPECT_EQ(c.crc_errors + c.frame_errors >= 1, true);
  ASSERT_FALSE(c.issues.empty());
  EXPECT_EQ(c.issues[0].offset, off);
  EXPECT_NE(c.issues[0].message.find("byte offset " + std::to_string(off)), std::string::npos);
  ASSERT_EQ(c.gaps.size(), 1u);
  EXPECT_EQ(c.gaps[0].first_tick, 4u);
  EXPECT_EQ(c.gaps[0].last_tick, 4u);
}

TEST(Replay, TruncatedAtEveryByteOffsetNeverCrashes) {
  const LoggedRun run = make_run(4);
  const auto bytes = rp::encode_log(run.header, run.records);
  const auto full = parse(bytes);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const auto c = rp::parse_log(bytes.data(), cut);
    std::size_t complete = 0;
    for (std::size_t k = 0; k < full.record_offsets.size(); ++k) {
      if (k + 1 < full.record_offsets.size() ? full.record_offsets[k + 1] <= cut : bytes.size() <= cut) ++complete;
    }
    EXPECT_EQ(c.records.size(), complete) << "cut " << cut;
    if (cut > 0 && bytes[cut - 1] != 0) {
      ASSERT_FALSE(c.issues.empty()) << "cut " << cut;
      EXPECT_EQ(c.issues.back().kind, rp::LogIssue::Kind::unterminated);
      EXPECT_NE(c.issues.back().message.find("byte offset"), std::string::npos);
    }
  }
}

TEST(Replay, RandomBytesAndBitFlipsNeverCrash) {
  const LoggedRun run = make_run(3);
  const auto bytes = rp::encode_log(run.header, run.records);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto b = bytes;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1u << bit));
      const auto c = parse(b);
      EXPECT_LE(c.records.size(), 3u);
      if (!c.refused && !c.segments.empty()) (void)rp::run_replay(c, {});
    }
  }
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    std::vector<std::uint8_t> junk(rng() % 4000);
    for (auto& x : junk) x = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    (void)parse(junk);
  }
}

TEST(Replay, HeaderOfAnotherFormatVersionIsRefused) {
  LoggedRun run = make_run(5);
  run.header.format_version = 2;
  const auto c = parse(rp::encode_log(run.header, run.records));
  EXPECT_TRUE(c.refused);
  EXPECT_NE(c.refusal.find("log format version 2"), std::string::npos) << c.refusal;
  EXPECT_NE(c.refusal.find("reads log format version 1"), std::string::npos) << c.refusal;
  EXPECT_TRUE(c.records.empty());
}

// wmm-replay diff: the Config keys that differ, under their robot-file names.
TEST(ReplayDiff, OneChangedGainIsTheOnlyDifferingKey) {
  core::Config a = core::paper_config(), b = a;
  b.k14[0] = core::Gain::from(2.0);
  std::vector<std::string> differing;
  for (const auto& k : rp::config_keys(a, b)) {
    if (k.differs) differing.push_back(k.key + " " + k.name + " " + k.text_a + " " + k.text_b + " " + k.unit);
  }
  ASSERT_EQ(differing.size(), 1u);
  EXPECT_EQ(differing[0], "gains.k[0] k1 " + rp::config_keys(a, a)[1].text_a + " 2 1/s");
  for (const auto& k : rp::config_keys(a, a)) EXPECT_FALSE(k.differs) << k.key;
}

TEST(ReplayDiff, WheelLawAndInitialRadiusAreNamedAsTheRobotFileDoes) {
  core::Config a = core::paper_config(), b = a;
  b.wheel_law = core::WheelLaw::frozen;
  b.initial.a1 = core::InvLength::from(1.0 / 0.03);  // r̂(0) 30 mm with b̂(0) kept, as a robot file says it
  b.initial.a2 = core::Ratio::from(0.11 / 0.03);
  b.gamma_p[1] = core::GammaP::from(20.0);
  std::vector<std::string> names;
  for (const auto& k : rp::config_keys(a, b)) {
    if (!k.differs) continue;
    names.push_back(k.name);
    if (k.name == "wheel_law") {
      EXPECT_EQ(k.text_b, "frozen");
    }
    if (k.name == "r_hat0") {
      EXPECT_EQ(k.key, "estimates.wheel_radius_m");
      EXPECT_NEAR(k.b, 0.03, 1e-6);
      EXPECT_EQ(k.unit, "m");
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"gamma_p2", "wheel_law", "r_hat0"}));
  b.initial.a2 = core::Ratio::from(0.12 / 0.03);  // b̂(0) 120 mm too
  std::size_t b_differs = 0;
  for (const auto& k : rp::config_keys(a, b)) b_differs += k.differs && k.name == "b_hat0" ? 1u : 0u;
  EXPECT_EQ(b_differs, 1u);
}

TEST(ReplayDiff, CloseValuesArePrintedWithEnoughDigitsToTellThemApart) {
  core::Config a = core::paper_config(), b = a;
  b.k14[1] = core::Gain::from_raw(a.k14[1].raw() + 1);  // one LSB, 6e-8
  for (const auto& k : rp::config_keys(a, b)) {
    if (k.name == "k2") {
      EXPECT_NE(k.text_a, k.text_b);
    }
  }
}

TEST(ReplayDiff, FiguresCountEveryRecordInItsStateAndFindSettlingAsTheRunnerDoes) {
  LoggedRun run = make_run(400);
  for (std::size_t k = 0; k < run.records.size(); ++k) {
    auto& r = run.records[k];
    r.state = k < 50 ? 1 : (k < 300 ? 3 : 4);
    // Seam errors decaying as e^(-k/50) from 1 mm, 1 mm, 10 mrad: inside 0.1 mm, 1 mrad from k = 116.
    const double d = std::exp(-static_cast<double>(k) / 50.0);
    r.e1 = static_cast<std::int32_t>(std::lround(1e-3 * d * 8589934592.0));
    r.e2 = static_cast<std::int32_t>(std::lround(-1e-3 * d * 8589934592.0));
    r.e3 = static_cast<std::int32_t>(std::lround(1e-2 * d * 268435456.0));
  }
  const auto c = parse(rp::encode_log(run.header, run.records));
  const rp::LogFigures f = rp::log_figures(c);
  EXPECT_EQ(f.ticks, 400u);
  std::size_t sum = 0;
  for (auto n : f.state_ticks) sum += n;
  EXPECT_EQ(sum, f.ticks);
  EXPECT_EQ(f.state_ticks[1], 50u);
  EXPECT_EQ(f.state_ticks[3], 250u);
  EXPECT_EQ(f.state_ticks[4], 100u);
  ASSERT_EQ(f.events.size(), 3u);
  EXPECT_EQ(f.events[1].tick, 50u);
  EXPECT_EQ(f.events[2].to, 4u);
  EXPECT_DOUBLE_EQ(f.duration, 3.99);  // 399 ticks of T = 0.01 (the Config's word read back as 0.01)
  // The runner's clock on the same errors.
  wmm::sim::SettlingClock clock;
  for (const auto& r : c.records) {
    clock.add(r.tick, 0.01, std::ldexp(double(r.e1), -33), std::ldexp(double(r.e2), -33), std::ldexp(double(r.e3), -28));
  }
  EXPECT_EQ(f.settling_time, clock.time());
  EXPECT_EQ(f.settling_time, 1.16);
  EXPECT_NEAR(f.max_abs[1], 1e-3, 1e-9);
  EXPECT_NEAR(f.final[1], -1e-3 * std::exp(-399.0 / 50), 1e-9);
  EXPECT_NEAR(f.steady[0], 1e-3 * std::exp(-360.0 / 50), 1e-9);  // max over the last 40 of 400 records
}

TEST(ReplayDiff, SettlingClockIsTheSummarysDefinition) {
  wmm::sim::SettlingClock c;
  c.add(0, 0.01, 1e-3, 0, 0);
  EXPECT_FALSE(c.time());
  c.add(1, 0.01, 5e-5, -5e-5, 5e-4);
  EXPECT_EQ(c.time(), 0.01);
  c.add(2, 0.01, 0, 2e-4, 0);  // out again: not settled
  EXPECT_FALSE(c.time());
  c.add(382, 0.01, 0, 0, 0);
  EXPECT_EQ(c.time(), 3.82);  // k/(1/T), as the summary writes it
}
