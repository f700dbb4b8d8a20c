// Firmware side of the host link: every lost, repeated or damaged frame is reported back.
#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "wmm/hal/link/host_link.hpp"
#include "wmm/hal/link/seam_link.hpp"

namespace w = wmm::wire;
namespace hal = wmm::hal;

namespace {

struct FakeSerial {
  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  void write(const std::uint8_t* p, std::size_t n) { tx.insert(tx.end(), p, p + n); }
  bool read(std::uint8_t& b) {
    if (rx.empty()) return false;
    b = rx.front();
    rx.pop_front();
    return true;
  }
};
static_assert(hal::SerialLink<FakeSerial>);

template <class M>
void queue(FakeSerial& s, const M& m, std::uint16_t seq) {
  std::vector<std::uint8_t> buf(w::kMaxEncoded);
  const std::size_t n = w::encode_frame(m, seq, buf.data(), buf.size());
  s.rx.insert(s.rx.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

std::vector<w::ErrorReport> reports_in(const std::vector<std::uint8_t>& tx) {
  w::FrameDecoder dec;
  std::vector<w::ErrorReport> out;
  for (auto b : tx) {
    w::ErrorReport e;
    if (dec.push(b) && w::decode_payload(dec.frame(), e)) out.push_back(e);
  }
  EXPECT_EQ(dec.errors().total(), 0u);
  return out;
}

w::SensorFrame sensor(std::uint32_t tick) {
  w::SensorFrame f;
  f.tick = tick;
  f.valid = w::kValidAll;
  return f;
}

}  // namespace

TEST(HostLink, ConfigThenSensorFramesInOrder) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  w::BoardConfig c;
  c.core.wheel_law = wmm::core::WheelLaw::pe;
  c.limits.arm_ticks = 12;
  c.limits.following_limit = wmm::core::Angle::from(0.04);
  queue(s, c, 0);
  queue(s, sensor(0), 1);
  queue(s, sensor(1), 2);
  EXPECT_EQ(link.poll(), hal::LinkEvent::config);
  EXPECT_EQ(link.config().core.wheel_law, wmm::core::WheelLaw::pe);
  EXPECT_EQ(link.config().limits, c.limits);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);
  EXPECT_EQ(link.sensor().tick, 0u);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);
  EXPECT_EQ(link.sensor().tick, 1u);
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  EXPECT_FALSE(link.fault());
  EXPECT_TRUE(s.tx.empty());
}

TEST(HostLink, DuplicateIsReportedAndNotRunTwice) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue(s, sensor(0), 0);
  queue(s, sensor(0), 0);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  EXPECT_TRUE(link.fault());
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::sequence_duplicate);
  EXPECT_EQ(r[0].got_seq, 0u);
}

TEST(HostLink, GapIsReportedWithExpectedAndReceivedSequence) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue(s, sensor(0), 0);
  queue(s, sensor(3), 3);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);
  EXPECT_TRUE(link.fault());
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::sequence_gap);
  EXPECT_EQ(r[0].expected_seq, 1u);
  EXPECT_EQ(r[0].got_seq, 3u);
  EXPECT_EQ(r[0].detail, 2u);  // frames lost
}

TEST(HostLink, CorruptedBytesAreReported) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue(s, sensor(0), 0);
  s.rx[5] ^= 0x10;
  queue(s, sensor(1), 1);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);  // the next good frame still arrives...
  EXPECT_EQ(link.sensor().tick, 1u);
  EXPECT_TRUE(link.fault());                       // ...but the link is faulted
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 2u);  // the damage, then the sequence gap it left
  EXPECT_EQ(r[0].code, w::ErrorCode::corrupted);
  EXPECT_EQ(r[0].detail, 1u);
  EXPECT_EQ(r[1].code, w::ErrorCode::sequence_gap);
}

TEST(HostLink, WrongDirectionMessageIsReported) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue(s, w::ActuatorFrame{}, 0);
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::unexpected_type);
  EXPECT_EQ(r[0].detail, static_cast<std::uint32_t>(w::MsgType::actuator));
}

namespace {
// A config frame whose byte at `index` of the payload is `value`, with a valid CRC; of wire
// version `version` and `size` payload bytes (a version-2 Config was the core's words alone).
void queue_spoilt_config(FakeSerial& s, std::size_t index, std::uint8_t value, std::uint8_t version = w::kWireVersion,
                         std::size_t size = w::kConfigSize) {
  std::vector<std::uint8_t> buf(w::kMaxEncoded);
  std::vector<std::uint8_t> raw{version, static_cast<std::uint8_t>(w::MsgType::config), 0, 0};
  std::vector<std::uint8_t> payload(w::kConfigSize);
  w::ByteWriter pw(payload.data(), payload.size());
  w::pack(pw, w::BoardConfig{});
  payload.resize(size);
  if (index < size) payload[index] = value;
  raw.insert(raw.end(), payload.begin(), payload.end());
  const std::uint16_t crc = w::crc16(raw.data(), raw.size());
  raw.push_back(static_cast<std::uint8_t>(crc));
  raw.push_back(static_cast<std::uint8_t>(crc >> 8));
  const std::size_t n = w::cobs_encode(raw.data(), raw.size(), buf.data(), buf.size());
  s.rx.insert(s.rx.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  s.rx.push_back(0);
}
}  // namespace

TEST(HostLink, BadConfigIsReportedNotAppliedWithTheFieldIndex) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue_spoilt_config(s, w::kCoreConfigSize - 2, 7);  // wheel law 7
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::bad_config);
  EXPECT_EQ(r[0].detail, static_cast<std::uint32_t>(wmm::core::ConfigError::kWheelLaw));
}

TEST(HostLink, BadConfigSwitchBitsReportTheSwitchesField) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue_spoilt_config(s, w::kCoreConfigSize - 1, 0x30);
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::bad_config);
  EXPECT_EQ(r[0].detail, static_cast<std::uint32_t>(wmm::core::ConfigError::kSwitches));
}

TEST(HostLink, BadLimitsFlagByteReportsTheLimitsField) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue_spoilt_config(s, w::kCoreConfigSize, 2);  // auto_start = 2
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::bad_limits);
  EXPECT_EQ(r[0].detail, static_cast<std::uint32_t>(w::LimitsError::kSwitches));
}

TEST(HostLink, ConfigOfTheOldWireVersionIsRefusedNamingBothVersions) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue_spoilt_config(s, 0, 0, /*version=*/2, /*size=*/w::kCoreConfigSize);  // a version-2 station's Config
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);  // one report saying why, not also "corrupted"
  EXPECT_EQ(r[0].code, w::ErrorCode::wire_version);
  EXPECT_EQ(r[0].detail >> 8u, 3u);     // the firmware's version
  EXPECT_EQ(r[0].detail & 0xFFu, 2u);   // the frame's
  // A later good frame is taken (the link is faulted for lockstep images, which stop).
  queue(s, sensor(0), 1);
  EXPECT_EQ(link.poll(), hal::LinkEvent::sensor);
  EXPECT_TRUE(link.fault());
}

TEST(SeamLink, ReadingExpiresAfterMaxAgeTicks) {
  FakeSerial s;
  hal::LinkSeamSensor<FakeSerial> seam(s, 2);
  EXPECT_FALSE(seam.read().valid);  // nothing received yet
  w::SensorFrame f = sensor(0);
  f.e1 = 1234;
  queue(s, f, 0);
  const hal::SeamSample a = seam.read();
  EXPECT_TRUE(a.valid);
  EXPECT_EQ(a.e1.raw(), 1234);
  EXPECT_TRUE(seam.read().valid);   // one tick old
  EXPECT_FALSE(seam.read().valid);  // two ticks without news: invalid
  f.valid = 0;                      // the tracker lost the seam
  queue(s, f, 1);
  EXPECT_FALSE(seam.read().valid);
}

TEST(HostLink, OperatorCommandFramesAreEvents) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue(s, w::OperatorCommand{w::OperatorCode::clear}, 0);
  EXPECT_EQ(link.poll(), hal::LinkEvent::command);
  EXPECT_EQ(link.command().code, w::OperatorCode::clear);
  queue(s, w::OperatorCommand{w::OperatorCode::stop}, 1);
  EXPECT_EQ(link.poll(), hal::LinkEvent::command);
  EXPECT_EQ(link.command().code, w::OperatorCode::stop);
  EXPECT_TRUE(s.tx.empty());
  EXPECT_FALSE(link.fault());
}

TEST(HostLink, UnknownOperatorCommandIsReported) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  queue(s, w::OperatorCommand{static_cast<w::OperatorCode>(9)}, 0);
  EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].code, w::ErrorCode::unexpected_type);
  EXPECT_EQ(r[0].detail, static_cast<std::uint32_t>(w::MsgType::command));
}

TEST(HostLink, CorruptedReportsCountTheErrorsSinceTheLastReport) {
  FakeSerial s;
  hal::HostLink<FakeSerial> link(s);
  for (std::uint16_t k = 0; k < 3; ++k) {
    queue(s, sensor(k), k);
    s.rx[5] ^= 0x10;  // each frame damaged: one decoder error each
    EXPECT_EQ(link.poll(), hal::LinkEvent::none);
  }
  EXPECT_EQ(link.errors().total(), 3u);
  const auto r = reports_in(s.tx);
  ASSERT_EQ(r.size(), 3u);
  for (const auto& e : r) {
    EXPECT_EQ(e.code, w::ErrorCode::corrupted);
    EXPECT_EQ(e.detail, 1u);  // not the running total 1, 2, 3
  }
}
