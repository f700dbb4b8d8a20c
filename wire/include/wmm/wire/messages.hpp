#pragma once
// Message payloads of the wire format (PIL link now, telemetry logs later). Every quantity the
// core sees travels as its raw fixed-point word, so both ends hold identical bits.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wmm/core/interface.hpp"
#include "wmm/wire/board_limits.hpp"
#include "wmm/wire/bytes.hpp"

namespace wmm::wire {

// 3: Config carries the board's limits (BoardConfig); ErrorCode wire_version and bad_limits.
// 2: Command message, Status with seam_errors and uart_overruns (32 bytes). 1: first release.
constexpr std::uint8_t kWireVersion = 3;
// The oldest version whose log messages (LogHeader, LogRecord, Error, Status) read as today's:
// a log reader accepts frames of versions kOldestLogVersion..kWireVersion.
constexpr std::uint8_t kOldestLogVersion = 2;

enum class MsgType : std::uint8_t {
  hello = 1,     // firmware → host: build id, "ready" (configured = 0) or "configured" (= 1)
  config = 2,    // host → firmware: BoardConfig (core::Config raw words, BoardLimits)
  sensor = 3,    // host → firmware (PIL) or sensor log: one tick's inputs
  actuator = 4,  // firmware → host (PIL) or actuator log: one tick's outputs
  error = 5,     // either way: a detected fault of the link or the firmware
  status = 6,    // firmware → host, every so many ticks: health figures
  command = 7,   // host/operator station → firmware: start, stop, clear a safe stop
  log_header = 8,  // flight-recorder log: format version, build id, the core Config (wire/log.hpp)
  log_record = 9,  // flight-recorder log: one control tick, inputs, outputs, estimates, state
};

// Bits of SensorFrame::valid.
constexpr std::uint8_t kValidSeam = 1u << 0;      // e1, e2, e3 came from a seam sensor lock
constexpr std::uint8_t kValidJoints = 1u << 1;    // joint angles read back from the servos
constexpr std::uint8_t kValidEncoders = 1u << 2;  // wheel encoder counts are current
constexpr std::uint8_t kValidAll = kValidSeam | kValidJoints | kValidEncoders;

// Name of the supervisor state byte of Hello, ActuatorFrame and LogRecord (fw::State's values).
constexpr const char* state_name(std::uint8_t state) {
  switch (state) {
    case 0: return "boot";
    case 1: return "idle";
    case 2: return "armed";
    case 3: return "tracking";
    case 4: return "safe_stop";
    case 5: return "fault";
    default: return "unknown";
  }
}

struct Hello {
  std::array<char, 24> build_id{};  // NUL-padded, e.g. "wmm_qemu 0.1.0 24209d8"
  std::uint8_t configured = 0;
  std::uint8_t state = 0;            // supervisor state (firmware/supervisor.hpp)
  friend bool operator==(const Hello&, const Hello&) = default;
};

struct SensorFrame {
  std::uint32_t tick = 0;
  std::array<std::int32_t, 3> theta{};         // core::Angle raw
  std::array<std::int32_t, 2> wheel_counts{};  // right, left encoder counts (extended, 32 bit)
  std::int32_t e1 = 0, e2 = 0, e3 = 0;         // SeamError, SeamError, Angle raw
  std::uint8_t valid = 0;                      // SensorValid bits
  std::int32_t v_R = 0, omega_R = 0;           // Speed, Rate raw
  friend bool operator==(const SensorFrame&, const SensorFrame&) = default;
};

// Bits of ActuatorFrame::fw_flags (firmware-side events, next to the core's Outputs::flags).
constexpr std::uint32_t kFwTorchOn = 1u << 0;
constexpr std::uint32_t kFwWheelsBraked = 1u << 1;
constexpr std::uint32_t kFwServosHolding = 1u << 2;
constexpr std::uint32_t kFwOverrun = 1u << 3;        // this tick started late or ran long
constexpr std::uint32_t kFwSensorInvalid = 1u << 4;  // a required sensor was invalid this tick
constexpr std::uint32_t kFwLinkError = 1u << 5;      // the link has seen an error (latched)

struct ActuatorFrame {
  std::uint32_t tick = 0;
  std::array<std::int32_t, 3> theta_dot{};  // Rate raw
  std::int32_t omega_rw = 0, omega_lw = 0;  // WheelRate raw (inner wheel loop set-points)
  std::int32_t v_P = 0, omega_P = 0;        // Speed, Rate raw
  std::uint8_t state = 0;                   // supervisor state
  std::uint32_t core_flags = 0, saturations = 0, fw_flags = 0;
  std::array<std::int32_t, 3> links{};      // Length raw, estimates used this tick
  std::int32_t a1 = 0, a2 = 0;              // InvLength, Ratio raw
  std::int32_t e4 = 0, e5 = 0, e6 = 0;      // Length, Length, Angle raw
  friend bool operator==(const ActuatorFrame&, const ActuatorFrame&) = default;
};

enum class ErrorCode : std::uint8_t {
  none = 0,
  sequence_gap = 1,        // detail: frames lost; expected/got sequence numbers
  sequence_duplicate = 2,  // a frame came twice
  corrupted = 3,           // detail: decoder errors (CRC, COBS, length, ...) since the last corrupted
                           // report (one report per poll that saw errors; Status.link_errors has the total)
  bad_config = 4,          // detail: the offending field, as its core::ConfigError index
  unexpected_type = 5,     // detail: the message type
  overrun = 6,             // sent once, when the tick monitor declares its overrun fault; detail: overruns so far
  fault = 7,               // supervisor entered fault; detail: its cause
  wire_version = 8,        // a frame of another wire version was refused; detail: (own version << 8) | its version
  bad_limits = 9,          // detail: the offending BoardLimits field, as its LimitsError index
};

// Operator commands (MsgType::command). The supervisor acts on them at the next control tick:
// start = leave armed for tracking (latched until tracking starts, dropped by a stop, a safe
// stop or a fault); stop = tracking → safe_stop (cause stop_request); clear = safe_stop → idle.
// A fault is only left by a reset.
enum class OperatorCode : std::uint8_t { none = 0, start = 1, stop = 2, clear = 3 };

struct OperatorCommand {
  OperatorCode code = OperatorCode::none;
  friend bool operator==(const OperatorCommand&, const OperatorCommand&) = default;
};

struct Status {
  std::uint32_t ticks = 0;           // control ticks run
  std::uint32_t stack_used = 0;      // bytes of main stack used since reset (watermark)
  std::uint32_t worst_tick = 0;      // longest tick, cycle-counter counts
  std::uint32_t overruns = 0;        // late or long ticks
  std::uint32_t link_errors = 0;     // decoder errors + sequence problems seen by the firmware
  std::uint32_t counter_hz = 0;      // rate of the cycle counter behind worst_tick
  std::uint32_t seam_errors = 0;     // seam link (board USART2): decoder errors + sequence gaps; 0 in PIL
  std::uint32_t uart_overruns = 0;   // USART receive overruns (ORE), all USARTs the image reads
  friend bool operator==(const Status&, const Status&) = default;
};

struct ErrorReport {
  ErrorCode code = ErrorCode::none;
  std::uint16_t expected_seq = 0, got_seq = 0;
  std::uint32_t detail = 0;
  friend bool operator==(const ErrorReport&, const ErrorReport&) = default;
};

// Payload sizes; the decoder rejects a frame whose payload does not match its type.
constexpr std::size_t kHelloSize = 26;
constexpr std::size_t kCoreConfigSize = 27 * 4 + 2;  // core::Config, also inside LogHeader
constexpr std::size_t kLimitsSize = 1 + 8 * 2 + 4 * 4;  // BoardLimits
constexpr std::size_t kConfigSize = kCoreConfigSize + kLimitsSize;
constexpr std::size_t kSensorSize = 45;
constexpr std::size_t kActuatorSize = 77;
constexpr std::size_t kErrorSize = 9;
constexpr std::size_t kStatusSize = 32;
constexpr std::size_t kCommandSize = 1;
constexpr std::size_t kLogHeaderSize = 1 + 24 + 1 + kCoreConfigSize;  // 136
constexpr std::size_t kLogRecordSize = 4 + 41 + 40 + 8 + 20 + 5 + 1;  // 119
constexpr std::size_t kMaxPayload = kConfigSize;
static_assert(kConfigSize >= kLogHeaderSize && kConfigSize >= kLogRecordSize && kConfigSize >= kActuatorSize);

// Payload size of a known type, 0 for an unknown one.
constexpr std::size_t payload_size(std::uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::hello: return kHelloSize;
    case MsgType::config: return kConfigSize;
    case MsgType::sensor: return kSensorSize;
    case MsgType::actuator: return kActuatorSize;
    case MsgType::error: return kErrorSize;
    case MsgType::status: return kStatusSize;
    case MsgType::command: return kCommandSize;
    case MsgType::log_header: return kLogHeaderSize;
    case MsgType::log_record: return kLogRecordSize;
  }
  return 0;
}

// --- packing: fixed-size payloads; unpack is false unless exactly the size was read -----

constexpr void pack(ByteWriter& w, const Hello& m) {
  for (char c : m.build_id) w.u8(static_cast<std::uint8_t>(c));
  w.u8(m.configured);
  w.u8(m.state);
}
constexpr bool unpack(ByteReader& r, Hello& m) {
  for (char& c : m.build_id) c = static_cast<char>(r.u8());
  m.configured = r.u8();
  m.state = r.u8();
  return r.exact();
}

constexpr void pack(ByteWriter& w, const SensorFrame& m) {
  w.u32(m.tick);
  for (auto v : m.theta) w.i32(v);
  for (auto v : m.wheel_counts) w.i32(v);
  w.i32(m.e1);
  w.i32(m.e2);
  w.i32(m.e3);
  w.u8(m.valid);
  w.i32(m.v_R);
  w.i32(m.omega_R);
}
constexpr bool unpack(ByteReader& r, SensorFrame& m) {
  m.tick = r.u32();
  for (auto& v : m.theta) v = r.i32();
  for (auto& v : m.wheel_counts) v = r.i32();
  m.e1 = r.i32();
  m.e2 = r.i32();
  m.e3 = r.i32();
  m.valid = r.u8();
  m.v_R = r.i32();
  m.omega_R = r.i32();
  return r.exact();
}

constexpr void pack(ByteWriter& w, const ActuatorFrame& m) {
  w.u32(m.tick);
  for (auto v : m.theta_dot) w.i32(v);
  w.i32(m.omega_rw);
  w.i32(m.omega_lw);
  w.i32(m.v_P);
  w.i32(m.omega_P);
  w.u8(m.state);
  w.u32(m.core_flags);
  w.u32(m.saturations);
  w.u32(m.fw_flags);
  for (auto v : m.links) w.i32(v);
  w.i32(m.a1);
  w.i32(m.a2);
  w.i32(m.e4);
  w.i32(m.e5);
  w.i32(m.e6);
}
constexpr bool unpack(ByteReader& r, ActuatorFrame& m) {
  m.tick = r.u32();
  for (auto& v : m.theta_dot) v = r.i32();
  m.omega_rw = r.i32();
  m.omega_lw = r.i32();
  m.v_P = r.i32();
  m.omega_P = r.i32();
  m.state = r.u8();
  m.core_flags = r.u32();
  m.saturations = r.u32();
  m.fw_flags = r.u32();
  for (auto& v : m.links) v = r.i32();
  m.a1 = r.i32();
  m.a2 = r.i32();
  m.e4 = r.i32();
  m.e5 = r.i32();
  m.e6 = r.i32();
  return r.exact();
}

constexpr void pack(ByteWriter& w, const ErrorReport& m) {
  w.u8(static_cast<std::uint8_t>(m.code));
  w.u16(m.expected_seq);
  w.u16(m.got_seq);
  w.u32(m.detail);
}
constexpr bool unpack(ByteReader& r, ErrorReport& m) {
  m.code = static_cast<ErrorCode>(r.u8());
  m.expected_seq = r.u16();
  m.got_seq = r.u16();
  m.detail = r.u32();
  return r.exact();
}

constexpr void pack(ByteWriter& w, const Status& m) {
  w.u32(m.ticks);
  w.u32(m.stack_used);
  w.u32(m.worst_tick);
  w.u32(m.overruns);
  w.u32(m.link_errors);
  w.u32(m.counter_hz);
  w.u32(m.seam_errors);
  w.u32(m.uart_overruns);
}
constexpr bool unpack(ByteReader& r, Status& m) {
  m.ticks = r.u32();
  m.stack_used = r.u32();
  m.worst_tick = r.u32();
  m.overruns = r.u32();
  m.link_errors = r.u32();
  m.counter_hz = r.u32();
  m.seam_errors = r.u32();
  m.uart_overruns = r.u32();
  return r.exact();
}

constexpr void pack(ByteWriter& w, const OperatorCommand& m) { w.u8(static_cast<std::uint8_t>(m.code)); }
// False on an unknown command code.
constexpr bool unpack(ByteReader& r, OperatorCommand& m) {
  const std::uint8_t c = r.u8();
  if (c > static_cast<std::uint8_t>(OperatorCode::clear)) return false;
  m.code = static_cast<OperatorCode>(c);
  return r.exact();
}

// core::Config: 27 raw words, then wheel law and robustness switches (one byte each).
namespace detail {
template <class T>
constexpr void word(ByteReader& r, T& x) {
  x = T::from_raw(r.i32());
}
}  // namespace detail

constexpr void pack(ByteWriter& w, const core::Config& c) {
  w.i32(c.period.raw());
  for (auto k : c.k14) w.i32(k.raw());
  w.i32(c.k5.raw());
  w.i32(c.k6.raw());
  for (auto g : c.gamma) w.i32(g.raw());
  for (auto g : c.gamma_p) w.i32(g.raw());
  w.i32(c.pe.tau.raw());
  w.i32(c.pe.v_n.raw());
  w.i32(c.pe.lambda.raw());
  w.i32(c.pe.lo.raw());
  w.i32(c.pe.hi.raw());
  const core::Robustness& b = c.robustness;
  w.i32(b.link_min.raw());
  w.i32(b.link_max.raw());
  w.i32(b.sin_theta2_min.raw());
  w.i32(b.joint_rate_max.raw());
  w.i32(b.wheel_rate_max.raw());
  for (auto l : c.initial.links) w.i32(l.raw());
  w.i32(c.initial.a1.raw());
  w.i32(c.initial.a2.raw());
  w.u8(static_cast<std::uint8_t>(c.wheel_law));
  w.u8(static_cast<std::uint8_t>((b.project_links ? 1u : 0u) | (b.singularity_guard ? 2u : 0u) |
                                 (b.limit_joint_rates ? 4u : 0u) | (b.limit_wheel_rates ? 8u : 0u)));
}
// The Config's fields (no size check, for messages that embed a Config); false on an unknown
// wheel law or unknown switch bits.
constexpr bool unpack_fields(ByteReader& r, core::Config& c) {
  using detail::word;
  word(r, c.period);
  for (auto& k : c.k14) word(r, k);
  word(r, c.k5);
  word(r, c.k6);
  for (auto& g : c.gamma) word(r, g);
  for (auto& g : c.gamma_p) word(r, g);
  word(r, c.pe.tau);
  word(r, c.pe.v_n);
  word(r, c.pe.lambda);
  word(r, c.pe.lo);
  word(r, c.pe.hi);
  core::Robustness& b = c.robustness;
  word(r, b.link_min);
  word(r, b.link_max);
  word(r, b.sin_theta2_min);
  word(r, b.joint_rate_max);
  word(r, b.wheel_rate_max);
  for (auto& l : c.initial.links) word(r, l);
  word(r, c.initial.a1);
  word(r, c.initial.a2);
  const std::uint8_t law = r.u8();
  const std::uint8_t sw = r.u8();
  if (law > static_cast<std::uint8_t>(core::WheelLaw::frozen) || (sw & ~0x0Fu) != 0u) return false;
  c.wheel_law = static_cast<core::WheelLaw>(law);
  b.project_links = (sw & 1u) != 0u;
  b.singularity_guard = (sw & 2u) != 0u;
  b.limit_joint_rates = (sw & 4u) != 0u;
  b.limit_wheel_rates = (sw & 8u) != 0u;
  return true;
}
// A Config's raw words as the wire packs them: two configs the core runs alike compare equal.
constexpr std::array<std::uint8_t, kCoreConfigSize> config_words(const core::Config& c) {
  std::array<std::uint8_t, kCoreConfigSize> out{};
  ByteWriter w(out.data(), out.size());
  pack(w, c);
  return out;
}

// The Config frame: the core's configuration and the board's limits.
struct BoardConfig {
  core::Config core{};
  BoardLimits limits{};
};

constexpr void pack(ByteWriter& w, const BoardLimits& l) {
  w.u8(l.auto_start ? 1u : 0u);
  w.u16(l.arm_ticks);
  w.u16(l.seam_ride_through_ticks);
  w.i32(l.reach_limit.raw());
  w.u16(l.max_reach_ticks);
  w.i32(l.following_limit.raw());
  w.u16(l.max_following_ticks);
  w.u16(l.max_saturated_ticks);
  w.u16(l.max_singular_ticks);
  w.i32(l.encoder_glitch_counts);
  w.u16(l.encoder_glitch_periods);
  w.u16(l.encoder_stuck_periods);
  w.i32(l.encoder_stuck_min_speed.raw());
}
// False on a flag byte other than 0 or 1.
constexpr bool unpack_fields(ByteReader& r, BoardLimits& l) {
  const std::uint8_t start = r.u8();
  l.auto_start = start == 1u;
  l.arm_ticks = r.u16();
  l.seam_ride_through_ticks = r.u16();
  detail::word(r, l.reach_limit);
  l.max_reach_ticks = r.u16();
  detail::word(r, l.following_limit);
  l.max_following_ticks = r.u16();
  l.max_saturated_ticks = r.u16();
  l.max_singular_ticks = r.u16();
  l.encoder_glitch_counts = r.i32();
  l.encoder_glitch_periods = r.u16();
  l.encoder_stuck_periods = r.u16();
  detail::word(r, l.encoder_stuck_min_speed);
  return start <= 1u;
}

constexpr void pack(ByteWriter& w, const BoardConfig& c) {
  pack(w, c.core);
  pack(w, c.limits);
}
// False on a wrong size, an unknown wheel law, unknown switch bits or a bad flag byte.
constexpr bool unpack(ByteReader& r, BoardConfig& c) {
  const bool core_ok = unpack_fields(r, c.core);
  const bool limits_ok = unpack_fields(r, c.limits);
  return core_ok && limits_ok && r.exact();
}

// Why unpack(BoardConfig) failed, as the report the board sends: bad_config with the
// core::ConfigError index, or bad_limits with the LimitsError index (none if the payload decodes).
struct ConfigPayloadError {
  ErrorCode code = ErrorCode::none;
  std::uint32_t detail = 0;
};
constexpr ConfigPayloadError config_payload_error(const std::uint8_t* p, std::size_t n) {
  if (n != kConfigSize) return {};  // the frame decoder rejects this first
  if (p[kCoreConfigSize - 2] > static_cast<std::uint8_t>(core::WheelLaw::frozen)) {
    return {ErrorCode::bad_config, static_cast<std::uint32_t>(core::ConfigError::kWheelLaw)};
  }
  if ((p[kCoreConfigSize - 1] & ~0x0Fu) != 0u) return {ErrorCode::bad_config, static_cast<std::uint32_t>(core::ConfigError::kSwitches)};
  if (p[kCoreConfigSize] > 1u) return {ErrorCode::bad_limits, static_cast<std::uint32_t>(LimitsError::kSwitches)};
  return {};
}

template <class M>
constexpr MsgType type_of();
template <> constexpr MsgType type_of<Hello>() { return MsgType::hello; }
template <> constexpr MsgType type_of<BoardConfig>() { return MsgType::config; }
template <> constexpr MsgType type_of<SensorFrame>() { return MsgType::sensor; }
template <> constexpr MsgType type_of<ActuatorFrame>() { return MsgType::actuator; }
template <> constexpr MsgType type_of<ErrorReport>() { return MsgType::error; }
template <> constexpr MsgType type_of<Status>() { return MsgType::status; }
template <> constexpr MsgType type_of<OperatorCommand>() { return MsgType::command; }

}  // namespace wmm::wire
