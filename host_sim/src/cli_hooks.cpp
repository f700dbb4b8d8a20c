#include <vector>

#include "wmm/sim/cli.hpp"

namespace wmm::sim {
namespace {
std::vector<RunOptionsHook>& hooks() {
  static std::vector<RunOptionsHook> h;
  return h;
}
}  // namespace

void register_run_options(RunOptionsHook hook) { hooks().push_back(std::move(hook)); }

void apply_run_option_hooks(CLI::App& run, std::string& controller) {
  for (const auto& h : hooks()) h(run, controller);
}

}  // namespace wmm::sim
