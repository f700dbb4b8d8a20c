#pragma once
// Flight-recorder log messages (issue 5), in the one wire format (frame.hpp): a log is a byte
// stream of COBS frames, a LogHeader (format version, build identity, the core Config) and then
// one LogRecord per control tick. The board streams exactly these frames on USART1, so a
// capture of its telemetry is a log file; wmm-sim (host simulator and PIL) writes the same.
// Everything is a raw fixed-point word: a replay sees the bits the controller saw.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wmm/core/interface.hpp"
#include "wmm/wire/bytes.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::wire {

// Version of the log messages' layout (the first payload byte of LogHeader). A reader refuses
// a header of another version; the frame format itself is versioned by kWireVersion.
constexpr std::uint8_t kLogFormatVersion = 1;

// Who wrote the log (LogHeader::source).
enum class LogSource : std::uint8_t { board = 0, qemu = 1, host_sim = 2, pil_host = 3 };

struct LogHeader {
  std::uint8_t format_version = kLogFormatVersion;
  std::array<char, 24> build_id{};  // NUL-padded firmware/program identity
  LogSource source = LogSource::host_sim;
  core::Config config{};  // as the controller was built: gains, γ's, wheel law, pe, options, initial estimates, T
};

// Bits of LogRecord::log_flags.
constexpr std::uint8_t kLogCoreStepped = 1u << 0;  // the core ran this tick (outputs below are its outputs)

struct LogRecord {
  std::uint32_t tick = 0;
  // Inputs of the tick.
  std::array<std::int32_t, 3> theta{};         // core::Angle raw
  std::array<std::int32_t, 2> wheel_counts{};  // right, left encoder counts
  std::int32_t e1 = 0, e2 = 0, e3 = 0;         // SeamError, SeamError, Angle raw
  std::uint8_t valid = 0;                      // kValid* bits
  std::int32_t v_R = 0, omega_R = 0;           // Speed, Rate raw
  // Outputs of the core (whether or not the firmware drove with them).
  std::array<std::int32_t, 3> theta_dot{};  // Rate raw
  std::int32_t omega_rw = 0, omega_lw = 0;  // WheelRate raw
  std::int32_t v_P = 0, omega_P = 0;        // Speed, Rate raw
  std::int32_t e4 = 0, e5 = 0, e6 = 0;      // Length, Length, Angle raw
  std::uint32_t core_flags = 0, saturations = 0;
  // Estimates before this tick's update (Outputs::used).
  std::array<std::int32_t, 3> links{};  // Length raw
  std::int32_t a1 = 0, a2 = 0;          // InvLength, Ratio raw
  // Firmware.
  std::uint8_t state = 0;  // supervisor state after the tick (fw::State)
  std::uint32_t fw_flags = 0;
  std::uint8_t log_flags = 0;  // kLog* bits
  friend bool operator==(const LogRecord&, const LogRecord&) = default;
};

inline bool operator==(const LogHeader& a, const LogHeader& b) {
  return a.format_version == b.format_version && a.build_id == b.build_id && a.source == b.source &&
         config_words(a.config) == config_words(b.config);
}

constexpr void pack(ByteWriter& w, const LogHeader& m) {
  w.u8(m.format_version);
  for (char c : m.build_id) w.u8(static_cast<std::uint8_t>(c));
  w.u8(static_cast<std::uint8_t>(m.source));
  pack(w, m.config);
}
// False on a wrong size, a format version other than kLogFormatVersion, an unknown source or
// an invalid Config encoding.
constexpr bool unpack(ByteReader& r, LogHeader& m) {
  m.format_version = r.u8();
  for (char& c : m.build_id) c = static_cast<char>(r.u8());
  const std::uint8_t src = r.u8();
  if (src > static_cast<std::uint8_t>(LogSource::pil_host)) return false;
  m.source = static_cast<LogSource>(src);
  if (!unpack_fields(r, m.config)) return false;
  return r.exact() && m.format_version == kLogFormatVersion;
}

constexpr void pack(ByteWriter& w, const LogRecord& m) {
  w.u32(m.tick);
  for (auto v : m.theta) w.i32(v);
  for (auto v : m.wheel_counts) w.i32(v);
  w.i32(m.e1);
  w.i32(m.e2);
  w.i32(m.e3);
  w.u8(m.valid);
  w.i32(m.v_R);
  w.i32(m.omega_R);
  for (auto v : m.theta_dot) w.i32(v);
  w.i32(m.omega_rw);
  w.i32(m.omega_lw);
  w.i32(m.v_P);
  w.i32(m.omega_P);
  w.i32(m.e4);
  w.i32(m.e5);
  w.i32(m.e6);
  w.u32(m.core_flags);
  w.u32(m.saturations);
  for (auto v : m.links) w.i32(v);
  w.i32(m.a1);
  w.i32(m.a2);
  w.u8(m.state);
  w.u32(m.fw_flags);
  w.u8(m.log_flags);
}
constexpr bool unpack(ByteReader& r, LogRecord& m) {
  m.tick = r.u32();
  for (auto& v : m.theta) v = r.i32();
  for (auto& v : m.wheel_counts) v = r.i32();
  m.e1 = r.i32();
  m.e2 = r.i32();
  m.e3 = r.i32();
  m.valid = r.u8();
  m.v_R = r.i32();
  m.omega_R = r.i32();
  for (auto& v : m.theta_dot) v = r.i32();
  m.omega_rw = r.i32();
  m.omega_lw = r.i32();
  m.v_P = r.i32();
  m.omega_P = r.i32();
  m.e4 = r.i32();
  m.e5 = r.i32();
  m.e6 = r.i32();
  m.core_flags = r.u32();
  m.saturations = r.u32();
  for (auto& v : m.links) v = r.i32();
  m.a1 = r.i32();
  m.a2 = r.i32();
  m.state = r.u8();
  m.fw_flags = r.u32();
  m.log_flags = r.u8();
  return r.exact();
}

template <> constexpr MsgType type_of<LogHeader>() { return MsgType::log_header; }
template <> constexpr MsgType type_of<LogRecord>() { return MsgType::log_record; }

// The record of one tick from what the controller saw and answered.
constexpr LogRecord make_log_record(std::uint32_t tick, const core::Inputs& in, std::array<std::int32_t, 2> counts,
                                    std::uint8_t valid, const core::Outputs& out, bool stepped, std::uint8_t state,
                                    std::uint32_t fw_flags) {
  LogRecord r;
  r.tick = tick;
  for (std::size_t i = 0; i < 3; ++i) {
    r.theta[i] = in.theta[i].raw();
    r.theta_dot[i] = out.theta_dot[i].raw();
    r.links[i] = out.used.links[i].raw();
  }
  r.wheel_counts = counts;
  r.e1 = in.e1.raw();
  r.e2 = in.e2.raw();
  r.e3 = in.e3.raw();
  r.valid = valid;
  r.v_R = in.v_R.raw();
  r.omega_R = in.omega_R.raw();
  r.omega_rw = out.omega_rw.raw();
  r.omega_lw = out.omega_lw.raw();
  r.v_P = out.v_P.raw();
  r.omega_P = out.omega_P.raw();
  r.e4 = out.e4.raw();
  r.e5 = out.e5.raw();
  r.e6 = out.e6.raw();
  r.core_flags = out.flags;
  r.saturations = out.saturations;
  r.a1 = out.used.a1.raw();
  r.a2 = out.used.a2.raw();
  r.state = state;
  r.fw_flags = fw_flags;
  r.log_flags = stepped ? kLogCoreStepped : std::uint8_t{0};
  return r;
}

// The core Inputs a record holds.
constexpr core::Inputs inputs_of(const LogRecord& r) {
  core::Inputs in;
  for (std::size_t i = 0; i < 3; ++i) in.theta[i] = core::Angle::from_raw(r.theta[i]);
  in.e1 = core::SeamError::from_raw(r.e1);
  in.e2 = core::SeamError::from_raw(r.e2);
  in.e3 = core::Angle::from_raw(r.e3);
  in.v_R = core::Speed::from_raw(r.v_R);
  in.omega_R = core::Rate::from_raw(r.omega_R);
  return in;
}

}  // namespace wmm::wire
