// Flight-recorder log messages in the wire format: round trip of every message type, and the
// frame decoder facing a malformed corpus built from a log record frame.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "wmm/wire/frame.hpp"
#include "wmm/wire/log.hpp"

namespace w = wmm::wire;
namespace core = wmm::core;
using Bytes = std::vector<std::uint8_t>;

namespace {

template <class M>
Bytes frame_of(const M& m, std::uint16_t seq) {
  Bytes out(w::kMaxEncoded);
  const std::size_t n = w::encode_frame(m, seq, out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

int feed(w::FrameDecoder& dec, const Bytes& bytes) {
  int frames = 0;
  for (auto b : bytes) frames += dec.push(b) ? 1 : 0;
  return frames;
}

template <class M>
M round_trip(const M& m, std::uint16_t seq) {
  w::FrameDecoder dec;
  EXPECT_EQ(feed(dec, frame_of(m, seq)), 1);
  EXPECT_EQ(dec.frame().seq, seq);
  EXPECT_EQ(dec.frame().type, w::type_of<M>());
  M back{};
  EXPECT_TRUE(w::decode_payload(dec.frame(), back));
  EXPECT_EQ(dec.errors().total(), 0u);
  return back;
}

core::Config sample_config() {
  core::Config c;
  c.period = core::Period::from(0.01);
  c.k14 = {core::Gain::from(1.4), core::Gain::from(1.5), core::Gain::from(1.7), core::Gain::from(1.6)};
  c.k5 = core::CurvatureGain::from(65.0);
  c.k6 = core::AngleGain::from(1.25);
  c.gamma = {core::Gamma::from(0.265), core::Gamma::from(0.1875), core::Gamma::from(0.1635)};
  c.gamma_p = {core::GammaP::from(4640.0), core::GammaP::from(12.4)};
  c.wheel_law = core::WheelLaw::pe;
  c.robustness.singularity_guard = true;
  c.initial.links = {core::Length::from(0.195), core::Length::from(0.196), core::Length::from(0.197)};
  c.initial.a1 = core::InvLength::from(37.0);
  c.initial.a2 = core::Ratio::from(4.07);
  return c;
}

w::LogRecord sample_record(std::uint32_t tick) {
  w::LogRecord r;
  r.tick = tick;
  r.theta = {-1, 0x7FFFFFFF, static_cast<std::int32_t>(0x80000000u)};
  r.wheel_counts = {123456, -654321};
  r.e1 = 1000 + static_cast<std::int32_t>(tick);
  r.e2 = -2000;
  r.e3 = 0x00FF00FF;
  r.valid = w::kValidAll;
  r.v_R = 7;
  r.omega_R = -7;
  r.theta_dot = {11, 12, 13};
  r.omega_rw = 14;
  r.omega_lw = 15;
  r.v_P = 16;
  r.omega_P = 17;
  r.e4 = 18;
  r.e5 = 19;
  r.e6 = 20;
  r.core_flags = core::kFlagPeSkipped;
  r.saturations = 3;
  r.links = {21, 22, 23};
  r.a1 = 24;
  r.a2 = 25;
  r.state = 3;
  r.fw_flags = w::kFwTorchOn | w::kFwOverrun;
  r.log_flags = w::kLogCoreStepped;
  return r;
}

w::LogHeader sample_header() {
  w::LogHeader h;
  const char id[] = "wmm_board 0.1.0 abcdef0";
  for (std::size_t i = 0; i + 1 < sizeof id; ++i) h.build_id[i] = id[i];
  h.source = w::LogSource::board;
  h.config = sample_config();
  return h;
}

}  // namespace

TEST(LogWire, SizesAndBudget) {
  Bytes p(w::kMaxPayload);
  w::ByteWriter bw(p.data(), p.size());
  pack(bw, sample_record(1));
  EXPECT_EQ(bw.size(), w::kLogRecordSize);
  w::ByteWriter hw(p.data(), p.size());
  pack(hw, sample_header());
  EXPECT_EQ(hw.size(), w::kLogHeaderSize);
  // Worst case on the wire per tick (docs/telemetry.md): header, CRC, COBS, delimiter.
  EXPECT_LE(w::cobs_max_encoded(4 + w::kLogRecordSize + 2) + 1, 127u);
}

TEST(LogWire, RoundTripOfEveryMessageType) {
  w::Hello hello;
  hello.build_id[0] = 'x';
  hello.configured = 1;
  hello.state = 3;
  EXPECT_EQ(round_trip(hello, 1), hello);

  const w::BoardConfig c{sample_config(), w::BoardLimits{}};
  const w::BoardConfig cb = round_trip(c, 2);
  EXPECT_EQ(cb.limits, c.limits);
  w::LogHeader ha, hb;
  ha.config = c.core;
  hb.config = cb.core;
  EXPECT_EQ(ha, hb);

  w::SensorFrame s;
  s.tick = 9;
  s.theta = {1, -2, 3};
  s.wheel_counts = {4, -5};
  s.e1 = 6;
  s.valid = w::kValidSeam;
  s.omega_R = -8;
  EXPECT_EQ(round_trip(s, 3), s);

  w::ActuatorFrame a;
  a.tick = 10;
  a.theta_dot = {1, 2, 3};
  a.state = 4;
  a.fw_flags = 0xFFFFFFFFu;
  a.e6 = -1;
  EXPECT_EQ(round_trip(a, 4), a);

  const w::ErrorReport e{w::ErrorCode::sequence_gap, 5, 9, 0xDEADBEEFu};
  EXPECT_EQ(round_trip(e, 5), e);
  const w::Status st{1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_EQ(round_trip(st, 6), st);
  const w::OperatorCommand cmd{w::OperatorCode::clear};
  EXPECT_EQ(round_trip(cmd, 7), cmd);

  const w::LogHeader h = sample_header();
  EXPECT_EQ(round_trip(h, 0xFFFF), h);
  const w::LogRecord r = sample_record(0xFFFFFFF0u);
  EXPECT_EQ(round_trip(r, 0), r);
}

TEST(LogWire, HeaderOfAnotherFormatVersionDoesNotUnpack) {
  w::LogHeader h = sample_header();
  h.format_version = w::kLogFormatVersion + 1;
  w::FrameDecoder dec;
  ASSERT_EQ(feed(dec, frame_of(h, 0)), 1);  // the frame is valid; its content is not ours
  w::LogHeader back;
  EXPECT_FALSE(w::decode_payload(dec.frame(), back));
}

TEST(LogWire, MakeRecordAndInputsOf) {
  core::Inputs in;
  in.theta = {core::Angle::from(2.3), core::Angle::from(-1.5), core::Angle::from(0.7)};
  in.e1 = core::SeamError::from(0.004);
  in.e2 = core::SeamError::from(-0.003);
  in.e3 = core::Angle::from(0.2);
  in.v_R = core::Speed::from(0.0075);
  in.omega_R = core::Rate::from(0.05);
  core::Outputs o;
  o.theta_dot[1] = core::Rate::from(0.3);
  o.used.a1 = core::InvLength::from(37.0);
  o.flags = 5;
  const w::LogRecord r = w::make_log_record(42, in, {1, 2}, w::kValidAll, o, true, 3, w::kFwTorchOn);
  EXPECT_EQ(r.tick, 42u);
  EXPECT_EQ(r.theta_dot[1], o.theta_dot[1].raw());
  EXPECT_EQ(r.a1, o.used.a1.raw());
  EXPECT_EQ(r.log_flags, w::kLogCoreStepped);
  const core::Inputs back = w::inputs_of(r);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(back.theta[i].raw(), in.theta[i].raw());
  EXPECT_EQ(back.e1.raw(), in.e1.raw());
  EXPECT_EQ(back.e2.raw(), in.e2.raw());
  EXPECT_EQ(back.e3.raw(), in.e3.raw());
  EXPECT_EQ(back.v_R.raw(), in.v_R.raw());
  EXPECT_EQ(back.omega_R.raw(), in.omega_R.raw());
}

// Malformed corpus: every prefix of a valid frame, every single-bit flip, random bytes and
// oversized runs. The decoder never yields a frame that was not sent, counts an error for each
// dropped frame and decodes the next good frame.
TEST(LogWire, TruncatedAtEveryByteOffset) {
  const Bytes good = frame_of(sample_record(5), 5);
  for (std::size_t cut = 1; cut + 1 < good.size(); ++cut) {
    w::FrameDecoder dec;
    Bytes b(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(cut));
    b.push_back(0);
    EXPECT_EQ(feed(dec, b), 0) << "cut " << cut;
    EXPECT_EQ(dec.errors().total(), 1u) << "cut " << cut;
    EXPECT_EQ(feed(dec, good), 1) << "cut " << cut;
  }
}

TEST(LogWire, EverySingleBitFlipIsRejected) {
  const Bytes good = frame_of(sample_record(6), 6);
  int flips = 0;
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {  // not the delimiter
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = good;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1u << bit));
      w::FrameDecoder dec;
      const int frames = feed(dec, b);
      // A flip to 0x00 splits the frame in two; neither half is valid.
      EXPECT_EQ(frames, 0) << "byte " << i << " bit " << bit;
      EXPECT_GE(dec.errors().total(), 1u);
      EXPECT_EQ(feed(dec, good), 1);
      w::LogRecord r;
      EXPECT_TRUE(w::decode_payload(dec.frame(), r));
      EXPECT_EQ(r, sample_record(6));
      ++flips;
    }
  }
  EXPECT_EQ(flips, static_cast<int>(8 * (good.size() - 1)));
}

TEST(LogWire, RandomBytesAndOversizedRuns) {
  std::mt19937 rng(5);
  const Bytes good = frame_of(sample_header(), 1);
  for (int round = 0; round < 200; ++round) {
    Bytes junk(static_cast<std::size_t>(rng() % 600));
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    w::FrameDecoder dec;
    feed(dec, junk);
    std::uint8_t z = 0;
    dec.push(z);
    EXPECT_EQ(feed(dec, good), 1) << "round " << round;
  }
  // A run longer than any frame: one overflow, then resync at the next delimiter.
  w::FrameDecoder dec;
  Bytes big(w::kMaxEncoded * 3, 0x41);
  EXPECT_EQ(feed(dec, big), 0);
  dec.push(0);
  EXPECT_EQ(dec.errors().overflow, 1u);
  EXPECT_EQ(feed(dec, good), 1);
}
