#pragma once
// A closed-loop run of a fault scenario with the firmware's lockstep node (sitl backend), kept
// tick by tick for the fault table's checks (docs/faults.md).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "wmm/core/interface.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/pil/sitl_backend.hpp"
#include "wmm/sim/runner.hpp"
#include "wmm/sim/scenario.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::faults_test {

struct Tick {
  fw::State state = fw::State::boot;
  std::uint32_t fw_flags = 0, core_flags = 0, saturations = 0;
  bool answered = true;
  std::array<double, 3> theta_dot{};
  double omega_rw = 0, omega_lw = 0;
  double e1 = 0, e2 = 0;  // true seam error (trace)
  std::array<double, 3> L_hat{};
  double r_hat = 0, b_hat = 0;
  std::array<double, 3> theta{};
};

struct FaultRun {
  std::vector<Tick> ticks;
  sim::Summary summary;
};

// The paper scenario (scenarios/paper-straight.json) as wmm-scenario/2, `duration` long.
inline nlohmann::json paper(double duration = 20.0) {
  std::ifstream in(std::string(WMM_SOURCE_DIR) + "/scenarios/paper-straight.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["schema"] = "wmm-scenario/2";
  j["duration_s"] = duration;
  return j;
}

// The paper scenario with the wheel motor and encoder model (inner PI on 2000-count encoders).
inline nlohmann::json paper_with_wheels(double duration = 20.0) {
  nlohmann::json j = paper(duration);
  j["models"] = {{"wheels", {{"time_constant_s", 0.02}, {"encoder_counts_per_rev", 2000}}}};
  return j;
}

inline FaultRun run(const nlohmann::json& scenario) {
  const sim::Scenario sc = sim::parse_scenario(scenario.dump(), "fault-test");
  pil::SitlBackend backend(sc);
  FaultRun r;
  sim::RunOptions o;
  o.on_tick = [&r](const sim::TickInput&, const sim::TickOutput& out) {
    Tick t;
    t.state = static_cast<fw::State>(out.fw_state);
    t.fw_flags = out.fw_flags;
    t.core_flags = out.flags;
    t.saturations = out.raw ? out.raw->saturations : 0u;
    t.answered = out.answered;
    t.theta_dot = out.theta_dot;
    t.omega_rw = out.omega_rw;
    t.omega_lw = out.omega_lw;
    t.L_hat = out.L_hat;
    t.r_hat = out.r_hat;
    t.b_hat = out.b_hat;
    r.ticks.push_back(t);
  };
  o.on_row = [&r](const sim::TraceRow& row) {
    Tick& t = r.ticks.back();
    t.e1 = row.e[0];
    t.e2 = row.e[1];
    t.theta = row.theta;
  };
  r.summary = sim::run(sc, backend, o);
  return r;
}

inline std::size_t tick_of(double t, double period = 0.01) { return static_cast<std::size_t>(std::llround(t / period)); }

// First tick at or after `from` in state s.
inline std::optional<std::size_t> first_in(const FaultRun& r, fw::State s, std::size_t from = 0) {
  for (std::size_t k = from; k < r.ticks.size(); ++k) {
    if (r.ticks[k].state == s) return k;
  }
  return std::nullopt;
}

inline bool has_event(const FaultRun& r, std::size_t tick, const std::string& text) {
  for (const sim::FirmwareEvent& e : r.summary.events) {
    if (e.tick == tick && e.what.find(text) != std::string::npos) return true;
  }
  return false;
}

inline std::string events(const FaultRun& r) {
  std::ostringstream o;
  for (const sim::FirmwareEvent& e : r.summary.events) o << "\n  tick " << e.tick << ": " << e.what;
  return o.str();
}

// Every tick tracked, and the torch was on.
inline void expect_tracking_throughout(const FaultRun& r) {
  for (std::size_t k = 0; k < r.ticks.size(); ++k) {
    ASSERT_EQ(r.ticks[k].state, fw::State::tracking) << "tick " << k << events(r);
    ASSERT_NE(r.ticks[k].fw_flags & wire::kFwTorchOn, 0u) << "tick " << k;
  }
}

// From tick k0 to the end: state s, wheels braked, servos holding, zero set-points, torch off;
// the node reported the move (ErrorReport fault with the cause, and the state change) at k0.
inline void expect_stopped_from(const FaultRun& r, std::size_t k0, fw::State s, fw::Cause cause) {
  ASSERT_LT(k0, r.ticks.size());
  for (std::size_t k = k0; k < r.ticks.size(); ++k) {
    const Tick& t = r.ticks[k];
    if (!t.answered) continue;
    ASSERT_EQ(t.state, s) << "tick " << k << events(r);
    ASSERT_EQ(t.fw_flags & (wire::kFwWheelsBraked | wire::kFwServosHolding),
              wire::kFwWheelsBraked | wire::kFwServosHolding) << "tick " << k;
    ASSERT_EQ(t.fw_flags & wire::kFwTorchOn, 0u) << "tick " << k;
    for (double v : t.theta_dot) ASSERT_EQ(v, 0.0) << "tick " << k;
    ASSERT_EQ(t.omega_rw, 0.0) << "tick " << k;
    ASSERT_EQ(t.omega_lw, 0.0) << "tick " << k;
  }
  const std::string state_text = std::string("state ") + fw::to_string(s) + " (" + fw::to_string(cause) + ")";
  EXPECT_TRUE(has_event(r, k0, state_text)) << "no '" << state_text << "' at tick " << k0 << events(r);
  const std::string report_text = std::string("error supervisor stop (cause ") + fw::to_string(cause) + ")";
  EXPECT_TRUE(has_event(r, k0, report_text)) << "no '" << report_text << "' (ErrorReport fault) at tick " << k0 << events(r);
  EXPECT_EQ(r.summary.final_state, static_cast<std::uint8_t>(s));
}

// The core never saturates without saying so: a tick with a saturation count carries the flag.
inline void expect_no_silent_saturation(const FaultRun& r) {
  for (std::size_t k = 0; k < r.ticks.size(); ++k) {
    if (r.ticks[k].saturations != 0u) {
      ASSERT_NE(r.ticks[k].core_flags & core::kFlagSaturated, 0u) << "tick " << k;
    }
  }
}

inline double max_abs_seam_error(const FaultRun& r, std::size_t from, std::size_t to) {
  double m = 0;
  for (std::size_t k = from; k < to && k < r.ticks.size(); ++k) {
    m = std::max({m, std::abs(r.ticks[k].e1), std::abs(r.ticks[k].e2)});
  }
  return m;
}

}  // namespace wmm::faults_test
