#include "wmm/sim/backends.hpp"

#include <map>
#include <stdexcept>

#include "wmm/sim/double_controller.hpp"
#ifdef WMM_SIM_HAVE_FIXED
#include "wmm/sim/fixed_backend.hpp"
#endif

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
    m["double"] = {"double-precision reference written from the spec",
                   [](const Scenario& sc) { return std::make_unique<DoubleController>(sc); }};
#ifdef WMM_SIM_HAVE_FIXED
    m["fixed"] = {"fixed-point control_core in-process (SIL)",
                  [](const Scenario& sc) { return std::make_unique<FixedBackend>(sc); }};
#endif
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
#ifdef WMM_SIM_HAVE_FIXED
  return "fixed";
#else
  return "double";
#endif
}

}  // namespace wmm::sim
