#pragma once
// Seam sensor backend for the board: the seam tracker (laser line scanner) sends SensorFrames
// whose seam fields and reference are used; a reading older than max_age ticks is invalid.
#include <cstdint>

#include "wmm/hal/roles.hpp"
#include "wmm/wire/frame.hpp"

namespace wmm::hal {

template <SerialLink Serial>
class LinkSeamSensor {
 public:
  LinkSeamSensor(Serial& s, std::uint32_t max_age) : serial_(s), max_age_(max_age) {}

  // Called once per control tick: drains the link, keeps the newest good frame.
  SeamSample read() {
    std::uint8_t b = 0;
    while (serial_.read(b)) {
      if (decoder_.push(b) && wire::decode_payload(decoder_.frame(), frame_)) {
        if (seq_.accept(decoder_.frame().seq) != wire::SeqVerdict::duplicate) age_ = 0;
      }
    }
    if (age_ < UINT32_MAX) ++age_;
    const bool fresh = age_ <= max_age_ && (frame_.valid & wire::kValidSeam) != 0u;
    return {core::SeamError::from_raw(frame_.e1), core::SeamError::from_raw(frame_.e2),
            core::Angle::from_raw(frame_.e3), core::Speed::from_raw(frame_.v_R),
            core::Rate::from_raw(frame_.omega_R), fresh};
  }

  [[nodiscard]] const wire::DecodeErrors& errors() const { return decoder_.errors(); }
  [[nodiscard]] const wire::SequenceCheck& sequence() const { return seq_; }

 private:
  Serial& serial_;
  std::uint32_t max_age_;
  std::uint32_t age_ = UINT32_MAX;
  wire::FrameDecoder decoder_;
  wire::SequenceCheck seq_;
  wire::SensorFrame frame_{};
};
static_assert(SeamSensor<LinkSeamSensor<SerialLinkArchetype>>);

}  // namespace wmm::hal
