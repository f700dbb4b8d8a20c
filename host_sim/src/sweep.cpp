#include "wmm/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "wmm/sim/backends.hpp"
#include "wmm/sim/runner.hpp"

namespace wmm::sim {
namespace {

using json = nlohmann::ordered_json;
constexpr double kDeg = std::numbers::pi / 180.0;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The double nearest to x written with 15 significant digits: a relative grid value is then the
// decimal product a reader expects (0.025 × 1.8 = 0.045, not 0.045000000000000005).
double as_decimal(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return std::strtod(buf, nullptr);
}

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& problem) {
  throw ScenarioError(file + ": " + (path.empty() ? "/" : path) + ": " + problem);
}

void expect_object(const json& j, const std::string& file, const std::string& path,
                   std::initializer_list<const char*> allowed) {
  if (!j.is_object()) fail(file, path, "must be an object");
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) fail(file, path + "/" + key, "unknown key");
  }
}

double number(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_number()) fail(file, path, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(file, path, "must be finite");
  return v;
}

std::uint64_t whole(const json& j, const std::string& file, const std::string& path, double lo, double hi) {
  const double v = number(j, file, path);
  if (v != std::floor(v) || v < lo || v > hi) {
    fail(file, path, "must be a whole number in [" + fmt(lo) + ", " + fmt(hi) + "] (is " + fmt(v) + ")");
  }
  return j.is_number_unsigned() ? j.get<std::uint64_t>() : static_cast<std::uint64_t>(v);
}

// Every variable a sweep may set, with its setter (value in the file's units: _deg in degrees).
struct Setter {
  const char* name;
  double (*get)(const Scenario&);
  void (*set)(Scenario&, double);
};

#define WMM_VAR(NAME, EXPR) \
  Setter { NAME, [](const Scenario& s) { return s.EXPR; }, [](Scenario& s, double v) { s.EXPR = v; } }
#define WMM_VAR_DEG(NAME, EXPR)                                                   \
  Setter {                                                                        \
    NAME, [](const Scenario& s) { return s.EXPR / kDeg; }, [](Scenario& s, double v) { s.EXPR = v * kDeg; } \
  }

const std::vector<Setter>& setters() {
  static const std::vector<Setter> all{
      WMM_VAR("true_L1_m", plant.links[0]),
      WMM_VAR("true_L2_m", plant.links[1]),
      WMM_VAR("true_L3_m", plant.links[2]),
      WMM_VAR("true_wheel_radius_m", plant.wheel_radius),
      WMM_VAR("true_half_wheelbase_m", plant.half_wheelbase),
      WMM_VAR("offset_x_m", seam_offset.x),
      WMM_VAR("offset_y_m", seam_offset.y),
      WMM_VAR_DEG("offset_heading_deg", seam_offset.heading),
      WMM_VAR("k1", k[0]),
      WMM_VAR("k2", k[1]),
      WMM_VAR("k3", k[2]),
      WMM_VAR("k4", k[3]),
      WMM_VAR("k5", k[4]),
      WMM_VAR("k6", k[5]),
      WMM_VAR("gamma1", gamma[0]),
      WMM_VAR("gamma2", gamma[1]),
      WMM_VAR("gamma3", gamma[2]),
      WMM_VAR("gamma_p1", gamma_p[0]),
      WMM_VAR("gamma_p2", gamma_p[1]),
      WMM_VAR("seam_noise_m", models.seam_sensor.noise),
      WMM_VAR("seam_resolution_m", models.seam_sensor.resolution),
      WMM_VAR("seam_dropout_probability", models.seam_sensor.dropout),
      WMM_VAR("motor_time_constant_s", models.wheels.time_constant),
      WMM_VAR("slip_right_scale", models.slip.right),
      WMM_VAR("slip_left_scale", models.slip.left),
  };
  return all;
}

const Setter& setter(const std::string& name) {
  for (const Setter& s : setters()) {
    if (name == s.name) return s;
  }
  throw std::logic_error("no sweep variable " + name);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void number_to(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

const char* to_string(SweepVariable::Kind kind) {
  switch (kind) {
    case SweepVariable::Kind::grid: return "grid";
    case SweepVariable::Kind::uniform: return "uniform";
    case SweepVariable::Kind::normal: return "normal";
  }
  return "?";
}

const std::vector<std::string>& sweep_variable_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Setter& s : setters()) n.emplace_back(s.name);
    return n;
  }();
  return names;
}

std::uint64_t SweepSpec::runs() const {
  // Saturates: a product of grids beyond 64 bits must not wrap to a small count.
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t n = samples;
  for (const SweepVariable& v : variables) {
    if (v.kind != SweepVariable::Kind::grid) continue;
    const std::uint64_t m = v.values.size();
    n = m != 0 && n > kMax / m ? kMax : n * m;
  }
  return n;
}

SweepSpec parse_sweep(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw ScenarioError(file + ": invalid JSON: " + e.what());
  }
  SweepSpec sp;
  sp.file = file;
  expect_object(j, file, "", {"schema", "scenario", "samples", "seed", "wheel_law", "controller", "duration_s",
                              "converged_below_m", "steady_window_s", "variables"});
  if (!j.contains("schema")) fail(file, "/schema", "required key missing");
  if (!j["schema"].is_string() || j["schema"].get<std::string>() != "wmm-sweep/1") {
    fail(file, "/schema", "must be \"wmm-sweep/1\"");
  }
  if (!j.contains("scenario")) fail(file, "/scenario", "required key missing");
  if (!j["scenario"].is_string()) fail(file, "/scenario", "must be a string");
  // Relative to the sweep file's folder.
  std::filesystem::path scen = j["scenario"].get<std::string>();
  if (scen.is_relative()) scen = std::filesystem::path(file).parent_path() / scen;
  sp.base = load_scenario(scen.string());

  if (j.contains("samples")) sp.samples = static_cast<std::uint32_t>(whole(j["samples"], file, "/samples", 1, 1e7));
  if (j.contains("seed")) sp.seed = whole(j["seed"], file, "/seed", 0, 9007199254740992.0);
  if (j.contains("wheel_law")) {
    const json& w = j["wheel_law"];
    const std::string s = w.is_string() ? w.get<std::string>() : "";
    if (s == "paper") sp.wheel_law = WheelLaw::paper;
    else if (s == "pe") sp.wheel_law = WheelLaw::pe;
    else if (s == "frozen") sp.wheel_law = WheelLaw::frozen;
    else fail(file, "/wheel_law", "must be \"paper\", \"pe\" or \"frozen\"");
  }
  if (j.contains("controller")) {
    if (!j["controller"].is_string()) fail(file, "/controller", "must be a string");
    sp.controller = j["controller"].get<std::string>();
    bool known = false;
    for (const auto& b : backends()) known = known || b.name == sp.controller;
    if (!known || sp.controller == "pil") fail(file, "/controller", "unknown or unsuitable controller \"" + sp.controller + "\"");
  }
  if (j.contains("duration_s")) {
    const double d = number(j["duration_s"], file, "/duration_s");
    const double n = d / sp.base.period;
    if (!(d > 0) || std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n)) {
      fail(file, "/duration_s", "must be > 0 and a whole multiple of the scenario's control_period_s");
    }
    sp.base.duration = d;
  }
  if (j.contains("converged_below_m")) {
    sp.converged_below = number(j["converged_below_m"], file, "/converged_below_m");
    if (!(sp.converged_below > 0)) fail(file, "/converged_below_m", "must be > 0");
  }
  if (j.contains("steady_window_s")) {
    sp.steady_window = number(j["steady_window_s"], file, "/steady_window_s");
    if (!(sp.steady_window > 0) || sp.steady_window > sp.base.duration) {
      fail(file, "/steady_window_s", "must be > 0 and at most the run's duration");
    }
  }
  if (sp.steady_window > sp.base.duration) sp.steady_window = sp.base.duration;

  if (!j.contains("variables")) fail(file, "/variables", "required key missing");
  const json& vars = j["variables"];
  if (!vars.is_object()) fail(file, "/variables", "must be an object");
  for (const auto& [name, v] : vars.items()) {
    const std::string path = "/variables/" + name;
    bool known = false;
    for (const auto& n : sweep_variable_names()) known = known || n == name;
    if (!known) fail(file, path, "unknown variable (known: see docs/sweeps.md)");
    expect_object(v, file, path, {"grid", "uniform", "normal", "relative"});
    SweepVariable sv;
    sv.name = name;
    int kinds = 0;
    for (const char* k : {"grid", "uniform", "normal"}) kinds += v.contains(k) ? 1 : 0;
    if (kinds != 1) fail(file, path, "must have exactly one of \"grid\", \"uniform\", \"normal\"");
    for (const char* k : {"grid", "uniform", "normal"}) {
      if (!v.contains(k)) continue;
      const json& a = v[k];
      const std::string kp = path + "/" + k;
      if (!a.is_array()) fail(file, kp, "must be an array");
      for (std::size_t i = 0; i < a.size(); ++i) sv.values.push_back(number(a[i], file, kp + "/" + std::to_string(i)));
      if (std::string(k) == "grid") {
        sv.kind = SweepVariable::Kind::grid;
        if (a.empty()) fail(file, kp, "must not be empty");
      } else {
        if (a.size() != 2) fail(file, kp, "must have 2 elements (has " + std::to_string(a.size()) + ")");
        if (std::string(k) == "uniform") {
          sv.kind = SweepVariable::Kind::uniform;
          if (!(sv.values[0] <= sv.values[1])) fail(file, kp, "lower end must not be above the upper end");
        } else {
          sv.kind = SweepVariable::Kind::normal;
          if (!(sv.values[1] >= 0)) fail(file, kp + "/1", "standard deviation must be >= 0");
        }
      }
    }
    if (v.contains("relative")) {
      if (!v["relative"].is_boolean()) fail(file, path + "/relative", "must be true or false");
      sv.relative = v["relative"].get<bool>();
    }
    sp.variables.push_back(std::move(sv));
  }
  if (sp.runs() > 100000000ull) fail(file, "/variables", "more than 1e8 runs");
  return sp;
}

SweepSpec load_sweep(const std::string& path) { return parse_sweep(read_file(path), path); }

Scenario sweep_scenario(const SweepSpec& spec, std::uint64_t i, std::vector<double>& values) {
  Scenario sc = spec.base;
  if (spec.wheel_law) sc.wheel_law = *spec.wheel_law;
  std::seed_seq seq{static_cast<std::uint32_t>(spec.seed), static_cast<std::uint32_t>(spec.seed >> 32),
                    static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i >> 32)};
  std::mt19937_64 rng(seq);
  // Every run draws its own sensor noise.
  sc.models.seam_sensor.seed = rng();
  std::uint64_t grid_index = i / spec.samples;
  values.clear();
  for (const SweepVariable& v : spec.variables) {
    double x = 0;
    switch (v.kind) {
      case SweepVariable::Kind::grid:
        x = v.values[grid_index % v.values.size()];
        grid_index /= v.values.size();
        break;
      case SweepVariable::Kind::uniform:
        x = std::uniform_real_distribution<double>(v.values[0], v.values[1])(rng);
        break;
      case SweepVariable::Kind::normal:
        x = v.values[0] + v.values[1] * std::normal_distribution<double>(0.0, 1.0)(rng);
        break;
    }
    const Setter& s = setter(v.name);
    const double value = v.relative ? as_decimal(s.get(sc) * x) : x;
    s.set(sc, value);
    values.push_back(value);
  }
  return sc;
}

SweepRow sweep_run(const SweepSpec& spec, std::uint64_t i) {
  SweepRow row;
  row.run = i;
  try {
    const Scenario sc = sweep_scenario(spec, i, row.values);
    for (double L : sc.plant.links) {
      if (!(L > 0)) throw std::invalid_argument("a true link length <= 0");
    }
    if (!(sc.plant.wheel_radius > 0) || !(sc.plant.half_wheelbase > 0)) throw std::invalid_argument("true r or b <= 0");
    auto backend = make_backend(spec.controller.empty() ? default_backend() : spec.controller, sc);
    const double from = sc.duration - spec.steady_window - 1e-9;
    double steady = 0;
    RunOptions opt;
    opt.on_row = [&](const TraceRow& r) {
      if (r.t < from) return;
      const double e = std::max(std::abs(r.e[0]), std::abs(r.e[1]));
      steady = std::isfinite(e) ? std::max(steady, e) : std::numeric_limits<double>::infinity();
    };
    const Summary s = run(sc, *backend, opt);
    row.settling_time = s.settling_time;
    row.steady_error = steady;
    row.e1_final = s.errors[0].final;
    row.e2_final = s.errors[1].final;
    row.e3_final = s.errors[2].final;
    row.r_err = (s.r_hat - s.r_true) / s.r_true;
    row.b_err = (s.b_hat - s.b_true) / s.b_true;
    for (std::size_t j = 0; j < 3; ++j) {
      const double e = (s.L_hat[j] - s.L_true[j]) / s.L_true[j];
      if (std::abs(e) > std::abs(row.L_err_worst)) row.L_err_worst = e;
    }
    row.flagged_ticks = s.flagged_ticks;
    row.converged = steady < spec.converged_below;
  } catch (const std::exception& e) {
    row.error = e.what();
    row.steady_error = std::numeric_limits<double>::infinity();
  }
  return row;
}

std::string sweep_csv_header(const SweepSpec& spec) {
  std::string h = "run";
  for (const SweepVariable& v : spec.variables) h += "," + v.name;
  h += ",converged,settling_time_s,steady_error_m,e1_final_m,e2_final_m,e3_final_rad,r_hat_err,b_hat_err,L_hat_err_worst,"
       "flagged_ticks,error\n";
  return h;
}

std::string sweep_csv_row(const SweepRow& r) {
  std::string o = std::to_string(r.run);
  for (double v : r.values) {
    o += ',';
    number_to(o, v);
  }
  o += r.converged ? ",1," : ",0,";
  if (r.settling_time) number_to(o, *r.settling_time);
  for (double v : {r.steady_error, r.e1_final, r.e2_final, r.e3_final, r.r_err, r.b_err, r.L_err_worst}) {
    o += ',';
    if (std::isfinite(v)) {
      number_to(o, v);
    } else {
      o += v > 0 ? "inf" : "nan";
    }
  }
  o += "," + std::to_string(r.flagged_ticks) + ",";
  // The message without commas or newlines, so the row stays one CSV record.
  for (char c : r.error) o += (c == ',' || c == '\n' || c == '\r') ? ';' : c;
  o += '\n';
  return o;
}

std::vector<SweepRow> run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  std::vector<std::uint64_t> mine;
  for (std::uint64_t i = options.shard; i < spec.runs(); i += options.shards) mine.push_back(i);
  std::vector<SweepRow> rows(mine.size());
  unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, mine.size())));
  std::atomic<std::size_t> next{0}, done{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < jobs; ++t) {
    pool.emplace_back([&] {
      for (std::size_t k = next++; k < mine.size(); k = next++) {
        rows[k] = sweep_run(spec, mine[k]);
        ++done;
      }
    });
  }
  while (done.load() < mine.size()) {
    if (options.on_progress) options.on_progress(done.load(), mine.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  for (auto& t : pool) t.join();
  if (options.on_progress) options.on_progress(mine.size(), mine.size());
  return rows;
}

}  // namespace wmm::sim
