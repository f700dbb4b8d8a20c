#pragma once
// Firmware side of the host link (PIL, bench): frames in over any SerialLink, checked for
// sequence and integrity; every problem is reported back to the host as an ErrorReport and
// latched as a link fault, never skipped silently.
#include <array>
#include <cstdint>

#include "wmm/hal/roles.hpp"
#include "wmm/wire/frame.hpp"

namespace wmm::hal {

enum class LinkEvent : std::uint8_t { none, config, sensor, command };

template <SerialLink Serial>
class HostLink {
 public:
  explicit HostLink(Serial& s) : serial_(s) {}

  // Consumes received bytes until a frame completes or none are left.
  LinkEvent poll() {
    std::uint8_t b = 0;
    while (serial_.read(b)) {
      const bool done = decoder_.push(b);
      const wire::DecodeErrors& errs = decoder_.errors();
      if (errs.version != reported_version_) {  // a host of another version: say which, not "corrupted"
        reported_version_ = errs.version;
        report(wire::ErrorCode::wire_version, rx_seq_.expected(), rx_seq_.expected(),
               (std::uint32_t{wire::kWireVersion} << 8u) | errs.last_version);
      }
      const std::uint32_t damaged = errs.total() - errs.version;
      if (damaged != reported_errors_) {  // detail: errors since the last corrupted report
        const std::uint32_t since = damaged - reported_errors_;
        reported_errors_ = damaged;
        report(wire::ErrorCode::corrupted, rx_seq_.expected(), rx_seq_.expected(), since);
      }
      if (done) {
        const LinkEvent e = accept(decoder_.frame());
        if (e != LinkEvent::none) return e;
      }
    }
    return LinkEvent::none;
  }

  template <class M>
  void send(const M& msg) {
    const std::size_t n = wire::encode_frame(msg, tx_seq_, buf_.data(), buf_.size());
    tx_seq_ = static_cast<std::uint16_t>(tx_seq_ + 1u);
    serial_.write(buf_.data(), n);
  }

  void report(wire::ErrorCode code, std::uint16_t expected, std::uint16_t got, std::uint32_t detail) {
    fault_ = true;
    send(wire::ErrorReport{code, expected, got, detail});
  }

  [[nodiscard]] const wire::BoardConfig& config() const { return config_; }
  [[nodiscard]] const wire::SensorFrame& sensor() const { return sensor_; }
  [[nodiscard]] const wire::OperatorCommand& command() const { return command_; }
  [[nodiscard]] bool fault() const { return fault_; }
  [[nodiscard]] const wire::DecodeErrors& errors() const { return decoder_.errors(); }
  [[nodiscard]] const wire::SequenceCheck& sequence() const { return rx_seq_; }

 private:
  LinkEvent accept(const wire::FrameView& f) {
    const std::uint16_t expected = rx_seq_.expected();
    switch (rx_seq_.accept(f.seq)) {
      case wire::SeqVerdict::in_order: break;
      case wire::SeqVerdict::duplicate:
        report(wire::ErrorCode::sequence_duplicate, expected, f.seq, rx_seq_.duplicates());
        return LinkEvent::none;  // never run a tick twice
      case wire::SeqVerdict::gap:
        report(wire::ErrorCode::sequence_gap, expected, f.seq, static_cast<std::uint16_t>(f.seq - expected));
        break;  // the frame itself is good: use it, the fault is latched
    }
    if (f.type == wire::MsgType::config) {
      if (!wire::decode_payload(f, config_)) {
        const wire::ConfigPayloadError why = wire::config_payload_error(f.payload, f.size);
        report(why.code, expected, f.seq, why.detail);
        return LinkEvent::none;
      }
      return LinkEvent::config;
    }
    if (f.type == wire::MsgType::command && wire::decode_payload(f, command_)) return LinkEvent::command;
    if (f.type == wire::MsgType::sensor && wire::decode_payload(f, sensor_)) return LinkEvent::sensor;
    report(wire::ErrorCode::unexpected_type, expected, f.seq, static_cast<std::uint32_t>(f.type));
    return LinkEvent::none;
  }

  Serial& serial_;
  wire::FrameDecoder decoder_;
  wire::SequenceCheck rx_seq_;
  std::uint32_t reported_errors_ = 0;
  std::uint32_t reported_version_ = 0;
  std::uint16_t tx_seq_ = 0;
  bool fault_ = false;
  wire::BoardConfig config_{};
  wire::SensorFrame sensor_{};
  wire::OperatorCommand command_{};
  std::array<std::uint8_t, wire::kMaxEncoded> buf_{};
};

// Sensor and actuator roles backed by the link's sensor frame: the plant lives on the host,
// so set-points go back in the actuator frame the application builds.
struct FrameSeam {
  const wire::SensorFrame* f;
  SeamSample read() const {
    return {core::SeamError::from_raw(f->e1), core::SeamError::from_raw(f->e2), core::Angle::from_raw(f->e3),
            core::Speed::from_raw(f->v_R), core::Rate::from_raw(f->omega_R), (f->valid & wire::kValidSeam) != 0u};
  }
};
static_assert(SeamSensor<FrameSeam>);
struct FrameJoints {
  const wire::SensorFrame* f;
  JointReading read() const {
    return {{core::Angle::from_raw(f->theta[0]), core::Angle::from_raw(f->theta[1]), core::Angle::from_raw(f->theta[2])},
            (f->valid & wire::kValidJoints) != 0u};
  }
  void set_targets(const std::array<core::Angle, 3>&, const std::array<core::Rate, 3>&) {}
};
static_assert(JointServos<FrameJoints>);
struct FrameWheels {
  const wire::SensorFrame* f;
  void set_speeds(const std::array<core::WheelRate, 2>&) {}
  void brake() {}
  [[nodiscard]] bool feedback_valid() const { return (f->valid & wire::kValidEncoders) != 0u; }
};
static_assert(WheelDrive<FrameWheels>);
struct FrameTorch {
  bool on = false;
  void set(bool v) { on = v; }
};
static_assert(TorchOutput<FrameTorch>);

struct FrameHal {
  FrameSeam seam;
  FrameJoints joints;
  FrameWheels wheels;
  FrameTorch torch;
  explicit FrameHal(const wire::SensorFrame& f) : seam{&f}, joints{&f}, wheels{&f} {}
};

}  // namespace wmm::hal
