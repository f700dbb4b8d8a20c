#pragma once
// Software in the loop with the firmware: wmm_qemu's lockstep node (fw::LockstepNode, the same
// main loop, supervisor, control app, tick monitor, link checks and event reports) compiled for
// the host with SITL's roles (the plant receives the actuator commands, wmm/pil/sitl_roles.hpp),
// behind an in-memory serial link that carries the real wire frames. What PIL runs under QEMU,
// in-process and at host speed, so that faults (docs/faults.md) can be injected anywhere: sensor
// validity, the reference, a tick's duration, a corrupted or lost frame.
#include <memory>
#include <string>
#include <vector>

#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::pil {

class SitlBackend final : public sim::ControllerBackend {
 public:
  explicit SitlBackend(const sim::Scenario& sc);
  ~SitlBackend() override;
  SitlBackend(const SitlBackend&) = delete;
  SitlBackend& operator=(const SitlBackend&) = delete;

  [[nodiscard]] std::string name() const override { return "sitl"; }
  sim::TickOutput step(const sim::TickInput& in) override;
  [[nodiscard]] std::string build_id() const override { return "wmm-sim sitl (wmm_qemu's lockstep node)"; }
  [[nodiscard]] bool has_supervisor() const override { return true; }
  std::vector<sim::FirmwareEvent> take_events() override;
  [[nodiscard]] std::optional<wire::LogRecord> log_record() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wmm::pil
