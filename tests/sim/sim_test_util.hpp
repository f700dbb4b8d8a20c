#pragma once
// Shared helpers of the simulator tests: repo scenarios, scratch folders, running wmm-sim.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "wmm/sim/scenario.hpp"

namespace wmm::sim::test {

inline std::string scenario_path(const std::string& name) { return std::string(WMM_SCENARIO_DIR) + "/" + name + ".json"; }

inline Scenario repo_scenario(const std::string& name) { return load_scenario(scenario_path(name)); }

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty scratch folder for one test.
inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(WMM_TEST_TMP) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// Runs wmm-sim with `args`; returns its exit status, stdout+stderr in `output`.
inline int run_wmm_sim(const std::string& args, std::string& output, const std::filesystem::path& dir) {
  const auto log = dir / "wmm-sim.log";
  const std::string cmd = std::string(WMM_SIM_EXE) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  output = read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace wmm::sim::test
