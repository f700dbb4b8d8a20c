#include "wmm/pil/backend.hpp"

#include <cstdio>
#include <sstream>

#include "wmm/sim/core_config.hpp"

#ifndef PIL_DEFAULT_FIRMWARE
#define PIL_DEFAULT_FIRMWARE ""
#endif

namespace wmm::pil {

std::string default_firmware() { return PIL_DEFAULT_FIRMWARE; }

wire::SensorFrame to_sensor_frame(std::uint32_t tick, const core::Inputs& in) {
  wire::SensorFrame f;
  f.tick = tick;
  for (std::size_t i = 0; i < 3; ++i) f.theta[i] = in.theta[i].raw();
  f.e1 = in.e1.raw();
  f.e2 = in.e2.raw();
  f.e3 = in.e3.raw();
  f.v_R = in.v_R.raw();
  f.omega_R = in.omega_R.raw();
  // The ideal plant has no encoders to read; counts stay 0 and are declared current.
  f.valid = wire::kValidAll;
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
PilBackend::PilBackend(const sim::Scenario& sc, const Options& options) : session_(sim::core_config(sc), options) {}
PilBackend::~PilBackend() = default;

sim::TickOutput PilBackend::step(const sim::TickInput& in) {
  const wire::ActuatorFrame f = session_.step(to_sensor_frame(in.tick, sim::quantize_inputs(in)));
  sim::TickOutput out = sim::to_tick_output(to_outputs(f));
  out.fw_state = f.state;
  out.fw_flags = f.fw_flags;
  return out;
}

std::string PilBackend::report() const {
  const Stats& s = session_.stats();
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "pil: " << s.ticks << " ticks in " << s.wall_seconds << " s = "
    << (s.wall_seconds > 0 ? s.ticks / s.wall_seconds : 0.0) << " ticks/s (" << session_.build_id() << ")";
  if (s.have_firmware_status) {
    o << "; firmware stack used " << s.firmware.stack_used << " B, worst tick " << s.firmware.worst_tick
      << " counts of " << s.firmware.counter_hz << " Hz, overruns " << s.firmware.overruns << ", link errors "
      << s.firmware.link_errors << ", uart overruns " << s.firmware.uart_overruns;
  }
  return o.str();
}

}  // namespace wmm::pil
