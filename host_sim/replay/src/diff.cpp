#include "wmm/replay/diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/quantize.hpp"
#include "wmm/sim/runner.hpp"

namespace wmm::replay {

const char* law_name(core::WheelLaw l) {
  switch (l) {
    case core::WheelLaw::paper: return "paper";
    case core::WheelLaw::pe: return "pe";
    case core::WheelLaw::frozen: return "frozen";
  }
  return "?";
}

const char* source_name(wire::LogSource s) {
  switch (s) {
    case wire::LogSource::board: return "board";
    case wire::LogSource::qemu: return "qemu";
    case wire::LogSource::host_sim: return "host simulator";
    case wire::LogSource::pil_host: return "PIL run (host side)";
  }
  return "?";
}

std::string build_of(const wire::LogHeader& h) { return std::string(h.build_id.data(), strnlen(h.build_id.data(), h.build_id.size())); }

double period_of(const LogContents& c, std::size_t record) {
  for (auto it = c.segments.rbegin(); it != c.segments.rend(); ++it) {
    if (it->first_record <= record) return sim::to_double(it->header.config.period);
  }
  return 0.01;
}

namespace {

std::string number(double v, int precision) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

// The fewest significant digits (at least 6) that print A and B differently when they differ.
void set_texts(ConfigKey& k) {
  int p = 6;
  while (p < 17 && k.differs && number(k.a, p) == number(k.b, p)) ++p;
  k.text_a = number(k.a, p);
  k.text_b = number(k.b, p);
}

class KeyList {
 public:
  template <class F>
  void fixed(const std::string& key, const std::string& name, const std::string& unit, F a, F b) {
    ConfigKey k;
    k.key = key;
    k.name = name;
    k.unit = unit;
    k.a = sim::to_double(a);
    k.b = sim::to_double(b);
    k.differs = a.raw() != b.raw();
    set_texts(k);
    keys.push_back(k);
  }
  void derived(const std::string& key, const std::string& name, const std::string& unit, double a, double b, bool differs) {
    ConfigKey k;
    k.key = key;
    k.name = name;
    k.unit = unit;
    k.a = a;
    k.b = b;
    k.differs = differs;
    set_texts(k);
    keys.push_back(k);
  }
  void flag(const std::string& key, const std::string& name, bool a, bool b) {
    ConfigKey k;
    k.key = key;
    k.name = name;
    k.a = a ? 1 : 0;
    k.b = b ? 1 : 0;
    k.numeric = false;
    k.differs = a != b;
    k.text_a = a ? "true" : "false";
    k.text_b = b ? "true" : "false";
    keys.push_back(k);
  }
  std::vector<ConfigKey> keys;
};

std::string idx(const char* base, std::size_t i) { return std::string(base) + "[" + std::to_string(i) + "]"; }

}  // namespace

std::vector<ConfigKey> config_keys(const core::Config& a, const core::Config& b) {
  KeyList l;
  l.fixed("control_period_s", "control_period_s", "s", a.period, b.period);
  for (std::size_t i = 0; i < 4; ++i) l.fixed(idx("gains.k", i), "k" + std::to_string(i + 1), "1/s", a.k14[i], b.k14[i]);
  l.fixed("gains.k[4]", "k5", "rad/m²", a.k5, b.k5);
  l.fixed("gains.k[5]", "k6", "rad/s", a.k6, b.k6);
  for (std::size_t i = 0; i < 3; ++i) {
    l.fixed(idx("adaptation.gamma", i), "gamma" + std::to_string(i + 1), "", a.gamma[i], b.gamma[i]);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    l.fixed(idx("adaptation.gamma_p", i), "gamma_p" + std::to_string(i + 1), "", a.gamma_p[i], b.gamma_p[i]);
  }
  {
    ConfigKey k;
    k.key = "adaptation.wheel_law";
    k.name = "wheel_law";
    k.numeric = false;
    k.differs = a.wheel_law != b.wheel_law;
    k.text_a = law_name(a.wheel_law);
    k.text_b = law_name(b.wheel_law);
    l.keys.push_back(k);
  }
  l.fixed("adaptation.pe.tau_s", "tau_s", "s", a.pe.tau, b.pe.tau);
  l.fixed("adaptation.pe.v_n_mps", "v_n_mps", "m/s", a.pe.v_n, b.pe.v_n);
  l.fixed("adaptation.pe.lambda_per_s", "lambda_per_s", "1/s", a.pe.lambda, b.pe.lambda);
  l.fixed("adaptation.pe.bounds[0]", "pe_lower", "", a.pe.lo, b.pe.lo);
  l.fixed("adaptation.pe.bounds[1]", "pe_upper", "", a.pe.hi, b.pe.hi);
  for (std::size_t i = 0; i < 3; ++i) {
    l.fixed(idx("estimates.link_lengths_m", i), "L" + std::to_string(i + 1) + "_hat0", "m", a.initial.links[i],
            b.initial.links[i]);
  }
  const double a1a = sim::to_double(a.initial.a1), a1b = sim::to_double(b.initial.a1);
  const double a2a = sim::to_double(a.initial.a2), a2b = sim::to_double(b.initial.a2);
  l.derived("estimates.wheel_radius_m", "r_hat0", "m", a1a != 0 ? 1 / a1a : 0.0, a1b != 0 ? 1 / a1b : 0.0,
            a.initial.a1.raw() != b.initial.a1.raw());
  // b̂ = â2/â1: a file that changes r̂ alone changes both words, and b̂ only by the rounding of â2
  // (at most one LSB of â2, 2^-24·r̂): b̂ differs when it moves by more than that.
  const double ba = a1a != 0 ? a2a / a1a : 0.0, bb = a1b != 0 ? a2b / a1b : 0.0;
  const double b_lsb = std::ldexp(1.0, -24) * std::max(a1a != 0 ? 1 / a1a : 0.0, a1b != 0 ? 1 / a1b : 0.0);
  l.derived("estimates.half_wheelbase_m", "b_hat0", "m", ba, bb,
            a.initial.a2.raw() != b.initial.a2.raw() && std::fabs(bb - ba) > b_lsb);
  const core::Robustness &ra = a.robustness, &rb = b.robustness;
  l.flag("robustness.project_links", "project_links", ra.project_links, rb.project_links);
  l.fixed("robustness.link_bounds_m[0]", "link_min", "m", ra.link_min, rb.link_min);
  l.fixed("robustness.link_bounds_m[1]", "link_max", "m", ra.link_max, rb.link_max);
  l.flag("robustness.singularity_guard", "singularity_guard", ra.singularity_guard, rb.singularity_guard);
  l.fixed("robustness.sin_theta2_min", "sin_theta2_min", "", ra.sin_theta2_min, rb.sin_theta2_min);
  l.flag("robustness.limit_joint_rates", "limit_joint_rates", ra.limit_joint_rates, rb.limit_joint_rates);
  l.fixed("robustness.joint_rate_max_rad_s", "joint_rate_max_rad_s", "rad/s", ra.joint_rate_max, rb.joint_rate_max);
  l.flag("robustness.limit_wheel_rates", "limit_wheel_rates", ra.limit_wheel_rates, rb.limit_wheel_rates);
  l.fixed("robustness.wheel_rate_max_rad_s", "wheel_rate_max_rad_s", "rad/s", ra.wheel_rate_max, rb.wheel_rate_max);
  return l.keys;
}

namespace {

// T as the robot or scenario file gave it: the shortest decimal that quantises to the logged
// Period word (0.01, not 0.0099999997765), so that tick times and the settling time come out as
// the simulator's summary reports them (sim::report_time).
double nominal_period(core::Period p) {
  const double exact = sim::to_double(p);
  for (int digits = 1; digits <= 17; ++digits) {
    const double d = std::strtod(number(exact, digits).c_str(), nullptr);
    if (std::llround(std::ldexp(d, 30)) == p.raw()) return d;
  }
  return exact;
}

double nominal_period_of(const LogContents& c, std::size_t record) {
  for (auto it = c.segments.rbegin(); it != c.segments.rend(); ++it) {
    if (it->first_record <= record) return nominal_period(it->header.config.period);
  }
  return 0.01;
}

std::array<double, 3> seam_errors(const wire::LogRecord& r) {
  return {std::ldexp(static_cast<double>(r.e1), -33), std::ldexp(static_cast<double>(r.e2), -33),
          std::ldexp(static_cast<double>(r.e3), -28)};
}

std::size_t state_index(std::uint8_t s) { return s < kStates - 1 ? s : kStates - 1; }

const char* state_label(std::size_t i) { return i < kStates - 1 ? wire::state_name(static_cast<std::uint8_t>(i)) : "unknown"; }

}  // namespace

LogFigures log_figures(const LogContents& c) {
  LogFigures f;
  if (!c.segments.empty()) {
    const auto& h = c.segments.back().header;
    f.build = build_of(h);
    f.source = h.source;
    f.period = nominal_period(h.config.period);
  }
  f.segments = c.segments.size();
  f.ticks = c.records.size();
  f.gaps = c.gaps.size();
  for (const auto& g : c.gaps) f.missing_frames += g.frames;
  f.frame_errors = c.frame_errors;
  if (c.records.empty()) return f;
  f.first_tick = c.records.front().tick;
  f.last_tick = c.records.back().tick;
  f.duration = sim::report_time(f.last_tick - f.first_tick, nominal_period_of(c, c.records.size() - 1));
  sim::SettlingClock settling;
  const std::size_t n = c.records.size();
  const std::size_t steady_from = n - (n + 9) / 10;
  std::uint8_t last_state = 0xFF;
  const wire::LogRecord* last_stepped = nullptr;
  for (std::size_t k = 0; k < n; ++k) {
    const wire::LogRecord& r = c.records[k];
    const auto e = seam_errors(r);
    settling.add(r.tick, nominal_period_of(c, k), e[0], e[1], e[2]);
    for (std::size_t i = 0; i < 3; ++i) {
      f.max_abs[i] = std::max(f.max_abs[i], std::fabs(e[i]));
      if (k >= steady_from) f.steady[i] = std::max(f.steady[i], std::fabs(e[i]));
      f.final[i] = e[i];
    }
    if (r.state != last_state) {
      f.events.push_back({r.tick, last_state, r.state});
      last_state = r.state;
    }
    ++f.state_ticks[state_index(r.state)];
    if ((r.log_flags & wire::kLogCoreStepped) != 0) last_stepped = &r;
  }
  f.settling_time = settling.time();
  const wire::LogRecord& est = last_stepped != nullptr ? *last_stepped : c.records.back();
  for (std::size_t i = 0; i < 3; ++i) f.L_hat[i] = std::ldexp(static_cast<double>(est.links[i]), -29);
  const double a1 = std::ldexp(static_cast<double>(est.a1), -24), a2 = std::ldexp(static_cast<double>(est.a2), -24);
  f.r_hat = a1 != 0 ? 1.0 / a1 : 0.0;
  f.b_hat = a1 != 0 ? a2 / a1 : 0.0;
  return f;
}

namespace {

// One row of the side-by-side table: a label, A, B and B−A.
struct Row {
  std::string label, a, b, d;
};

std::string fmt(double v, int prec = 6) { return number(v, prec); }

void numeric_row(std::vector<Row>& rows, const std::string& label, double a, double b, int prec = 6) {
  rows.push_back({label, fmt(a, prec), fmt(b, prec), fmt(b - a, prec)});
}

void print_rows(std::ostream& o, const std::vector<Row>& rows, const char* h0, const char* h1, const char* h2, const char* h3) {
  std::size_t w0 = std::strlen(h0), w1 = std::strlen(h1), w2 = std::strlen(h2);
  for (const auto& r : rows) {
    w0 = std::max(w0, r.label.size());
    w1 = std::max(w1, r.a.size());
    w2 = std::max(w2, r.b.size());
  }
  auto pad = [](const std::string& s, std::size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  o << "  " << pad(h0, w0) << "  " << pad(h1, w1) << "  " << pad(h2, w2) << "  " << h3 << "\n";
  for (const auto& r : rows) {
    std::string line = "  " + pad(r.label, w0) + "  " + pad(r.a, w1) + "  " + pad(r.b, w2) + "  " + r.d;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    o << line << "\n";
  }
}

std::string settling_text(const std::optional<double>& s) { return s ? fmt(*s) : "not settled"; }

std::string events_text(const LogFigures& f) {
  std::string s;
  for (std::size_t i = 0; i < f.events.size(); ++i) {
    const StateChange& e = f.events[i];
    if (i == 20) {
      s += ", ... " + std::to_string(f.events.size() - 20) + " more";
      break;
    }
    s += (i ? ", " : "") + std::string("tick ") + std::to_string(e.tick) + " " +
         (e.from == 0xFF ? std::string("(start)") : wire::state_name(e.from)) + "->" + wire::state_name(e.to);
  }
  return s.empty() ? "none" : s;
}

}  // namespace

namespace {

void need_header(const std::string& name, const LogContents& c) {
  if (c.segments.empty()) throw std::invalid_argument(name + ": no log header (not a flight-recorder log?)");
}

}  // namespace

std::string diff_text(const std::string& name_a, const LogContents& a, const std::string& name_b, const LogContents& b) {
  need_header(name_a, a);
  need_header(name_b, b);
  std::ostringstream o;
  const LogFigures fa = log_figures(a), fb = log_figures(b);
  o << "A: " << name_a << ": " << source_name(fa.source) << ", build \"" << fa.build << "\", " << fa.segments << " segment(s)\n";
  o << "B: " << name_b << ": " << source_name(fb.source) << ", build \"" << fb.build << "\", " << fb.segments << " segment(s)\n";
  const auto keys = config_keys(a.segments.back().header.config, b.segments.back().header.config);
  std::vector<Row> rows;
  for (const auto& k : keys) {
    if (!k.differs) continue;
    const std::string label = k.name + " (" + k.key + (k.unit.empty() ? "" : ", " + k.unit) + ")";
    rows.push_back({label, k.text_a, k.text_b, k.numeric ? fmt(k.b - k.a) : ""});
  }
  const std::string which = fa.segments > 1 || fb.segments > 1 ? " (each log's last segment)" : "";
  if (rows.empty()) {
    o << "configuration: configurations identical (all " << keys.size() << " keys of the core Config" << which << ")\n";
  } else {
    o << "configuration: " << rows.size() << " of " << keys.size() << " keys differ" << which << ":\n";
    print_rows(o, rows, "key", "A", "B", "B-A");
  }
  rows.clear();
  const auto count = [](std::size_t v) { return std::to_string(v); };
  const auto count_row = [&](const std::string& label, std::size_t x, std::size_t y) {
    rows.push_back({label, count(x), count(y), std::to_string(static_cast<long long>(y) - static_cast<long long>(x))});
  };
  count_row("ticks (records)", fa.ticks, fb.ticks);
  numeric_row(rows, "duration [s]", fa.duration, fb.duration);
  numeric_row(rows, "control_period_s [s]", fa.period, fb.period);
  count_row("gaps", fa.gaps, fb.gaps);
  count_row("frame errors", fa.frame_errors, fb.frame_errors);
  {
    Row r{"settling time [s]", settling_text(fa.settling_time), settling_text(fb.settling_time), ""};
    if (fa.settling_time && fb.settling_time) r.d = fmt(*fb.settling_time - *fa.settling_time);
    rows.push_back(r);
  }
  static const char* names[3] = {"e1", "e2", "e3"};
  static const char* units[3] = {"mm", "mm", "mrad"};
  for (std::size_t i = 0; i < 3; ++i) {
    numeric_row(rows, std::string("max |") + names[i] + "| [" + units[i] + "]", fa.max_abs[i] * 1e3, fb.max_abs[i] * 1e3);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    numeric_row(rows, std::string("steady |") + names[i] + "| [" + units[i] + "]", fa.steady[i] * 1e3, fb.steady[i] * 1e3);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    numeric_row(rows, std::string("final ") + names[i] + " [" + units[i] + "]", fa.final[i] * 1e3, fb.final[i] * 1e3);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    numeric_row(rows, "final L" + std::to_string(i + 1) + "_hat [mm]", fa.L_hat[i] * 1e3, fb.L_hat[i] * 1e3, 7);
  }
  numeric_row(rows, "final r_hat [mm]", fa.r_hat * 1e3, fb.r_hat * 1e3, 7);
  numeric_row(rows, "final b_hat [mm]", fa.b_hat * 1e3, fb.b_hat * 1e3, 7);
  for (std::size_t s = 0; s < kStates; ++s) {
    if (fa.state_ticks[s] == 0 && fb.state_ticks[s] == 0) continue;
    count_row(std::string("ticks in ") + state_label(s), fa.state_ticks[s], fb.state_ticks[s]);
  }
  count_row("state changes", fa.events.size(), fb.events.size());
  o << "runs (steady: max over the last 10 % of ticks; settled: |e1|,|e2| < 0.1 mm and |e3| < 1 mrad from then on):\n";
  print_rows(o, rows, "", "A", "B", "B-A");
  o << "supervisor events A: " << events_text(fa) << "\n";
  o << "supervisor events B: " << events_text(fb) << "\n";
  return o.str();
}

namespace {

nlohmann::ordered_json figures_json(const std::string& name, const LogFigures& f) {
  nlohmann::ordered_json j;
  j["file"] = name;
  j["source"] = source_name(f.source);
  j["build"] = f.build;
  j["segments"] = f.segments;
  j["ticks"] = f.ticks;
  j["first_tick"] = f.first_tick;
  j["last_tick"] = f.last_tick;
  j["control_period_s"] = f.period;
  j["duration_s"] = f.duration;
  j["gaps"] = f.gaps;
  j["missing_frames"] = f.missing_frames;
  j["frame_errors"] = f.frame_errors;
  j["settling_time_s"] = f.settling_time ? nlohmann::ordered_json(*f.settling_time) : nlohmann::ordered_json(nullptr);
  static const char* names[3] = {"e1", "e2", "e3"};
  for (std::size_t i = 0; i < 3; ++i) {
    j["errors"][names[i]] = {{"max_abs", f.max_abs[i]}, {"steady_max_abs", f.steady[i]}, {"final", f.final[i]}};
  }
  j["estimates"] = {{"L_hat", f.L_hat}, {"r_hat", f.r_hat}, {"b_hat", f.b_hat}};
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (const auto& e : f.events) {
    ev.push_back({{"tick", e.tick},
                  {"from", e.from == 0xFF ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(wire::state_name(e.from))},
                  {"to", wire::state_name(e.to)}});
  }
  j["supervisor_events"] = ev;
  nlohmann::ordered_json st = nlohmann::ordered_json::object();
  for (std::size_t s = 0; s < kStates; ++s) {
    if (f.state_ticks[s] != 0) st[state_label(s)] = f.state_ticks[s];
  }
  j["state_ticks"] = st;
  return j;
}

}  // namespace

std::string diff_json(const std::string& name_a, const LogContents& a, const std::string& name_b, const LogContents& b) {
  need_header(name_a, a);
  need_header(name_b, b);
  nlohmann::ordered_json j;
  j["schema"] = "wmm-replay-diff/1";
  nlohmann::ordered_json cfg = nlohmann::ordered_json::array();
  for (const auto& k : config_keys(a.segments.back().header.config, b.segments.back().header.config)) {
    if (!k.differs) continue;
    nlohmann::ordered_json e;
    e["key"] = k.key;
    e["name"] = k.name;
    e["unit"] = k.unit;
    if (k.numeric) {
      e["a"] = k.a;
      e["b"] = k.b;
      e["b_minus_a"] = k.b - k.a;
    } else {
      e["a"] = k.text_a;
      e["b"] = k.text_b;
    }
    cfg.push_back(e);
  }
  j["configuration_differs"] = cfg;
  const LogFigures fa = log_figures(a), fb = log_figures(b);
  j["a"] = figures_json(name_a, fa);
  j["b"] = figures_json(name_b, fb);
  return j.dump(2) + "\n";
}

void write_seam_errors_csv(const std::string& path, const LogContents& c) {
  sim::stream_file_atomically(path, [&](std::ostream& o) {
    o.precision(17);
    o << "t,e1,e2,e3\n";
    for (std::size_t k = 0; k < c.records.size(); ++k) {
      const auto e = seam_errors(c.records[k]);
      o << sim::report_time(c.records[k].tick, nominal_period_of(c, k)) << ',' << e[0] << ',' << e[1] << ',' << e[2] << '\n';
    }
  });
}

}  // namespace wmm::replay
