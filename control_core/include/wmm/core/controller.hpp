#pragma once
// The control tick of docs/control-law.md §4, in fixed point.
// Plain structs in, plain structs out; nothing here knows about hardware, files or clocks.
// The data types (Config, Inputs, Outputs, Estimates, Flag) live in interface.hpp.
#include <array>
#include <cstdint>

#include "wmm/core/interface.hpp"
#include "wmm/core/laws.hpp"
#include "wmm/core/pe_identifier.hpp"

namespace wmm::core {

// The adaptive controller: fixed-size state, no heap; step() is one control tick.
// An invalid Config (see validate()) makes step() return zero set-points flagged
// kFlagConfigInvalid; config_error() says which field.
class Controller {
 public:
  explicit Controller(const Config& config);
  void reset();                       // estimates back to config.initial, filters cleared
  Outputs step(const Inputs& inputs);  // outputs of this tick, then the adaptation update
  [[nodiscard]] const Estimates& estimates() const;
  [[nodiscard]] const Config& config() const;
  [[nodiscard]] ConfigError config_error() const { return config_error_; }
  // Ticks on which the pe projection clipped ρ̂ or κ̂ since reset().
  [[nodiscard]] std::uint32_t pe_projections() const { return pe_.projections(); }
  // α = 1 − exp(−λT) of the pe filter as computed at construction.
  [[nodiscard]] FilterGain pe_filter_gain() const { return pe_.alpha(); }

 private:
  Config config_;
  ConfigError config_error_ = ConfigError::kOk;
  DerivedGains gains_{};
  std::uint32_t construction_saturations_ = 0;  // deriving constants saturated (reported on every tick)
  Estimates estimates_{};  // rounded from the accumulators below after each update
  std::array<LinkAccumulator, 3> link_acc_{};
  WheelAccumulator wheel_acc_{};
  PeIdentifier pe_{};
};

}  // namespace wmm::core
