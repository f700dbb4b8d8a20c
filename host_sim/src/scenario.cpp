// Strict loader for wmm-scenario/1 and /2: the first problem found stops the load with a message
// naming the file and the JSON pointer of the offending key.
#include "wmm/sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <array>
#include <initializer_list>
#include <utility>
#include <numbers>
#include <sstream>

#include <filesystem>

#include "controller_keys.hpp"
#include "json_check.hpp"
#include "wmm/sim/robot.hpp"

namespace wmm::sim {
namespace {

using namespace json_check;

constexpr double kDeg = std::numbers::pi / 180.0;

Pose2 pose(const Node& n) {
  n.expect_object({"x_m", "y_m", "heading_deg"});
  return {n.at("x_m").number(), n.at("y_m").number(), n.at("heading_deg").number() * kDeg};
}

Segment segment(const Node& n) {
  if (!n.raw().is_object() || n.raw().size() != 1) n.fail("must be an object with exactly one key, \"line\" or \"arc\"");
  Segment s;
  if (n.has("line")) {
    const Node line = n.at("line");
    line.expect_object({"length_m"});
    s.kind = Segment::Kind::line;
    s.length = line.at("length_m").positive();
  } else if (n.has("arc")) {
    const Node arc = n.at("arc");
    arc.expect_object({"radius_m", "angle_deg"});
    s.kind = Segment::Kind::arc;
    s.radius = arc.at("radius_m").positive();
    const Node angle = arc.at("angle_deg");
    s.angle = angle.number() * kDeg;
    if (s.angle == 0) angle.fail("must be non-zero (positive turns left, negative right)");
    s.length = s.radius * std::abs(s.angle);
  } else {
    n.expect_object({"line", "arc"});
  }
  return s;
}

// The `models` block of wmm-scenario/2; every key optional, defaults ideal (scenario.hpp).
Models models(const Node& n) {
  n.expect_object({"wheels", "servos", "seam_sensor", "slip"});
  Models m;
  if (n.has("wheels")) {
    const Node w = n.at("wheels");
    w.expect_object({"time_constant_s", "max_speed_rad_s", "encoder_counts_per_rev", "inner_period_s"});
    if (w.has("time_constant_s")) m.wheels.time_constant = w.at("time_constant_s").non_negative();
    if (w.has("max_speed_rad_s")) m.wheels.max_speed = w.at("max_speed_rad_s").positive();
    if (w.has("encoder_counts_per_rev")) {
      const Node c = w.at("encoder_counts_per_rev");
      m.wheels.counts_per_rev = static_cast<std::uint32_t>(c.whole(1e7));
      if (m.wheels.counts_per_rev == 0) c.fail("must be >= 1");
    }
    if (w.has("inner_period_s")) {
      const Node p = w.at("inner_period_s");
      m.wheels.inner_period = p.positive();
      if (m.wheels.inner_period > 0.1) p.fail("must be <= 0.1 s (is " + fmt(m.wheels.inner_period) + ")");
    }
  }
  if (n.has("servos")) {
    const Node sv = n.at("servos");
    sv.expect_object({"time_constant_s", "max_rate_deg_s", "position_limits_deg", "resolution_deg"});
    if (sv.has("time_constant_s")) m.servos.time_constant = sv.at("time_constant_s").non_negative();
    if (sv.has("max_rate_deg_s")) m.servos.max_rate = sv.at("max_rate_deg_s").positive() * kDeg;
    if (sv.has("position_limits_deg")) {
      const Node lim = sv.at("position_limits_deg");
      (void)lim.array(3);
      for (std::size_t i = 0; i < 3; ++i) {
        const Node one = lim.at(i);
        const auto lohi = one.numbers<2>(any_number);
        if (!(lohi[0] < lohi[1])) one.fail("lower limit must be below the upper limit");
        m.servos.limits[i] = {lohi[0] * kDeg, lohi[1] * kDeg};
      }
    }
    if (sv.has("resolution_deg")) m.servos.resolution = sv.at("resolution_deg").non_negative() * kDeg;
  }
  if (n.has("seam_sensor")) {
    const Node ss = n.at("seam_sensor");
    ss.expect_object({"resolution_m", "noise_m", "heading_resolution_deg", "heading_noise_deg", "latency_ticks",
                      "dropout_probability", "seed"});
    auto& o = m.seam_sensor;
    if (ss.has("resolution_m")) o.resolution = ss.at("resolution_m").non_negative();
    if (ss.has("noise_m")) o.noise = ss.at("noise_m").non_negative();
    if (ss.has("heading_resolution_deg")) o.heading_resolution = ss.at("heading_resolution_deg").non_negative() * kDeg;
    if (ss.has("heading_noise_deg")) o.heading_noise = ss.at("heading_noise_deg").non_negative() * kDeg;
    if (ss.has("latency_ticks")) o.latency_ticks = static_cast<std::uint32_t>(ss.at("latency_ticks").whole(1000));
    if (ss.has("dropout_probability")) {
      const Node d = ss.at("dropout_probability");
      o.dropout = d.non_negative();
      if (!(o.dropout < 1)) d.fail("must be < 1 (is " + fmt(o.dropout) + ")");
    }
    if (ss.has("seed")) o.seed = ss.at("seed").whole(9007199254740992.0);
  }
  if (n.has("slip")) {
    const Node sl = n.at("slip");
    sl.expect_object({"right_scale", "left_scale", "window_s"});
    if (sl.has("right_scale")) m.slip.right = sl.at("right_scale").positive();
    if (sl.has("left_scale")) m.slip.left = sl.at("left_scale").positive();
    if (sl.has("window_s")) {
      const Node w = sl.at("window_s");
      const auto se = w.numbers<2>(non_negative);
      if (!(se[0] < se[1])) w.fail("start must be before end");
      m.slip.start = se[0];
      m.slip.end = se[1];
    }
  }
  return m;
}

}  // namespace

const char* to_string(WheelLaw law) {
  switch (law) {
    case WheelLaw::paper: return "paper";
    case WheelLaw::pe: return "pe";
    case WheelLaw::frozen: return "frozen";
  }
  return "?";
}

bool Models::servos_on() const {
  bool limited = false;
  for (const auto& l : servos.limits) limited = limited || std::isfinite(l[0]) || std::isfinite(l[1]);
  return servos.time_constant > 0 || std::isfinite(servos.max_rate) || servos.resolution > 0 || limited;
}

bool Models::sensor_on() const {
  const SeamSensor& s = seam_sensor;
  return s.resolution > 0 || s.noise > 0 || s.heading_resolution > 0 || s.heading_noise > 0 || s.latency_ticks > 0 ||
         s.dropout > 0;
}

std::uint32_t Scenario::ticks() const { return static_cast<std::uint32_t>(std::llround(duration / period)); }

namespace {

constexpr std::array<std::pair<Fault::Kind, const char*>, 10> kFaultNames{{
    {Fault::Kind::seam_invalid, "seam_invalid"},
    {Fault::Kind::encoder_glitch, "encoder_glitch"},
    {Fault::Kind::encoder_stuck, "encoder_stuck"},
    {Fault::Kind::wheel_slip, "wheel_slip"},
    {Fault::Kind::servo_stuck, "servo_stuck"},
    {Fault::Kind::servo_rate_limit, "servo_rate_limit"},
    {Fault::Kind::reference, "reference"},
    {Fault::Kind::tick_overrun, "tick_overrun"},
    {Fault::Kind::frame_corrupt, "frame_corrupt"},
    {Fault::Kind::frame_drop, "frame_drop"},
}};

// One entry of a fault list: kind, start_s, optional duration_s (none: to the end), and the
// kind's own keys.
Fault fault(const Node& n, const Scenario& sc) {
  if (!n.raw().is_object()) n.fail("must be an object");
  const Node kind = n.at("kind");
  const std::string name = kind.string();
  Fault f;
  bool known = false;
  std::string all;
  for (const auto& [k, text] : kFaultNames) {
    all += std::string(all.empty() ? "" : ", ") + text;
    if (name == text) {
      f.kind = k;
      known = true;
    }
  }
  if (!known) kind.fail("unknown fault \"" + name + "\" (known: " + all + ")");
  using K = Fault::Kind;
  switch (f.kind) {
    case K::encoder_glitch: n.expect_object({"kind", "start_s", "wheel", "counts"}); break;
    case K::encoder_stuck: n.expect_object({"kind", "start_s", "duration_s", "wheel"}); break;
    case K::wheel_slip: n.expect_object({"kind", "start_s", "duration_s", "wheel", "scale"}); break;
    case K::servo_stuck: n.expect_object({"kind", "start_s", "duration_s", "joint"}); break;
    case K::servo_rate_limit: n.expect_object({"kind", "start_s", "duration_s", "joint", "max_rate_deg_s"}); break;
    case K::reference: n.expect_object({"kind", "start_s", "duration_s", "v_R_mps", "omega_R_rad_s"}); break;
    case K::tick_overrun: n.expect_object({"kind", "start_s", "duration_s", "tick_s"}); break;
    case K::seam_invalid:
    case K::frame_corrupt:
    case K::frame_drop: n.expect_object({"kind", "start_s", "duration_s"}); break;
  }
  f.start = n.at("start_s").non_negative();
  if (n.has("duration_s")) f.end = f.start + n.at("duration_s").positive();
  if (f.kind == K::encoder_glitch) f.end = f.start + sc.period;  // a jump happens once
  if (n.has("wheel")) {
    const Node w = n.at("wheel");
    const std::string s = w.string();
    if (s == "right") f.wheel = 0;
    else if (s == "left") f.wheel = 1;
    else if (s == "both") f.wheel = -1;
    else w.fail("must be \"right\", \"left\" or \"both\" (is \"" + s + "\")");
  }
  if (f.kind == K::encoder_glitch || f.kind == K::encoder_stuck) {
    if (!sc.models.wheels_on()) n.fail("encoder faults need the wheel model (models.wheels.time_constant_s > 0)");
  }
  if (f.kind == K::encoder_glitch) {
    const Node c = n.at("counts");
    f.value = c.number();
    if (f.value != std::floor(f.value) || f.value == 0 || std::abs(f.value) > 1e6) c.fail("must be a whole number of counts, non-zero, |counts| <= 1e6");
  }
  if (f.kind == K::wheel_slip) {
    const Node c = n.at("scale");
    f.value = c.non_negative();
    if (f.value > 1) c.fail("must be in [0, 1] (is " + fmt(f.value) + ")");
  }
  if (f.kind == K::servo_stuck || f.kind == K::servo_rate_limit) {
    const Node j = n.at("joint");
    const std::uint64_t joint = j.whole(3);
    if (joint == 0) j.fail("must be 1, 2 or 3");
    f.joint = static_cast<std::size_t>(joint - 1);
  }
  if (f.kind == K::servo_rate_limit) f.value = n.at("max_rate_deg_s").positive() * kDeg;
  if (f.kind == K::reference) {
    if (!n.has("v_R_mps") && !n.has("omega_R_rad_s")) n.fail("needs v_R_mps or omega_R_rad_s");
    // The wire carries them in the core's formats (±8 m/s, ±32 rad/s); beyond that nothing could send them.
    if (n.has("v_R_mps")) {
      const Node v = n.at("v_R_mps");
      f.v_R = v.number();
      if (std::abs(f.v_R) >= 8) v.fail("must be within ±8 m/s, the wire format's range (is " + fmt(f.v_R) + ")");
    }
    if (n.has("omega_R_rad_s")) {
      const Node w = n.at("omega_R_rad_s");
      f.omega_R = w.number();
      if (std::abs(f.omega_R) >= 32) w.fail("must be within ±32 rad/s, the wire format's range (is " + fmt(f.omega_R) + ")");
    }
  }
  if (f.kind == K::tick_overrun) {
    const Node d = n.at("tick_s");
    f.value = d.positive();
    if (f.value > 1) d.fail("must be <= 1 s (is " + fmt(f.value) + ")");
  }
  return f;
}

std::vector<Fault> fault_list(const Node& n, const Scenario& sc) {
  std::vector<Fault> out;
  const std::size_t count = n.array(0);
  for (std::size_t i = 0; i < count; ++i) out.push_back(fault(n.at(i), sc));
  return out;
}

}  // namespace

const char* to_string(Fault::Kind k) {
  for (const auto& [kind, text] : kFaultNames) {
    if (kind == k) return text;
  }
  return "?";
}

bool needs_firmware(Fault::Kind k) {
  using K = Fault::Kind;
  return k == K::seam_invalid || k == K::reference || k == K::tick_overrun || k == K::frame_corrupt ||
         k == K::frame_drop || k == K::encoder_glitch || k == K::encoder_stuck;
}

std::vector<Fault> parse_faults(const std::string& text, const std::string& file, const Scenario& sc) {
  const json j = parse_json(text, file);
  const Node root(j, "", file);
  root.expect_object({"schema", "faults"});
  const Node schema = root.at("schema");
  if (schema.string() != "wmm-faults/1") schema.fail("must be \"wmm-faults/1\" (is \"" + schema.string() + "\")");
  return fault_list(root.at("faults"), sc);
}

std::vector<Fault> load_faults(const std::string& path, const Scenario& sc) {
  return parse_faults(read_text(path), path, sc);
}

Scenario parse_scenario(const std::string& text, const std::string& file) {
  const json j = parse_json(text, file);
  Scenario sc;
  sc.file = file;
  const Node root(j, "", sc.file);
  if (!j.is_object()) root.fail("must be an object");
  const Node schema = root.at("schema");
  const std::string version = schema.string();
  if (version == "wmm-scenario/1") {
    sc.schema_version = 1;
  } else if (version == "wmm-scenario/2") {
    sc.schema_version = 2;
  } else {
    schema.fail("must be \"wmm-scenario/1\" or \"wmm-scenario/2\" (is \"" + version + "\")");
  }
  const Node name = root.at("name");
  sc.name = name.string();
  if (sc.name.empty()) name.fail("must not be empty");
  // A scenario may take its controller settings from a robot file and override single keys.
  const bool has_robot = root.has("robot");
  if (sc.schema_version == 1) {
    if (has_robot) {
      root.expect_object({"schema", "name", "duration_s", "control_period_s", "plant", "initial", "seam", "gains",
                          "adaptation", "estimates", "robot", "robustness"});
    } else {
      root.expect_object({"schema", "name", "duration_s", "control_period_s", "plant", "initial", "seam", "gains",
                          "adaptation", "estimates"});
    }
  } else if (has_robot) {
    root.expect_object({"schema", "name", "duration_s", "control_period_s", "plant", "initial", "seam", "gains",
                        "adaptation", "estimates", "models", "faults", "robot", "robustness"});
  } else {
    root.expect_object({"schema", "name", "duration_s", "control_period_s", "plant", "initial", "seam", "gains",
                        "adaptation", "estimates", "models", "faults"});
  }
  if (has_robot) {
    const Node robot = root.at("robot");
    const std::string given = robot.string();
    if (given.empty()) robot.fail("must not be empty");
    // Relative to the scenario file.
    const std::filesystem::path rel(given);
    const std::string path = rel.is_absolute() ? given : (std::filesystem::path(file).parent_path() / rel).string();
    std::error_code ec;
    const auto kind = std::filesystem::status(path, ec).type();
    if (kind != std::filesystem::file_type::regular && kind != std::filesystem::file_type::not_found) {
      robot.fail("must name a robot file (" + path + " is not a regular file)");
    }
    const Robot r = load_robot(path);
    sc.robot_file = path;
    sc.period = r.period;
    sc.k = r.k;
    sc.gamma = r.gamma;
    sc.gamma_p = r.gamma_p;
    sc.wheel_law = r.wheel_law;
    sc.pe = r.pe;
    sc.estimates = r.estimates;
    sc.robustness = r.robustness;
  }
  controller_keys(root, sc, /*complete=*/!has_robot, /*law_required=*/false);

  const Node duration = root.at("duration_s");
  sc.duration = duration.positive();
  const double n = sc.duration / sc.period;
  if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n) || std::round(n) < 1) {
    duration.fail("must be a whole multiple (>= 1) of control_period_s (" + fmt(sc.duration) + " / " +
                  fmt(sc.period) + " = " + fmt(n) + ")");
  }
  if (n > 1e8) duration.fail("more than 1e8 ticks");

  const Node plant = root.at("plant");
  plant.expect_object({"link_lengths_m", "wheel_radius_m", "half_wheelbase_m"});
  sc.plant.links = plant.at("link_lengths_m").numbers<3>(positive);
  sc.plant.wheel_radius = plant.at("wheel_radius_m").positive();
  sc.plant.half_wheelbase = plant.at("half_wheelbase_m").positive();

  const Node initial = root.at("initial");
  initial.expect_object({"joints_deg", "torch"});
  sc.joints0 = initial.at("joints_deg").numbers<3>(any_number);
  for (double& q : sc.joints0) q *= kDeg;
  sc.torch0 = pose(initial.at("torch"));

  const Node seam = root.at("seam");
  seam.expect_object({"start_offset", "speed_mps", "segments"});
  sc.seam_offset = pose(seam.at("start_offset"));
  sc.speed = seam.at("speed_mps").non_negative();
  const Node segments = seam.at("segments");
  const std::size_t count = segments.array(0);
  if (count == 0) segments.fail("must not be empty");
  for (std::size_t i = 0; i < count; ++i) sc.segments.push_back(segment(segments.at(i)));

  if (root.has("models")) {
    const Node m = root.at("models");
    sc.models = models(m);
    if (sc.models.wheels_on()) {
      // The inner loop must tick a whole number of times per control period.
      const double r = sc.period / sc.models.wheels.inner_period;
      if (std::abs(r - std::round(r)) > 1e-9 * std::max(1.0, r) || std::round(r) < 1) {
        throw ScenarioError(sc.file + ": " + m.path() + "/wheels/inner_period_s: " +
            "control_period_s must be a whole multiple (>= 1) of it (" + fmt(sc.period) + " / " +
                  fmt(sc.models.wheels.inner_period) + " = " + fmt(r) + ")");
      }
    }
  }
  if (root.has("faults")) sc.faults = fault_list(root.at("faults"), sc);
  return sc;
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_text(path), path); }

}  // namespace wmm::sim
