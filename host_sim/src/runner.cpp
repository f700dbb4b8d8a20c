#include "wmm/sim/runner.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "wmm/core/interface.hpp"
#include "wmm/sim/models.hpp"
#include "wmm/sim/plant.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/sim/seam.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::sim {

namespace {

using Row = const TraceRow&;
constexpr std::array<TraceColumn, 36> kTraceColumns{{
    {"t", [](Row r) { return r.t; }},
    {"e1", [](Row r) { return r.e[0]; }},
    {"e2", [](Row r) { return r.e[1]; }},
    {"e3", [](Row r) { return r.e[2]; }},
    {"e4", [](Row r) { return r.e[3]; }},
    {"e5", [](Row r) { return r.e[4]; }},
    {"e6", [](Row r) { return r.e[5]; }},
    {"L1_hat", [](Row r) { return r.L_hat[0]; }},
    {"L2_hat", [](Row r) { return r.L_hat[1]; }},
    {"L3_hat", [](Row r) { return r.L_hat[2]; }},
    {"r_hat", [](Row r) { return r.r_hat; }},
    {"b_hat", [](Row r) { return r.b_hat; }},
    {"X_E", [](Row r) { return r.X_E; }},
    {"Y_E", [](Row r) { return r.Y_E; }},
    {"Phi_E", [](Row r) { return r.Phi_E; }},
    {"X_P", [](Row r) { return r.X_P; }},
    {"Y_P", [](Row r) { return r.Y_P; }},
    {"Phi_P", [](Row r) { return r.Phi_P; }},
    {"X_R", [](Row r) { return r.X_R; }},
    {"Y_R", [](Row r) { return r.Y_R; }},
    {"Phi_R", [](Row r) { return r.Phi_R; }},
    {"theta1", [](Row r) { return r.theta[0]; }},
    {"theta2", [](Row r) { return r.theta[1]; }},
    {"theta3", [](Row r) { return r.theta[2]; }},
    {"theta1_dot_cmd", [](Row r) { return r.theta_dot_cmd[0]; }},
    {"theta2_dot_cmd", [](Row r) { return r.theta_dot_cmd[1]; }},
    {"theta3_dot_cmd", [](Row r) { return r.theta_dot_cmd[2]; }},
    {"v_P_cmd", [](Row r) { return r.v_P_cmd; }},
    {"omega_P_cmd", [](Row r) { return r.omega_P_cmd; }},
    {"omega_rw_cmd", [](Row r) { return r.omega_rw_cmd; }},
    {"omega_lw_cmd", [](Row r) { return r.omega_lw_cmd; }},
    {"v_R", [](Row r) { return r.v_R; }},
    {"omega_R", [](Row r) { return r.omega_R; }},
    {"flags", [](Row r) { return static_cast<double>(r.flags); }, true},
    {"fw_state", [](Row r) { return static_cast<double>(r.fw_state); }, true},
    {"fw_flags", [](Row r) { return static_cast<double>(r.fw_flags); }, true},
}};

}  // namespace

const std::array<TraceColumn, 36>& trace_columns() { return kTraceColumns; }

std::string flag_name(unsigned bit) {
  const char* name = core::flag_name(bit);
  return name != nullptr ? name : "bit" + std::to_string(bit);
}

double report_time(std::uint32_t k, double period) {
  const double rate = std::round(1.0 / period);
  return std::fabs(rate * period - 1.0) < 1e-12 ? k / rate : k * period;
}

void SettlingClock::add(std::uint32_t k, double period, double e1, double e2, double e3) {
  const bool settled = std::abs(e1) < kSettleSeam && std::abs(e2) < kSettleSeam && std::abs(e3) < kSettleHeading;
  if (!settled) {
    since_.reset();
  } else if (!since_) {
    since_ = report_time(k, period);
  }
}

namespace {

// The faults the controller's inputs carry: seam validity, reference, tick cost, the frame.
void apply_tick_faults(const Scenario& sc, double t, TickInput& in) {
  using K = Fault::Kind;
  for (const Fault& f : sc.faults) {
    if (!f.active(t)) continue;
    switch (f.kind) {
      case K::seam_invalid: in.valid = static_cast<std::uint8_t>(in.valid & ~wire::kValidSeam); break;
      case K::reference:
        if (!std::isnan(f.v_R)) in.v_R = f.v_R;
        if (!std::isnan(f.omega_R)) in.omega_R = f.omega_R;
        break;
      case K::tick_overrun: in.tick_cost = f.value; break;
      case K::frame_corrupt: in.link = TickInput::Link::corrupt; break;
      case K::frame_drop: in.link = TickInput::Link::drop; break;
      default: break;  // plant and sensor faults: PlantModels
    }
  }
}

}  // namespace

Summary run(const Scenario& sc, ControllerBackend& backend, const RunOptions& options) {
  const Seam seam = seam_of(sc);
  for (const Fault& f : sc.faults) {
    if (needs_firmware(f.kind) && !backend.has_supervisor()) {
      throw std::invalid_argument(std::string("fault ") + to_string(f.kind) + " needs the firmware's supervisor: run with --controller sitl or --pil (not " + backend.name() + ")");
    }
  }
  // wmm-scenario/2 models or faults, when any is on; otherwise the ideal plant exactly as before.
  const bool ideal = sc.models.ideal() && sc.faults.empty();
  if (options.substeps < 1) throw std::invalid_argument("plant sub-steps must be >= 1");
  Plant plant(sc.plant, initial_state(sc), ideal ? options.substeps : PlantModels::plant_substeps());
  std::optional<PlantModels> models;
  if (!ideal) models.emplace(sc, plant.state(), options.substeps);
  const std::uint32_t N = sc.ticks();

  Summary sum;
  sum.scenario = sc.name;
  sum.controller = backend.name();
  sum.wheel_law = sc.wheel_law;
  sum.ticks = N;
  sum.period = sc.period;
  sum.duration = sc.duration;
  sum.L_true = sc.plant.links;
  sum.r_true = sc.plant.wheel_radius;
  sum.b_true = sc.plant.half_wheelbase;
  sum.supervised = backend.has_supervisor();
  sum.faults = sc.faults;
  SettlingClock settling;
  const std::uint32_t progress_every = std::max<std::uint32_t>(1, N / 100);

  for (std::uint32_t k = 0; k <= N; ++k) {
    const double t = k * sc.period;
    const Reference ref = reference_at(seam, sc.speed, t);
    const SeamError err = plant.seam_error(ref.x, ref.y, ref.heading);
    const PlantState& st = plant.state();

    TickInput in;
    in.tick = k;
    // The controller gets measurements (models) while the trace keeps the true values.
    const SeamError seen = models ? models->seam_reading(err) : err;
    in.theta = models ? models->joint_feedback(st.theta) : st.theta;
    in.e1 = seen.e1;
    in.e2 = seen.e2;
    in.e3 = seen.e3;
    in.v_R = ref.v;
    in.omega_R = ref.omega;
    if (models) in.valid = static_cast<std::uint8_t>((in.valid & ~wire::kValidEncoders) | models->encoder_valid());
    apply_tick_faults(sc, t, in);
    const TickOutput out = backend.step(in);
    for (FirmwareEvent& e : backend.take_events()) sum.events.push_back(std::move(e));
    if (!out.answered) ++sum.unanswered;
    sum.final_state = out.fw_state;
    if (options.on_tick) options.on_tick(in, out);

    const TorchPose E = plant.torch();
    TraceRow row;
    row.t = t;
    row.e = {err.e1, err.e2, err.e3, out.e4, out.e5, out.e6};
    row.L_hat = out.L_hat;
    row.r_hat = out.r_hat;
    row.b_hat = out.b_hat;
    row.X_E = E.X;
    row.Y_E = E.Y;
    row.Phi_E = E.Phi;
    row.X_P = st.X_P;
    row.Y_P = st.Y_P;
    row.Phi_P = st.Phi_P;
    row.X_R = ref.x;
    row.Y_R = ref.y;
    row.Phi_R = ref.heading;
    row.theta = st.theta;
    row.theta_dot_cmd = out.theta_dot;
    row.v_P_cmd = out.v_P;
    row.omega_P_cmd = out.omega_P;
    row.omega_rw_cmd = out.omega_rw;
    row.omega_lw_cmd = out.omega_lw;
    row.v_R = ref.v;
    row.omega_R = ref.omega;
    row.flags = out.flags;
    row.fw_state = out.fw_state;
    row.fw_flags = out.fw_flags;
    if (options.on_row) options.on_row(row);

    for (std::size_t i = 0; i < 6; ++i) {
      ErrorStats& es = sum.errors[i];
      if (k == 0) es.initial = row.e[i];
      es.max_abs = std::max(es.max_abs, std::abs(row.e[i]));
      es.final = row.e[i];
    }
    settling.add(k, sc.period, err.e1, err.e2, err.e3);
    if (out.flags != 0) ++sum.flagged_ticks;
    for (unsigned b = 0; b < 32; ++b) sum.flag_ticks[b] += (out.flags >> b) & 1u;
    sum.L_hat = out.L_hat;
    sum.r_hat = out.r_hat;
    sum.b_hat = out.b_hat;

    if (k < N) {
      const ActuatorCommand cmd{out.theta_dot, out.omega_rw, out.omega_lw, (out.fw_flags & wire::kFwWheelsBraked) != 0u};
      if (models) {
        models->advance(plant, cmd, t, sc.period);
      } else {
        plant.advance(cmd, sc.period);
      }
    }
    if (options.on_progress && (k % progress_every == 0 || k == N)) options.on_progress(k, N);
  }
  sum.settling_time = settling.time();
  return sum;
}

struct TraceWriter::Impl {
  std::ofstream out;
  std::string path;
  char buf[64];

  void number(double v) {
    // Shortest text that reads back to the same double.
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.write(buf, r.ptr - buf);
  }
};

TraceWriter::TraceWriter(const std::string& path) : impl_(std::make_shared<Impl>()) {
  impl_->path = path;
  impl_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw std::runtime_error(path + ": cannot open for writing");
  for (const TraceColumn& c : kTraceColumns) impl_->out << (&c == kTraceColumns.data() ? "" : ",") << c.name;
  impl_->out << '\n';
}

void TraceWriter::write(const TraceRow& r) {
  Impl& w = *impl_;
  for (const TraceColumn& c : kTraceColumns) {
    if (&c != kTraceColumns.data()) w.out.put(',');
    const double v = c.value(r);
    if (c.integer) {
      w.out << static_cast<std::uint32_t>(v);
    } else {
      w.number(v);
    }
  }
  w.out.put('\n');
}

void TraceWriter::close() {
  impl_->out.flush();
  impl_->out.close();
  if (!impl_->out) throw std::runtime_error(impl_->path + ": write failed");
}

std::string summary_json(const Summary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["controller"] = s.controller;
  j["wheel_law"] = to_string(s.wheel_law);
  j["ticks"] = s.ticks;
  j["control_period_s"] = s.period;
  j["duration_s"] = s.duration;
  static const char* names[6] = {"e1", "e2", "e3", "e4", "e5", "e6"};
  for (std::size_t i = 0; i < 6; ++i) {
    j["errors"][names[i]] = {{"initial", s.errors[i].initial}, {"max_abs", s.errors[i].max_abs},
                             {"final", s.errors[i].final}};
  }
  j["settling"] = {{"seam_m", kSettleSeam}, {"heading_rad", kSettleHeading}};
  j["settling_time_s"] = s.settling_time ? nlohmann::ordered_json(*s.settling_time) : nlohmann::ordered_json(nullptr);
  j["estimates"] = {{"L_hat", s.L_hat},  {"L_true", s.L_true}, {"r_hat", s.r_hat},
                    {"r_true", s.r_true}, {"b_hat", s.b_hat},   {"b_true", s.b_true}};
  j["flagged_ticks"] = s.flagged_ticks;
  j["flag_ticks"] = nlohmann::ordered_json::object();
  for (unsigned b = 0; b < 32; ++b) {
    if (s.flag_ticks[b]) j["flag_ticks"][flag_name(b)] = s.flag_ticks[b];
  }
  if (!s.faults.empty()) {
    j["faults"] = nlohmann::ordered_json::array();
    for (const Fault& f : s.faults) {
      j["faults"].push_back({{"kind", to_string(f.kind)},
                             {"start_s", f.start},
                             {"end_s", std::isfinite(f.end) ? nlohmann::ordered_json(f.end) : nlohmann::ordered_json(nullptr)}});
    }
  }
  if (s.supervised) {
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const FirmwareEvent& e : s.events) events.push_back({{"tick", e.tick}, {"t_s", e.tick * s.period}, {"event", e.what}});
    j["supervisor"] = {{"final_state", fw::to_string(static_cast<fw::State>(s.final_state))},
                       {"unanswered_ticks", s.unanswered},
                       {"events", events}};
  }
  return j.dump(2) + "\n";
}

std::string summary_table(const Summary& s) {
  std::ostringstream o;
  char line[160];
  o << "scenario " << s.scenario << ", controller " << s.controller << ", wheel law " << to_string(s.wheel_law)
    << ", " << s.ticks << " ticks of " << s.period * 1e3 << " ms\n";
  std::snprintf(line, sizeof line, "%-10s %14s %14s %14s\n", "error", "at 0", "max |.|", "at end");
  o << line;
  static const char* names[6] = {"e1 [mm]", "e2 [mm]", "e3 [mrad]", "e4 [mm]", "e5 [mm]", "e6 [mrad]"};
  for (std::size_t i = 0; i < 6; ++i) {
    const ErrorStats& e = s.errors[i];
    std::snprintf(line, sizeof line, "%-10s %14.6f %14.6f %14.6f\n", names[i], e.initial * 1e3, e.max_abs * 1e3,
                  e.final * 1e3);
    o << line;
  }
  if (s.settling_time) {
    std::snprintf(line, sizeof line, "settled (|e1|,|e2| < 0.1 mm, |e3| < 1 mrad) from t = %.2f s\n",
                  *s.settling_time);
  } else {
    std::snprintf(line, sizeof line, "not settled (|e1|,|e2| < 0.1 mm, |e3| < 1 mrad) at the end\n");
  }
  o << line;
  std::snprintf(line, sizeof line, "%-10s %14s %14s %14s\n", "estimate", "final [mm]", "true [mm]", "error [%]");
  o << line;
  const auto est = [&](const char* n, double hat, double truth) {
    std::snprintf(line, sizeof line, "%-10s %14.6f %14.6f %+14.4f\n", n, hat * 1e3, truth * 1e3,
                  100.0 * (hat - truth) / truth);
    o << line;
  };
  est("L1", s.L_hat[0], s.L_true[0]);
  est("L2", s.L_hat[1], s.L_true[1]);
  est("L3", s.L_hat[2], s.L_true[2]);
  est("r", s.r_hat, s.r_true);
  est("b", s.b_hat, s.b_true);
  if (s.supervised) {
    o << "supervisor: final state " << fw::to_string(static_cast<fw::State>(s.final_state)) << ", " << s.events.size()
      << " events";
    for (std::size_t i = 0; i < s.events.size() && i < 8; ++i) {
      o << (i ? "; " : ": ") << "tick " << s.events[i].tick << " " << s.events[i].what;
    }
    if (s.events.size() > 8) o << "; ...";
    o << "\n";
  }
  if (s.flagged_ticks) {
    o << "controller flags (ticks):";
    for (unsigned b = 0; b < 32; ++b) {
      if (s.flag_ticks[b]) o << " " << flag_name(b) << " " << s.flag_ticks[b];
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace wmm::sim
