#pragma once
// SIL: the fixed-point control_core in-process, behind the simulator's backend interface.
#include "wmm/core/controller.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

class FixedBackend final : public ControllerBackend {
 public:
  explicit FixedBackend(const Scenario& sc);
  [[nodiscard]] std::string name() const override { return "fixed"; }
  TickOutput step(const TickInput& in) override;

 private:
  core::Controller controller_;
};

}  // namespace wmm::sim
