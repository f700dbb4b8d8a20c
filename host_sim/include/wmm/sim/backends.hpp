#pragma once
// Registry of controller backends by name, so `wmm-sim run --controller NAME` (and tests)
// can make any of them. Built in: "double" (the reference) and, when the core is built,
// "fixed" (SIL). Another backend (PIL under host_sim/pil) registers itself like this, in a
// source file compiled INTO the wmm-sim executable (target_sources(wmm-sim PRIVATE ...), so
// the linker keeps the static initialiser):
//
//   namespace { const bool registered = (wmm::sim::register_backend("pil", "firmware under QEMU",
//       [](const wmm::sim::Scenario& sc) { return std::make_unique<PilBackend>(sc); }), true); }
//
// Extra command-line options for `run` (e.g. --pil, --qemu PATH) go through
// register_run_options() in wmm/sim/cli.hpp.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wmm/sim/backend.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

using BackendFactory = std::function<std::unique_ptr<ControllerBackend>(const Scenario&)>;

struct BackendInfo {
  std::string name, description;
};

// Adds (or replaces) a backend.
void register_backend(const std::string& name, const std::string& description, BackendFactory make);

// Throws std::invalid_argument naming the known backends when `name` is not one of them.
[[nodiscard]] std::unique_ptr<ControllerBackend> make_backend(const std::string& name, const Scenario& sc);

[[nodiscard]] std::vector<BackendInfo> backends();

// "fixed" when the fixed-point core is built in, otherwise "double".
[[nodiscard]] std::string default_backend();

}  // namespace wmm::sim
