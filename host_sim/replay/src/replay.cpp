#include "wmm/replay/replay.hpp"

#include <cmath>
#include <stdexcept>

#include "wmm/core/controller.hpp"
#include "wmm/sim/quantize.hpp"

namespace wmm::replay {

const std::array<const char*, kFields> kFieldNames = {
    "theta1_dot", "theta2_dot", "theta3_dot", "v_P", "omega_P", "omega_rw", "omega_lw", "e4", "e5",
    "e6",         "L1_hat",     "L2_hat",     "L3_hat", "a1_hat", "a2_hat", "core_flags", "saturations"};

namespace {
constexpr std::array<int, kFields> kFrac = {26, 26, 26, 28, 26, 24, 24, 29, 29, 28, 29, 29, 29, 24, 24, 0, 0};
}

FieldWords fields_of(const wire::LogRecord& r) {
  return {r.theta_dot[0], r.theta_dot[1], r.theta_dot[2], r.v_P,     r.omega_P, r.omega_rw, r.omega_lw, r.e4, r.e5,
          r.e6,           r.links[0],     r.links[1],     r.links[2], r.a1,     r.a2,        r.core_flags, r.saturations};
}

FieldWords fields_of(const core::Outputs& o) {
  return {o.theta_dot[0].raw(), o.theta_dot[1].raw(), o.theta_dot[2].raw(), o.v_P.raw(),          o.omega_P.raw(),
          o.omega_rw.raw(),     o.omega_lw.raw(),     o.e4.raw(),           o.e5.raw(),           o.e6.raw(),
          o.used.links[0].raw(), o.used.links[1].raw(), o.used.links[2].raw(), o.used.a1.raw(), o.used.a2.raw(),
          o.flags,              o.saturations};
}

double field_value(std::size_t i, std::int64_t raw) { return std::ldexp(static_cast<double>(raw), -kFrac.at(i)); }

std::string describe(const LogGap& g) {
  const auto range = [](std::uint32_t a, std::uint32_t b) { return a == b ? std::to_string(a) : std::to_string(a) + ".." + std::to_string(b); };
  std::string s;
  if (g.frames == 0) {  // every frame arrived: the writer had no record for these ticks
    s = "no record for tick" + std::string(g.first_tick == g.last_tick ? " " : "s ") + range(g.first_tick, g.last_tick) +
        " (no frame lost: the firmware did not run them)";
  } else {
    s = "missing seq " + range(g.first_seq, g.last_seq) + " (" + std::to_string(g.frames) + (g.frames == 1 ? " frame lost)" : " frames lost)");
    if (g.ticks_known) s += ", tick" + std::string(g.first_tick == g.last_tick ? " " : "s ") + range(g.first_tick, g.last_tick);
  }
  return s + ", before byte offset " + std::to_string(g.offset);
}

std::string field_list(std::uint32_t mask) {
  std::string s;
  for (std::size_t i = 0; i < kFields; ++i) {
    if ((mask & (1u << i)) == 0u) continue;
    if (!s.empty()) s += ", ";
    s += kFieldNames[i];
  }
  return s;
}

ReplayResult run_replay(const LogContents& log, const ReplayOptions& opt) {
  ReplayResult res;
  std::size_t gi = 0;  // next gap
  for (const LogSegment& seg : log.segments) {
    core::Config cfg = seg.header.config;
    if (opt.modify) opt.modify(cfg);
    core::Controller ctl(cfg);
    if (ctl.config_error() != core::ConfigError::kOk && res.config_error.empty()) {
      res.config_error = std::string("the core refuses the configuration: field ") + core::config_field_name(ctl.config_error());
    }
    for (std::size_t k = seg.first_record; k < seg.first_record + seg.records; ++k) {
      while (gi < log.gaps.size() && log.gaps[gi].before_record < k) ++gi;
      if (gi < log.gaps.size() && log.gaps[gi].before_record == k && k != seg.first_record) {
        if (!opt.continue_across_gaps) {
          res.stopped_at_gap = true;
          res.gap_text = describe(log.gaps[gi]);
          return res;
        }
        if (res.gaps_crossed++ == 0) res.gap_text = describe(log.gaps[gi]);
      }
      const wire::LogRecord& r = log.records[k];
      if ((r.log_flags & wire::kLogCoreStepped) == 0u) continue;
      TickResult t;
      t.record = k;
      t.replayed = fields_of(ctl.step(wire::inputs_of(r)));
      const FieldWords logged = fields_of(r);
      for (std::size_t i = 0; i < kFields; ++i) {
        if (logged[i] != t.replayed[i]) {
          t.mismatch_mask |= 1u << i;
          ++res.field_mismatches[i];
        }
      }
      if (t.mismatch_mask != 0u) {
        if (!res.first_mismatch) res.first_mismatch = res.ticks.size();
        ++res.mismatched_ticks;
      }
      res.ticks.push_back(t);
    }
  }
  return res;
}

const char* const kSettingHelp =
    "NAME=VALUE in SI units; NAME one of k1..k6, gamma1..gamma3, gammaP1, gammaP2, "
    "L1, L2, L3 (initial link estimates, m), r (initial wheel radius, m; keeps b), b (initial half wheelbase, m), "
    "tau, v_n, lambda, lo, hi (pe law)";

void apply_setting(core::Config& c, const std::string& setting) {
  using namespace core;
  using sim::to_fixed;
  const auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set '" + setting + "': expected NAME=VALUE");
  const std::string name = setting.substr(0, eq), text = setting.substr(eq + 1);
  double v = 0;
  try {
    std::size_t used = 0;
    v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    throw std::invalid_argument("--set '" + setting + "': '" + text + "' is not a number");
  }
  const double a1 = sim::to_double(c.initial.a1), a2 = sim::to_double(c.initial.a2);
  const double r = 1.0 / a1, b = a2 / a1;
  if (name.size() == 2 && name[0] == 'k' && name[1] >= '1' && name[1] <= '4') {
    c.k14[static_cast<std::size_t>(name[1] - '1')] = to_fixed<Gain>(v, name);
  } else if (name == "k5") {
    c.k5 = to_fixed<CurvatureGain>(v, name);
  } else if (name == "k6") {
    c.k6 = to_fixed<AngleGain>(v, name);
  } else if (name.rfind("gamma", 0) == 0 && name.size() == 6 && name[5] >= '1' && name[5] <= '3') {
    c.gamma[static_cast<std::size_t>(name[5] - '1')] = to_fixed<Gamma>(v, name);
  } else if (name == "gammaP1" || name == "gammaP2") {
    c.gamma_p[name == "gammaP1" ? 0u : 1u] = to_fixed<GammaP>(v, name);
  } else if (name.size() == 2 && name[0] == 'L' && name[1] >= '1' && name[1] <= '3') {
    c.initial.links[static_cast<std::size_t>(name[1] - '1')] = to_fixed<Length>(v, name);
  } else if (name == "r") {
    c.initial.a1 = to_fixed<InvLength>(1.0 / v, "1/r");
    c.initial.a2 = to_fixed<Ratio>(b / v, "b/r");
  } else if (name == "b") {
    c.initial.a2 = to_fixed<Ratio>(v / r, "b/r");
  } else if (name == "tau") {
    c.pe.tau = to_fixed<TimeConstant>(v, name);
  } else if (name == "v_n") {
    c.pe.v_n = to_fixed<Speed>(v, name);
  } else if (name == "lambda") {
    c.pe.lambda = to_fixed<Gain>(v, name);
  } else if (name == "lo") {
    c.pe.lo = to_fixed<Bound>(v, name);
  } else if (name == "hi") {
    c.pe.hi = to_fixed<Bound>(v, name);
  } else {
    throw std::invalid_argument("--set '" + setting + "': unknown name '" + name + "' (" + kSettingHelp + ")");
  }
}

}  // namespace wmm::replay
