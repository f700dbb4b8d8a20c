#pragma once
// The `sweep`, `sweep-merge` and `sweep-info` sub-commands of wmm-sim.
#include <functional>

#include <CLI/CLI.hpp>

namespace wmm::sim {

// Adds the three sub-commands to `app`; after parsing, the returned function runs the one chosen and
// returns its exit status, or -1 when none was chosen. Errors are thrown.
[[nodiscard]] std::function<int()> add_sweep_commands(CLI::App& app);

}  // namespace wmm::sim
