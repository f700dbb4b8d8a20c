#pragma once
// The hardware roles the firmware uses, as concepts: the application is a template over a
// set of backends (board registers, QEMU link, host fakes), so the tick has no virtual calls.
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "wmm/core/types.hpp"

namespace wmm::hal {

// Signed PWM duty in 1/10000 of full scale.
using Duty = std::int32_t;
constexpr Duty kDutyFull = 10000;

// Wheel index; right first, as in ω_rw, ω_lw.
enum Wheel : std::size_t { kRight = 0, kLeft = 1 };

// Quadrature counts extended to 32 bits (the hardware counter wraps; the backend unwraps).
template <class T>
concept WheelEncoders = requires(T t) {
  t.start();
  { t.read() } -> std::same_as<std::array<std::int32_t, 2>>;
};

// H-bridge drive per wheel: signed duty, or brake (both low sides on), or coast (all off).
template <class T>
concept WheelPwm = requires(T t, std::size_t wheel, Duty d) {
  t.start();
  t.set_duty(wheel, d);
  t.brake(wheel);
  t.coast(wheel);
};

// What the control tick asks of the wheels: speed set-points (an inner loop tracks them) or a
// braked stop.
template <class T>
concept WheelDrive = requires(T t, std::array<core::WheelRate, 2> w) {
  t.set_speeds(w);
  t.brake();
  { t.feedback_valid() } -> std::same_as<bool>;
};

struct JointReading {
  std::array<core::Angle, 3> theta{};
  bool valid = false;
};

// Position servos: position set-point with the rate it was integrated from (feed-forward for
// servos that take one), and position feedback.
template <class T>
concept JointServos = requires(T t, std::array<core::Angle, 3> p, std::array<core::Rate, 3> r) {
  t.set_targets(p, r);
  { t.read() } -> std::same_as<JointReading>;
};

// Seam sensor and the seam reference it tracks: e1, e2, e3 in the torch frame, v_R, ω_R.
struct SeamSample {
  core::SeamError e1{}, e2{};
  core::Angle e3{};
  core::Speed v_R{};
  core::Rate omega_R{};
  bool valid = false;
};

template <class T>
concept SeamSensor = requires(T t) {
  { t.read() } -> std::same_as<SeamSample>;
};

template <class T>
concept TorchOutput = requires(T t, bool on) { t.set(on); };

// Periodic tick source; take() consumes one elapsed period and reports how many were pending.
template <class T>
concept TickTimer = requires(T t, std::uint32_t hz) {
  t.start(hz);
  { t.take() } -> std::same_as<std::uint32_t>;
};

// Byte link; read never blocks, write may wait for the transmitter.
template <class T>
concept SerialLink = requires(T t, const std::uint8_t* p, std::size_t n, std::uint8_t& b) {
  t.write(p, n);
  { t.read(b) } -> std::same_as<bool>;
};

// The least a SerialLink offers (declared only): templates over a SerialLink assert their own
// role on it.
struct SerialLinkArchetype {
  void write(const std::uint8_t* p, std::size_t n);
  bool read(std::uint8_t& b);
};
static_assert(SerialLink<SerialLinkArchetype>);

template <class T>
concept Watchdog = requires(T t, std::uint32_t ms) {
  t.start(ms);
  t.kick();
};

// Free-running counter for timing ticks; wraps at 2^32.
template <class T>
concept CycleCounter = requires(T t) {
  t.start();
  { t.now() } -> std::same_as<std::uint32_t>;
};

}  // namespace wmm::hal
