#include "wmm/pil/backend.hpp"

#include <cstdio>
#include <sstream>

#include "wmm/sim/core_config.hpp"

#ifndef PIL_DEFAULT_FIRMWARE
#define PIL_DEFAULT_FIRMWARE ""
#endif

namespace wmm::pil {

std::string default_firmware() { return PIL_DEFAULT_FIRMWARE; }

wire::SensorFrame to_sensor_frame(std::uint32_t tick, const core::Inputs& in, std::uint8_t valid) {
  wire::SensorFrame f;
  f.tick = tick;
  for (std::size_t i = 0; i < 3; ++i) f.theta[i] = in.theta[i].raw();
  f.e1 = in.e1.raw();
  f.e2 = in.e2.raw();
  f.e3 = in.e3.raw();
  f.v_R = in.v_R.raw();
  f.omega_R = in.omega_R.raw();
  // The plant's encoders stay on the host (its wheel model); counts stay 0, their health is a bit.
  f.valid = valid;
  return f;
}

core::Outputs to_outputs(const wire::ActuatorFrame& f) {
  core::Outputs o;
  for (std::size_t i = 0; i < 3; ++i) {
    o.theta_dot[i] = core::Rate::from_raw(f.theta_dot[i]);
    o.used.links[i] = core::Length::from_raw(f.links[i]);
  }
  o.v_P = core::Speed::from_raw(f.v_P);
  o.omega_P = core::Rate::from_raw(f.omega_P);
  o.omega_rw = core::WheelRate::from_raw(f.omega_rw);
  o.omega_lw = core::WheelRate::from_raw(f.omega_lw);
  o.e4 = core::Length::from_raw(f.e4);
  o.e5 = core::Length::from_raw(f.e5);
  o.e6 = core::Angle::from_raw(f.e6);
  o.used.a1 = core::InvLength::from_raw(f.a1);
  o.used.a2 = core::Ratio::from_raw(f.a2);
  o.flags = f.core_flags;
  o.saturations = f.saturations;
  return o;
}

PilBackend::PilBackend(const core::Config& config, const Options& options) : session_(config, options) {}
namespace {

Options for_scenario(const sim::Scenario& sc, Options o) {
  for (const sim::Fault& f : sc.faults) {
    if (f.kind == sim::Fault::Kind::tick_overrun) {
      throw Error("fault tick_overrun cannot run under QEMU (its tick time is host time): use -c sitl");
    }
  }
  o.fault_run = o.fault_run || !sc.faults.empty();
  return o;
}

}  // namespace

PilBackend::PilBackend(const sim::Scenario& sc, const Options& options)
    : session_(sim::core_config(sc), for_scenario(sc, options)) {}
PilBackend::~PilBackend() = default;

sim::TickOutput PilBackend::step(const sim::TickInput& in) {
  const sim::TickInput seen = as_sensed(in);
  const wire::SensorFrame frame = to_sensor_frame(in.tick, sim::quantize_inputs(seen), seen.valid);
  if (!session_.options().fault_run) return trace_.on_tick(in.tick, {}, session_.step(frame));
  const FaultyTick got = session_.step_faulty(frame, in.link);
  return trace_.on_tick(in.tick, got.reports, got.frame);
}

std::string PilBackend::report() const {
  const Stats& s = session_.stats();
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "pil: " << s.ticks << " ticks in " << s.wall_seconds << " s = "
    << (s.wall_seconds > 0 ? s.ticks / s.wall_seconds : 0.0) << " ticks/s (" << session_.build_id() << ")";
  if (s.have_firmware_status) {
    o << "; firmware stack used " << s.firmware.stack_used << " B, worst tick ";
    if (s.firmware.counter_hz > 0) {
      o << 1e6 * s.firmware.worst_tick / s.firmware.counter_hz << " µs";
    } else {
      o << s.firmware.worst_tick << " counts (counter rate not reported)";
    }
    o << ", overruns " << s.firmware.overruns << ", link errors "
      << s.firmware.link_errors << ", uart overruns " << s.firmware.uart_overruns;
  }
  return o.str();
}

}  // namespace wmm::pil
