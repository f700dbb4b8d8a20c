#include "wmm/pil/fault_events.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wmm/pil/backend.hpp"
#include "wmm/pil/session.hpp"
#include "wmm/sim/core_config.hpp"

namespace wmm::pil {

sim::TickOutput FirmwareTrace::on_tick(std::uint32_t tick, const std::vector<wire::ErrorReport>& reports,
                                       const std::optional<wire::ActuatorFrame>& frame) {
  for (const wire::ErrorReport& e : reports) {
    if (e.code == wire::ErrorCode::fault) cause_ = static_cast<fw::Cause>(e.detail);
    events_.push_back({tick, "error " + describe(e)});
  }
  if (!frame) {
    sim::TickOutput held = last_;
    held.answered = false;
    events_.push_back({tick, "no actuator frame"});
    return held;
  }
  const wire::ActuatorFrame& f = *frame;
  if (f.state != state_) {
    const auto s = static_cast<fw::State>(f.state);
    std::string what = std::string("state ") + fw::to_string(s);
    if (s == fw::State::safe_stop || s == fw::State::fault) what += std::string(" (") + fw::to_string(cause_) + ")";
    events_.push_back({f.tick, what});
    state_ = f.state;
  }
  sim::TickOutput out = sim::to_tick_output(to_outputs(f));
  if (f.state != static_cast<std::uint8_t>(fw::State::tracking)) {
    // The core did not run: its estimates are unchanged (the frame carries zeros).
    out.L_hat = last_.L_hat;
    out.r_hat = last_.r_hat;
    out.b_hat = last_.b_hat;
    out.e4 = last_.e4;
    out.e5 = last_.e5;
    out.e6 = last_.e6;
  }
  out.fw_state = f.state;
  out.fw_flags = f.fw_flags;
  last_ = out;
  return out;
}

std::vector<sim::FirmwareEvent> FirmwareTrace::take_events() {
  std::vector<sim::FirmwareEvent> e;
  e.swap(events_);
  return e;
}

sim::TickInput as_sensed(const sim::TickInput& in) {
  sim::TickInput seen = in;
  constexpr double kWireSeamMax = 0.2499;  // core::SeamError spans ±0.25 m
  if (std::abs(seen.e1) > kWireSeamMax || std::abs(seen.e2) > kWireSeamMax) {
    seen.e1 = std::clamp(seen.e1, -kWireSeamMax, kWireSeamMax);
    seen.e2 = std::clamp(seen.e2, -kWireSeamMax, kWireSeamMax);
    seen.valid = static_cast<std::uint8_t>(seen.valid & ~wire::kValidSeam);
  }
  return seen;
}

}  // namespace wmm::pil
