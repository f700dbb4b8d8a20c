// The host never skips a bad frame from the firmware: corrupted, duplicated and lost frames
// each stop the run with a message naming what happened (FirmwareFrames, used by Session).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "wmm/pil/session.hpp"

namespace wmm::pil {
namespace {

std::vector<std::uint8_t> frame_bytes(std::uint32_t tick, std::uint16_t seq) {
  wire::ActuatorFrame a;
  a.tick = tick;
  a.state = 3;
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  const std::size_t n = wire::encode_frame(a, seq, buf.data(), buf.size());
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

// Feeds the bytes; returns the ticks of the frames accepted, or the error text.
std::string feed(FirmwareFrames& in, const std::vector<std::uint8_t>& bytes, std::vector<std::uint32_t>& ticks) {
  try {
    for (std::uint8_t b : bytes) {
      if (!in.push(b, "the test frame")) continue;
      wire::ActuatorFrame a;
      if (!wire::decode_payload(in.frame(), a)) return "not an actuator frame";
      ticks.push_back(a.tick);
    }
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::vector<std::uint8_t> cat(std::initializer_list<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> all;
  for (const auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

TEST(FirmwareFrames, InOrderFramesPass) {
  FirmwareFrames in;
  std::vector<std::uint32_t> ticks;
  EXPECT_EQ(feed(in, cat({frame_bytes(0, 0), frame_bytes(1, 1), frame_bytes(2, 2)}), ticks), "");
  EXPECT_EQ(ticks, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(FirmwareFrames, LostFrameIsReportedWithTheMissingSequence) {
  FirmwareFrames in;
  std::vector<std::uint32_t> ticks;
  const std::string err = feed(in, cat({frame_bytes(0, 0), frame_bytes(2, 2)}), ticks);
  EXPECT_NE(err.find("lost frames from the firmware: expected seq 1, got 2"), std::string::npos) << err;
  EXPECT_EQ(ticks, (std::vector<std::uint32_t>{0}));
}

TEST(FirmwareFrames, DuplicateIsReported) {
  FirmwareFrames in;
  std::vector<std::uint32_t> ticks;
  const std::string err = feed(in, cat({frame_bytes(0, 0), frame_bytes(1, 1), frame_bytes(1, 1)}), ticks);
  EXPECT_NE(err.find("duplicate frame from the firmware (seq 1)"), std::string::npos) << err;
  EXPECT_EQ(ticks, (std::vector<std::uint32_t>{0, 1}));
}

TEST(FirmwareFrames, EveryBitFlipOfAFrameIsReportedOrHarmless) {
  const std::vector<std::uint8_t> good = frame_bytes(7, 0);
  int reported = 0;
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> bad = good;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ (1u << bit));
      FirmwareFrames in;
      std::vector<std::uint32_t> ticks;
      // The flipped frame, then a good one: a flip must never yield a wrong accepted frame.
      const std::string err = feed(in, cat({bad, frame_bytes(8, 1)}), ticks);
      if (!err.empty()) {
        ++reported;
        EXPECT_TRUE(err.find("corrupted frame") != std::string::npos || err.find("lost frames") != std::string::npos)
            << "byte " << i << " bit " << bit << ": " << err;
      }
      for (std::uint32_t t : ticks) EXPECT_TRUE(t == 7 || t == 8) << "byte " << i << " bit " << bit;
    }
  }
  std::printf("%d of %zu single-bit flips reported\n", reported, good.size() * 8);
  // A flip that makes or removes a 0x00 delimiter splits or merges frames: truncation or CRC.
  EXPECT_EQ(reported, static_cast<int>(good.size() * 8));
}

TEST(InjectedFault, ParsesKindAndTick) {
  EXPECT_EQ(parse_injected_fault("drop@12").kind, InjectedFault::Kind::drop);
  EXPECT_EQ(parse_injected_fault("drop@12").tick, 12u);
  EXPECT_EQ(parse_injected_fault("duplicate@0").kind, InjectedFault::Kind::duplicate);
  EXPECT_EQ(parse_injected_fault("corrupt@5999").tick, 5999u);
}

TEST(InjectedFault, RejectsMalformedText) {
  for (const char* bad : {"", "drop", "drop@", "drop@x", "lose@3", "drop@-1", "drop@1234567890123"}) {
    try {
      (void)parse_injected_fault(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("KIND@TICK"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace wmm::pil
