#include "wmm/sim/backends.hpp"

#include <map>
#include <stdexcept>

#include "wmm/sim/double_controller.hpp"
#include "wmm/sim/fixed_backend.hpp"

namespace wmm::sim {
namespace {

struct Entry {
  std::string description;
  BackendFactory make;
};

// Function-local so that registrations from static initialisers elsewhere find it built.
std::map<std::string, Entry>& registry() {
  static std::map<std::string, Entry> r = [] {
    std::map<std::string, Entry> m;
    m["double"] = {"double-precision reference written from docs/control-law.md",
                   [](const Scenario& sc) -> std::unique_ptr<ControllerBackend> {
                     // The reference computes the paper's law: no robustness options.
                     if (sc.robustness.any()) {
                       throw std::invalid_argument("the double reference has no robustness options (" + sc.robot_file +
                                                   " turns some on); use --controller fixed");
                     }
                     return std::make_unique<DoubleController>(sc);
                   }};
    m["fixed"] = {"fixed-point control_core in-process (SIL)",
                  [](const Scenario& sc) { return std::make_unique<FixedBackend>(sc); }};
    return m;
  }();
  return r;
}

}  // namespace

void register_backend(const std::string& name, const std::string& description, BackendFactory make) {
  registry()[name] = {description, std::move(make)};
}

std::unique_ptr<ControllerBackend> make_backend(const std::string& name, const Scenario& sc) {
  const auto it = registry().find(name);
  if (it == registry().end()) {
    std::string known;
    for (const auto& [n, e] : registry()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown controller \"" + name + "\" (known: " + known + ")");
  }
  return it->second.make(sc);
}

std::vector<BackendInfo> backends() {
  std::vector<BackendInfo> out;
  for (const auto& [n, e] : registry()) out.push_back({n, e.description});
  return out;
}

std::string default_backend() {
  return "fixed";
}

}  // namespace wmm::sim
