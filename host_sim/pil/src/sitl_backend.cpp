#include "wmm/pil/sitl_backend.hpp"

#include <array>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

#include "wmm/fw/lockstep_node.hpp"
#include "wmm/pil/backend.hpp"
#include "wmm/pil/fault_events.hpp"
#include "wmm/pil/session.hpp"
#include "wmm/pil/sitl_roles.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/quantize.hpp"

namespace wmm::pil {
namespace {

// The firmware's serial link: bytes from the host in rx, bytes to the host in tx.
struct MemorySerial {
  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  bool read(std::uint8_t& b) {
    if (rx.empty()) return false;
    b = rx.front();
    rx.pop_front();
    return true;
  }
  void write(const std::uint8_t* p, std::size_t n) { tx.insert(tx.end(), p, p + n); }
};

// A 1 MHz cycle counter that advances by `step` counts per read: the node reads it at the start
// and the end of each tick, so a tick lasts exactly `step`.
struct SimCycles {
  std::uint32_t t = 0, step = 0;
  void start() {}
  std::uint32_t now() { return t += step; }
};

struct NoStack {
  std::uint32_t operator()() const { return 0; }  // no stack watermark on the host
};

constexpr std::uint32_t kCounterHz = 1'000'000;
constexpr double kNominalTickShare = 0.01;  // a nominal tick takes 1 % of the period

fw::LockstepOptions node_options() {
  fw::LockstepOptions o;
  o.counter_hz = kCounterHz;
  o.budget_den = 2;  // a tick may take half a period, as on the board
  return o;
}

// The commands override the frame's set-points; they must be the same words (the frame is what
// PIL drives the plant with).
void drive_with(sim::TickOutput& out, const PlantCommands& c) {
  for (std::size_t i = 0; i < 3; ++i) {
    out.theta_dot[i] = sim::to_double(c.joint_rates[i]);
    if (out.raw) out.raw->theta_dot[i] = c.joint_rates[i].raw();
  }
  out.omega_rw = sim::to_double(c.wheel_speeds[0]);
  out.omega_lw = sim::to_double(c.wheel_speeds[1]);
  if (out.raw) {
    out.raw->omega_rw = c.wheel_speeds[0].raw();
    out.raw->omega_lw = c.wheel_speeds[1].raw();
  }
}

}  // namespace

struct SitlBackend::Impl {
  MemorySerial serial;
  SimCycles cycles;
  PlantCommands commands;
  fw::LockstepNode<MemorySerial, SimCycles, SitlHal> node{serial, cycles, node_options(), commands};
  wire::FrameDecoder decoder;
  std::uint16_t seq = 0;
  double period = 0;
  FirmwareTrace trace;

  template <class M>
  std::vector<std::uint8_t> frame(const M& msg) {
    std::array<std::uint8_t, wire::kMaxEncoded> buf{};
    const std::size_t n = wire::encode_frame(msg, seq, buf.data(), buf.size());
    seq = static_cast<std::uint16_t>(seq + 1u);
    return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
  }

  // Delivers bytes to the node and runs it until it has consumed them; returns the error
  // reports and the actuator frame it answered with.
  std::pair<std::vector<wire::ErrorReport>, std::optional<wire::ActuatorFrame>> exchange(
      const std::vector<std::uint8_t>& bytes) {
    serial.rx.insert(serial.rx.end(), bytes.begin(), bytes.end());
    while (!serial.rx.empty()) node.poll();
    std::vector<wire::ErrorReport> reports;
    std::optional<wire::ActuatorFrame> answer;
    for (const std::uint8_t b : serial.tx) {
      if (!decoder.push(b)) continue;
      wire::ActuatorFrame a;
      wire::ErrorReport e;
      if (wire::decode_payload(decoder.frame(), a)) answer = a;
      else if (wire::decode_payload(decoder.frame(), e)) reports.push_back(e);
    }
    serial.tx.clear();
    if (decoder.errors().total() != 0u) throw std::runtime_error("sitl: the node sent a corrupted frame");
    return {reports, answer};
  }
};

SitlBackend::SitlBackend(const sim::Scenario& sc) : impl_(std::make_unique<Impl>()) {
  impl_->period = sc.period;
  impl_->node.hello();
  const std::vector<std::uint8_t> delimiter{0x00};
  (void)impl_->exchange(delimiter);
  const auto [reports, frame] = impl_->exchange(impl_->frame(wire::BoardConfig{sim::core_config(sc), wire::lockstep_limits()}));
  if (!impl_->node.app().configured()) {
    throw std::runtime_error("sitl: the firmware refused the scenario's config" +
                             (reports.empty() ? std::string() : ": " + describe(reports.front())));
  }
}

SitlBackend::~SitlBackend() = default;

sim::TickOutput SitlBackend::step(const sim::TickInput& in) {
  Impl& m = *impl_;
  const double cost = in.tick_cost > 0 ? in.tick_cost : kNominalTickShare * m.period;
  m.cycles.step = static_cast<std::uint32_t>(cost * kCounterHz);
  const sim::TickInput seen = as_sensed(in);
  std::vector<std::uint8_t> bytes = m.frame(to_sensor_frame(in.tick, sim::quantize_inputs(seen), seen.valid));
  if (in.link == sim::TickInput::Link::drop) bytes.clear();
  if (in.link == sim::TickInput::Link::corrupt) flip_payload_bit(bytes.data(), bytes.size());
  const auto [reports, frame] = m.exchange(bytes);
  sim::TickOutput out = m.trace.on_tick(in.tick, reports, frame);
  if (frame) {
    const sim::TickOutput framed = out;
    drive_with(out, m.commands);
    if (out.theta_dot != framed.theta_dot || out.omega_rw != framed.omega_rw || out.omega_lw != framed.omega_lw) {
      throw std::logic_error("sitl: the actuator commands differ from the actuator frame at tick " +
                             std::to_string(in.tick));
    }
  }
  return out;
}

std::vector<sim::FirmwareEvent> SitlBackend::take_events() { return impl_->trace.take_events(); }

std::optional<wire::LogRecord> SitlBackend::log_record() const {
  const auto& app = impl_->node.app();
  const wire::ActuatorFrame& f = app.frame();
  // As the board's flight recorder: the plant's encoders stay on the host, counts 0.
  return wire::make_log_record(f.tick, app.last_inputs(), {0, 0}, app.last_sensor_valid(), app.last_outputs(),
                               app.last_stepped(), f.state, f.fw_flags);
}

}  // namespace wmm::pil
