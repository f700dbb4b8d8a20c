#pragma once
// What the firmware answered in a run with its supervisor (sitl, pil), as the simulator sees it:
// the tick's outputs (held when the firmware ran no tick), and the events it reported — state
// changes with their cause, and every ErrorReport — in order (docs/faults.md).
#include <optional>
#include <vector>

#include "wmm/fw/supervisor.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::pil {

class FirmwareTrace {
 public:
  // One tick's answer: the reports sent before the actuator frame, and the frame (none: the
  // firmware ran no tick, so the actuators keep the previous set-points, answered = false).
  sim::TickOutput on_tick(std::uint32_t tick, const std::vector<wire::ErrorReport>& reports,
                          const std::optional<wire::ActuatorFrame>& frame);
  std::vector<sim::FirmwareEvent> take_events();

 private:
  sim::TickOutput last_;
  std::uint8_t state_ = static_cast<std::uint8_t>(fw::State::boot);
  fw::Cause cause_ = fw::Cause::none;
  std::vector<sim::FirmwareEvent> events_;
};

// The tick's inputs as a sensor can deliver them: a seam error beyond the wire format (±0.25 m)
// saturates and is flagged invalid, as a tracker at the end of its range would.
sim::TickInput as_sensed(const sim::TickInput& in);

}  // namespace wmm::pil
