// Wire format: known CRC/COBS vectors, round trips, and a decoder facing damaged input.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "wmm/wire/frame.hpp"

namespace w = wmm::wire;
namespace core = wmm::core;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes cobs(const Bytes& in) {
  Bytes out(w::cobs_max_encoded(in.size()));
  const std::size_t n = w::cobs_encode(in.data(), in.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

template <class M>
Bytes frame_of(const M& m, std::uint16_t seq, std::uint8_t version = w::kWireVersion) {
  Bytes out(w::kMaxEncoded);
  const std::size_t n = w::encode_frame(m, seq, out.data(), out.size(), version);
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

// Feeds bytes; returns the number of valid frames seen (the last one stays in dec.frame()).
int feed(w::FrameDecoder& dec, const Bytes& bytes) {
  int frames = 0;
  for (auto b : bytes) frames += dec.push(b) ? 1 : 0;
  return frames;
}

w::SensorFrame sample_sensor() {
  w::SensorFrame s;
  s.tick = 0xDEADBEEFu;
  s.theta = {INT32_MIN, -1, INT32_MAX};
  s.wheel_counts = {123456, -654321};
  s.e1 = 0x00FF00FF;
  s.e2 = -7;
  s.e3 = 0;
  s.valid = w::kValidSeam | w::kValidEncoders;
  s.v_R = 2013265;  // 7.5 mm/s in Speed
  s.omega_R = -3;
  return s;
}

w::ActuatorFrame sample_actuator() {
  w::ActuatorFrame a;
  a.tick = 42;
  a.theta_dot = {1, -2, 3};
  a.omega_rw = 0x7F000000;
  a.omega_lw = -0x7F000000;
  a.v_P = 5;
  a.omega_P = -5;
  a.state = 3;
  a.core_flags = core::kFlagSaturated | core::kFlagPeSkipped;
  a.saturations = 17;
  a.fw_flags = w::kFwTorchOn;
  a.links = {104689827, 104689828, -1};
  a.a1 = 0x12345678;
  a.a2 = -0x12345678;
  a.e4 = 0;
  a.e5 = 1;
  a.e6 = -1;
  return a;
}

core::Config sample_config() {
  core::Config c;
  c.period = core::Period::from(0.02);
  c.k14 = {core::Gain::from(1.4), core::Gain::from(1.5), core::Gain::from(1.7), core::Gain::from(1.6)};
  c.k5 = core::CurvatureGain::from(65.0);
  c.k6 = core::AngleGain::from(1.25);
  c.gamma = {core::Gamma::from(0.265), core::Gamma::from(0.1875), core::Gamma::from(0.1635)};
  c.gamma_p = {core::GammaP::from(4640.0), core::GammaP::from(12.4)};
  c.wheel_law = core::WheelLaw::pe;
  c.robustness.singularity_guard = true;
  c.robustness.limit_wheel_rates = true;
  c.robustness.joint_rate_max = core::Rate::from(-1.5);
  c.initial.links = {core::Length::from(0.195), core::Length::from(0.196), core::Length::from(0.197)};
  c.initial.a1 = core::InvLength::from(1.0 / 0.027);
  c.initial.a2 = core::Ratio::from(0.11 / 0.027);
  return c;
}

bool same_config(const core::Config& a, const core::Config& b) {
  return w::config_words(a) == w::config_words(b) && a.wheel_law == b.wheel_law && a.period == b.period &&
         a.robustness.singularity_guard == b.robustness.singularity_guard &&
         a.initial.links == b.initial.links && a.gamma_p == b.gamma_p;
}

}  // namespace

TEST(Crc16, CcittFalseCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(w::crc16(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1u);
  EXPECT_EQ(w::crc16(nullptr, 0), 0xFFFFu);
}

TEST(Cobs, KnownVectors) {
  // The examples of the COBS paper / Wikipedia article.
  EXPECT_EQ(cobs({0x00}), (Bytes{0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x11, 0x00}), (Bytes{0x01, 0x02, 0x11, 0x01}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(cobs({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
  Bytes run254, want254{0xFF};
  for (int i = 1; i <= 254; ++i) run254.push_back(static_cast<std::uint8_t>(i));
  want254.insert(want254.end(), run254.begin(), run254.end());
  EXPECT_EQ(cobs(run254), want254);
  Bytes run255 = run254;
  run255.push_back(0xFF);
  Bytes want255 = want254;
  want255.push_back(0x02);
  want255.push_back(0xFF);
  EXPECT_EQ(cobs(run255), want255);
}

TEST(Cobs, RoundTripRandomLengths) {
  std::mt19937 rng(7);
  for (int len = 0; len < 700; ++len) {
    Bytes in(static_cast<std::size_t>(len));
    for (auto& b : in) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    const Bytes enc = cobs(in);
    for (auto b : enc) ASSERT_NE(b, 0u);
    Bytes out(in.size() + 1);
    std::size_t n = 0;
    ASSERT_TRUE(w::cobs_decode(enc.data(), enc.size(), out.data(), out.size(), n)) << len;
    out.resize(n);
    EXPECT_EQ(out, in) << len;
  }
}

TEST(Cobs, EncodeRefusesSmallBuffer) {
  Bytes in(10, 1), out(10);
  EXPECT_EQ(w::cobs_encode(in.data(), in.size(), out.data(), out.size()), 0u);
}

TEST(Wire, PayloadSizesMatchPacking) {
  Bytes buf(256);
  w::ByteWriter a(buf.data(), buf.size());
  w::pack(a, w::Hello{});
  EXPECT_EQ(a.size(), w::kHelloSize);
  w::ByteWriter b(buf.data(), buf.size());
  w::pack(b, w::BoardConfig{});
  EXPECT_EQ(b.size(), w::kConfigSize);
  w::ByteWriter b2(buf.data(), buf.size());
  w::pack(b2, core::Config{});
  EXPECT_EQ(b2.size(), w::kCoreConfigSize);
  w::ByteWriter c(buf.data(), buf.size());
  w::pack(c, w::SensorFrame{});
  EXPECT_EQ(c.size(), w::kSensorSize);
  w::ByteWriter d(buf.data(), buf.size());
  w::pack(d, w::ActuatorFrame{});
  EXPECT_EQ(d.size(), w::kActuatorSize);
  w::ByteWriter e(buf.data(), buf.size());
  w::pack(e, w::ErrorReport{});
  EXPECT_EQ(e.size(), w::kErrorSize);
  w::ByteWriter f(buf.data(), buf.size());
  w::pack(f, w::Status{});
  EXPECT_EQ(f.size(), w::kStatusSize);
}

TEST(Wire, SensorFrameIsLittleEndianOnTheWire) {
  w::SensorFrame s;
  s.tick = 0x04030201u;
  Bytes buf(w::kSensorSize);
  w::ByteWriter wr(buf.data(), buf.size());
  w::pack(wr, s);
  EXPECT_EQ(buf[0], 0x01);
  EXPECT_EQ(buf[3], 0x04);
}

TEST(Wire, RoundTripEveryType) {
  w::FrameDecoder dec;
  w::Hello h;
  const char id[] = "wmm-qemu 0.1.0";
  for (std::size_t i = 0; i < sizeof id; ++i) h.build_id[i] = id[i];
  h.configured = 1;
  h.state = 2;
  ASSERT_EQ(feed(dec, frame_of(h, 0)), 1);
  EXPECT_EQ(dec.frame().type, w::MsgType::hello);
  EXPECT_EQ(dec.frame().seq, 0u);
  w::Hello h2;
  ASSERT_TRUE(w::decode_payload(dec.frame(), h2));
  EXPECT_EQ(h2, h);

  w::BoardConfig bc{sample_config(), w::lockstep_limits()};
  bc.limits.max_following_ticks = 17;
  bc.limits.encoder_stuck_min_speed = core::WheelRate::from(0.125);
  ASSERT_EQ(feed(dec, frame_of(bc, 1)), 1);
  w::BoardConfig bc2;
  ASSERT_TRUE(w::decode_payload(dec.frame(), bc2));
  EXPECT_EQ(bc2.limits, bc.limits);
  EXPECT_TRUE(bc2.limits.auto_start);
  EXPECT_EQ(bc2.limits.max_following_ticks, 17);
  const core::Config& c = bc.core;
  const core::Config& c2 = bc2.core;
  EXPECT_TRUE(same_config(c, c2));
  EXPECT_EQ(c2.wheel_law, core::WheelLaw::pe);
  EXPECT_TRUE(c2.robustness.limit_wheel_rates);
  EXPECT_FALSE(c2.robustness.project_links);
  EXPECT_EQ(c2.robustness.joint_rate_max, core::Rate::from(-1.5));
  EXPECT_EQ(c2.gamma_p[0], core::GammaP::from(4640.0));

  const w::SensorFrame s = sample_sensor();
  ASSERT_EQ(feed(dec, frame_of(s, 0xFFFF)), 1);
  EXPECT_EQ(dec.frame().seq, 0xFFFFu);
  w::SensorFrame s2;
  ASSERT_TRUE(w::decode_payload(dec.frame(), s2));
  EXPECT_EQ(s2, s);
  w::Hello wrong;
  EXPECT_FALSE(w::decode_payload(dec.frame(), wrong));

  const w::ActuatorFrame a = sample_actuator();
  ASSERT_EQ(feed(dec, frame_of(a, 300)), 1);
  w::ActuatorFrame a2;
  ASSERT_TRUE(w::decode_payload(dec.frame(), a2));
  EXPECT_EQ(a2, a);

  w::ErrorReport e{w::ErrorCode::sequence_gap, 10, 13, 3};
  ASSERT_EQ(feed(dec, frame_of(e, 7)), 1);
  w::ErrorReport e2;
  ASSERT_TRUE(w::decode_payload(dec.frame(), e2));
  EXPECT_EQ(e2, e);

  const w::Status st{1000, 2048, 123456, 2, 0, 168000000, 17, 3};
  ASSERT_EQ(feed(dec, frame_of(st, 8)), 1);
  w::Status st2;
  ASSERT_TRUE(w::decode_payload(dec.frame(), st2));
  EXPECT_EQ(st2, st);
  EXPECT_EQ(dec.errors().total(), 0u);
}

TEST(Wire, ConfigWithUnknownWheelLawIsRefused) {
  Bytes buf(w::kConfigSize);
  w::ByteWriter wr(buf.data(), buf.size());
  w::pack(wr, w::BoardConfig{sample_config(), {}});
  w::BoardConfig c;
  w::ByteReader r0(buf.data(), buf.size());
  EXPECT_TRUE(w::unpack(r0, c));
  buf[w::kCoreConfigSize - 2] = 3;  // wheel law byte
  w::ByteReader r(buf.data(), buf.size());
  EXPECT_FALSE(w::unpack(r, c));
  buf[w::kCoreConfigSize - 2] = 0;
  buf[w::kCoreConfigSize - 1] = 0x10;  // unknown switch bit
  w::ByteReader r2(buf.data(), buf.size());
  EXPECT_FALSE(w::unpack(r2, c));
  buf[w::kCoreConfigSize - 1] = 0;
  buf[w::kCoreConfigSize] = 2;  // auto_start neither 0 nor 1
  w::ByteReader r3(buf.data(), buf.size());
  EXPECT_FALSE(w::unpack(r3, c));
}

TEST(Wire, TruncationAtEveryOffsetIsRejectedAndResyncs) {
  const Bytes good = frame_of(sample_actuator(), 5);
  const Bytes next = frame_of(sample_sensor(), 6);
  for (std::size_t k = 0; k + 1 < good.size(); ++k) {
    w::FrameDecoder dec;
    Bytes cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(k));
    cut.push_back(0x00);
    EXPECT_EQ(feed(dec, cut), 0) << "cut at " << k;
    EXPECT_EQ(dec.errors().total(), k == 0 ? 0u : 1u) << "cut at " << k;
    ASSERT_EQ(feed(dec, next), 1) << "no resync after cut at " << k;
    EXPECT_EQ(dec.frame().seq, 6u);
  }
}

TEST(Wire, EverySingleBitFlipIsRejected) {
  const Bytes good = frame_of(sample_sensor(), 9);
  const Bytes next = frame_of(sample_actuator(), 10);
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = good;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ (1u << bit));
      w::FrameDecoder dec;
      EXPECT_EQ(feed(dec, bad), 0) << "byte " << i << " bit " << bit;
      EXPECT_GE(dec.errors().total(), 1u) << "byte " << i << " bit " << bit;
      ASSERT_EQ(feed(dec, next), 1) << "no resync, byte " << i << " bit " << bit;
      EXPECT_EQ(dec.frame().type, w::MsgType::actuator);
    }
  }
}

TEST(Wire, EachErrorKindIsCounted) {
  w::FrameDecoder dec;
  EXPECT_EQ(feed(dec, frame_of(sample_sensor(), 1, /*version=*/static_cast<std::uint8_t>(w::kWireVersion + 1))), 0);
  EXPECT_EQ(dec.errors().version, 1u);
  EXPECT_EQ(dec.errors().last_version, w::kWireVersion + 1);
  // A log reader takes the older log versions; a link does not.
  w::FrameDecoder log_dec{w::kOldestLogVersion};
  EXPECT_EQ(feed(log_dec, frame_of(sample_sensor(), 1, w::kOldestLogVersion)), 1);
  EXPECT_EQ(feed(log_dec, frame_of(sample_sensor(), 2, static_cast<std::uint8_t>(w::kOldestLogVersion - 1))), 0);
  EXPECT_EQ(feed(dec, frame_of(sample_sensor(), 2, w::kOldestLogVersion)), 0);
  EXPECT_EQ(dec.errors().version, 2u);
  EXPECT_EQ(dec.errors().last_version, w::kOldestLogVersion);

  // A valid CRC over an unknown type, and over a known type with the wrong payload size.
  auto raw_frame = [](std::uint8_t type, std::size_t payload) {
    Bytes raw{w::kWireVersion, type, 0, 0};
    raw.resize(4 + payload, 0x55);
    const std::uint16_t crc = w::crc16(raw.data(), raw.size());
    raw.push_back(static_cast<std::uint8_t>(crc));
    raw.push_back(static_cast<std::uint8_t>(crc >> 8));
    Bytes out = cobs(raw);
    out.push_back(0);
    return out;
  };
  EXPECT_EQ(feed(dec, raw_frame(99, 4)), 0);
  EXPECT_EQ(dec.errors().unknown_type, 1u);
  EXPECT_EQ(feed(dec, raw_frame(static_cast<std::uint8_t>(w::MsgType::hello), w::kHelloSize + 1)), 0);
  EXPECT_EQ(dec.errors().length, 1u);
  EXPECT_EQ(feed(dec, raw_frame(static_cast<std::uint8_t>(w::MsgType::hello), w::kHelloSize)), 1);

  Bytes crc_bad{w::kWireVersion, static_cast<std::uint8_t>(w::MsgType::hello), 0, 0};
  crc_bad.resize(4 + w::kHelloSize, 0x55);
  const std::uint16_t crc = static_cast<std::uint16_t>(w::crc16(crc_bad.data(), crc_bad.size()) ^ 0x0100u);
  crc_bad.push_back(static_cast<std::uint8_t>(crc));
  crc_bad.push_back(static_cast<std::uint8_t>(crc >> 8));
  Bytes crc_bad_wire = cobs(crc_bad);
  crc_bad_wire.push_back(0);
  EXPECT_EQ(feed(dec, crc_bad_wire), 0);
  EXPECT_EQ(dec.errors().crc, 1u);

  EXPECT_EQ(feed(dec, {0x02, 0x11, 0x00}), 0);  // decodes to 1 byte
  EXPECT_EQ(dec.errors().truncated, 1u);
  EXPECT_EQ(feed(dec, {0x05, 0x11, 0x00}), 0);  // block runs past the end
  EXPECT_EQ(dec.errors().cobs, 1u);

  Bytes flood(2000, 0x42);
  flood.push_back(0);
  EXPECT_EQ(feed(dec, flood), 0);
  EXPECT_EQ(dec.errors().overflow, 1u);
  EXPECT_EQ(feed(dec, frame_of(sample_actuator(), 2)), 1);
}

TEST(Wire, RandomBytesNeverYieldFramesAndDecoderRecovers) {
  std::mt19937 rng(12345);
  w::FrameDecoder dec;
  int frames = 0;
  for (int i = 0; i < 200000; ++i) {
    // Mostly non-zero bytes with occasional delimiters, as line noise would give.
    const auto r = rng();
    frames += dec.push(static_cast<std::uint8_t>(r % 40 == 0 ? 0 : (r >> 8))) ? 1 : 0;
  }
  EXPECT_EQ(frames, 0);
  EXPECT_GT(dec.errors().total(), 1000u);
  dec.push(0);
  EXPECT_EQ(feed(dec, frame_of(sample_sensor(), 3)), 1);
}

TEST(Sequence, InOrderDuplicateGapAndWrap) {
  w::SequenceCheck s;
  EXPECT_EQ(s.accept(0), w::SeqVerdict::in_order);
  EXPECT_EQ(s.accept(1), w::SeqVerdict::in_order);
  EXPECT_EQ(s.accept(1), w::SeqVerdict::duplicate);
  EXPECT_EQ(s.accept(5), w::SeqVerdict::gap);
  EXPECT_EQ(s.lost(), 3u);
  EXPECT_EQ(s.last_expected(), 2u);
  EXPECT_EQ(s.accept(6), w::SeqVerdict::in_order);
  EXPECT_EQ(s.duplicates(), 1u);
  EXPECT_EQ(s.gaps(), 1u);

  w::SequenceCheck wrap;
  EXPECT_EQ(wrap.accept(0xFFFE), w::SeqVerdict::gap);  // a stream starting mid-way is a gap
  EXPECT_EQ(wrap.accept(0xFFFF), w::SeqVerdict::in_order);
  EXPECT_EQ(wrap.accept(0x0000), w::SeqVerdict::in_order);
  EXPECT_EQ(wrap.accept(0x0000), w::SeqVerdict::duplicate);
  EXPECT_EQ(wrap.accept(0x0003), w::SeqVerdict::gap);
  EXPECT_EQ(wrap.lost(), 0xFFFEu + 2u);
}

TEST(Sequence, FirstFrameIsNeverADuplicate) {
  w::SequenceCheck s;
  EXPECT_EQ(s.accept(0xFFFF), w::SeqVerdict::gap);
}
