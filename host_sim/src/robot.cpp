// Strict loader for wmm-robot/1 (docs/robot.md): the scenario loader's checks (json_check.hpp,
// controller_keys.hpp), then what the board would refuse: a value that does not fit its
// fixed-point word, core::validate, the board's scheduler.
#include "wmm/sim/robot.hpp"

#include <cmath>
#include <stdexcept>

#include "controller_keys.hpp"
#include "json_check.hpp"
#include "wmm/fw/schedule.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/quantize.hpp"

namespace wmm::sim {
namespace {

using namespace json_check;

std::uint16_t ticks(const Node& n, std::uint64_t min = 0) {
  const auto v = static_cast<std::uint16_t>(n.whole(65535));
  if (v < min) n.fail("must be >= " + std::to_string(min) + " (is " + std::to_string(v) + ")");
  return v;
}

void supervisor_keys(const Node& n, SupervisorSettings& s) {
  n.expect_object({"auto_start", "arm_ticks", "seam_ride_through_ticks", "reach_limit_rad", "max_reach_ticks",
                   "following_limit_rad", "max_following_ticks", "max_saturated_ticks", "max_singular_ticks",
                   "encoder_glitch_counts", "encoder_glitch_periods", "encoder_stuck_periods",
                   "encoder_stuck_min_speed_rad_s"});
  if (n.has("auto_start")) s.auto_start = n.at("auto_start").boolean();
  if (n.has("arm_ticks")) s.arm_ticks = ticks(n.at("arm_ticks"));
  if (n.has("seam_ride_through_ticks")) s.seam_ride_through_ticks = ticks(n.at("seam_ride_through_ticks"));
  // The arm's envelope around home is what the core's formats are sized for (core/envelope.hpp).
  const double envelope = 0.3;
  if (n.has("reach_limit_rad")) {
    const Node r = n.at("reach_limit_rad");
    s.reach_limit = r.positive();
    if (s.reach_limit > envelope) r.fail("must be <= 0.3 rad, the core's operating envelope (is " + fmt(s.reach_limit) + ")");
  }
  if (n.has("max_reach_ticks")) s.max_reach_ticks = ticks(n.at("max_reach_ticks"));
  if (n.has("following_limit_rad")) {
    const Node f = n.at("following_limit_rad");
    s.following_limit = f.positive();
    if (s.following_limit > envelope) f.fail("must be <= 0.3 rad (is " + fmt(s.following_limit) + ")");
  }
  if (n.has("max_following_ticks")) s.max_following_ticks = ticks(n.at("max_following_ticks"));
  if (n.has("max_saturated_ticks")) s.max_saturated_ticks = ticks(n.at("max_saturated_ticks"));
  if (n.has("max_singular_ticks")) s.max_singular_ticks = ticks(n.at("max_singular_ticks"));
  if (n.has("encoder_glitch_counts")) {
    const Node c = n.at("encoder_glitch_counts");
    s.encoder_glitch_counts = static_cast<std::int32_t>(c.whole(1e6));
    if (s.encoder_glitch_counts < 1) c.fail("must be >= 1");
  }
  if (n.has("encoder_glitch_periods")) s.encoder_glitch_periods = ticks(n.at("encoder_glitch_periods"), 1);
  if (n.has("encoder_stuck_periods")) s.encoder_stuck_periods = ticks(n.at("encoder_stuck_periods"), 1);
  if (n.has("encoder_stuck_min_speed_rad_s")) s.encoder_stuck_min_speed = n.at("encoder_stuck_min_speed_rad_s").positive();
}

// The value must fit the fixed-point word the board receives it in.
template <class T>
void fits(const Robot& r, const std::string& pointer, double v) {
  try {
    (void)to_fixed<T>(v, pointer);
  } catch (const std::out_of_range&) {
    throw ScenarioError(r.file + ": " + pointer + ": does not fit the core's fixed-point word (|value| < " +
                        fmt(std::ldexp(1.0, 31 - T::kFrac)) + ", is " + fmt(v) + ")");
  }
}

void check_words(const Robot& r) {
  using namespace core;
  fits<Period>(r, "/control_period_s", r.period);
  for (std::size_t i = 0; i < 4; ++i) fits<Gain>(r, "/gains/k/" + std::to_string(i), r.k[i]);
  fits<CurvatureGain>(r, "/gains/k/4", r.k[4]);
  fits<AngleGain>(r, "/gains/k/5", r.k[5]);
  for (std::size_t i = 0; i < 3; ++i) fits<Gamma>(r, "/adaptation/gamma/" + std::to_string(i), r.gamma[i]);
  for (std::size_t i = 0; i < 2; ++i) fits<GammaP>(r, "/adaptation/gamma_p/" + std::to_string(i), r.gamma_p[i]);
  fits<TimeConstant>(r, "/adaptation/pe/tau_s", r.pe.tau);
  fits<Speed>(r, "/adaptation/pe/v_n_mps", r.pe.v_n);
  fits<Gain>(r, "/adaptation/pe/lambda_per_s", r.pe.lambda);
  fits<Bound>(r, "/adaptation/pe/bounds/0", r.pe.lo);
  fits<Bound>(r, "/adaptation/pe/bounds/1", r.pe.hi);
  for (std::size_t i = 0; i < 3; ++i) fits<Length>(r, "/estimates/link_lengths_m/" + std::to_string(i), r.estimates.links[i]);
  // The board holds â1 = 1/r̂ and â2 = b̂/r̂.
  fits<InvLength>(r, "/estimates/wheel_radius_m", 1.0 / r.estimates.wheel_radius);
  fits<Ratio>(r, "/estimates/half_wheelbase_m", r.estimates.half_wheelbase / r.estimates.wheel_radius);
  fits<Length>(r, "/robustness/link_bounds_m/0", r.robustness.link_min);
  fits<Length>(r, "/robustness/link_bounds_m/1", r.robustness.link_max);
  fits<Unit>(r, "/robustness/sin_theta2_min", r.robustness.sin_theta2_min);
  fits<Rate>(r, "/robustness/joint_rate_max_rad_s", r.robustness.joint_rate_max);
  fits<WheelRate>(r, "/robustness/wheel_rate_max_rad_s", r.robustness.wheel_rate_max);
  fits<Angle>(r, "/supervisor/reach_limit_rad", r.supervisor.reach_limit);
  fits<Angle>(r, "/supervisor/following_limit_rad", r.supervisor.following_limit);
  fits<WheelRate>(r, "/supervisor/encoder_stuck_min_speed_rad_s", r.supervisor.encoder_stuck_min_speed);
}



// Where a core::validate verdict points in the file, and what the core needs there.
struct Refusal {
  const char* pointer;
  const char* need;
};

Refusal refusal(core::ConfigError e) {
  using E = core::ConfigError;
  switch (e) {
    case E::kPeriod: return {"/control_period_s", "must be in [1/1024, 0.5] s"};
    case E::kGainK: return {"/gains/k", "k1..k4 must be > 0"};
    case E::kGainK5: return {"/gains/k/4", "must be > 0"};
    case E::kGainK6: return {"/gains/k/5", "must be > 0"};
    case E::kGamma: return {"/adaptation/gamma", "each must be > 1/16"};
    case E::kGammaP: return {"/adaptation/gamma_p", "must be > 0 with T·γP1 < 2048 s and T·γP2 < 8 s"};
    case E::kWheelLaw: return {"/adaptation/wheel_law", "must be paper, pe or frozen"};
    case E::kPeTau: return {"/adaptation/pe/tau_s", "must be > control_period_s and > 1/64 s"};
    case E::kPeVn: return {"/adaptation/pe/v_n_mps", "must be > 0"};
    case E::kPeLambda: return {"/adaptation/pe/lambda_per_s", "must be > 0 with lambda_per_s · control_period_s < 1"};
    case E::kPeBounds: return {"/adaptation/pe/bounds", "need 0.25 < lower < 1 < upper < 4"};
    case E::kInitialLinks: return {"/estimates/link_lengths_m", "each must be in [1/32, 2] m"};
    case E::kInitialA1: return {"/estimates/wheel_radius_m", "must be > 0"};
    case E::kInitialA2: return {"/estimates/half_wheelbase_m", "must be > 0"};
    case E::kLinkBounds: return {"/robustness/link_bounds_m", "need 1/32 m <= lower < upper <= 2 m with project_links"};
    case E::kSinTheta2Min: return {"/robustness/sin_theta2_min", "must be in (1/64, 1) with singularity_guard"};
    case E::kJointRateMax: return {"/robustness/joint_rate_max_rad_s", "must be > 0 with limit_joint_rates"};
    case E::kWheelRateMax: return {"/robustness/wheel_rate_max_rad_s", "must be > 0 with limit_wheel_rates"};
    case E::kOk:
    case E::kSwitches: break;
  }
  return {"", "is refused"};
}

// Where a wire::validate(BoardLimits) verdict points in the file, and what the board needs there.
Refusal limits_refusal(wire::LimitsError e) {
  using E = wire::LimitsError;
  switch (e) {
    case E::kReachLimit: return {"/supervisor/reach_limit_rad", "must be in (0, 0.3] rad as a fixed-point angle"};
    case E::kFollowingLimit: return {"/supervisor/following_limit_rad", "must be in (0, 0.3] rad as a fixed-point angle"};
    case E::kEncoderGlitchCounts: return {"/supervisor/encoder_glitch_counts", "must be >= 1"};
    case E::kEncoderGlitchPeriods: return {"/supervisor/encoder_glitch_periods", "must be >= 1"};
    case E::kEncoderStuckPeriods: return {"/supervisor/encoder_stuck_periods", "must be >= 1"};
    case E::kEncoderStuckMinSpeed: return {"/supervisor/encoder_stuck_min_speed_rad_s", "must be > 0 as a fixed-point wheel rate"};
    case E::kOk:
    case E::kSwitches: break;
  }
  return {"/supervisor", "is refused"};
}

void check_board(const Robot& r) {
  check_words(r);
  const core::Config c = core_config(r);
  const core::ConfigError err = core::validate(c);
  if (err != core::ConfigError::kOk) {
    const Refusal why = refusal(err);
    throw ScenarioError(r.file + ": " + why.pointer + ": the board refuses it (core::validate, field " +
                        core::config_field_name(err) + "): " + why.need);
  }
  const wire::LimitsError limits_err = wire::validate(board_limits(r));
  if (limits_err != wire::LimitsError::kOk) {
    const Refusal why = limits_refusal(limits_err);
    throw ScenarioError(r.file + ": " + why.pointer + ": the board refuses it (wire::validate, field " +
                        wire::limits_field_name(limits_err) + "): " + why.need);
  }
  fw::PeriodicSchedule schedule({fw::kBoardSchedulerHz, 0, fw::kBoardWatchdogMs});
  if (schedule.set_period(c.period) != core::ConfigError::kOk) {
    throw ScenarioError(r.file + ": /control_period_s: the board's scheduler refuses it: must be a whole number of " +
                        std::to_string(1000 / fw::kBoardSchedulerHz) + " ms scheduler ticks, at most " +
                        std::to_string(fw::kBoardWatchdogMs / 2) + " ms (half the watchdog timeout) (is " +
                        fmt(r.period) + " s)");
  }
}

}  // namespace

Robot parse_robot(const std::string& text, const std::string& file, bool board_checks) {
  const json j = parse_json(text, file);
  Robot r;
  r.file = file;
  const Node root(j, "", r.file);
  if (!j.is_object()) root.fail("must be an object");
  const Node schema = root.at("schema");
  if (schema.string() != "wmm-robot/1") schema.fail("must be \"wmm-robot/1\" (is \"" + schema.string() + "\")");
  root.expect_object({"schema", "name", "control_period_s", "gains", "adaptation", "estimates", "robustness",
                      "supervisor"});
  const Node name = root.at("name");
  r.name = name.string();
  if (r.name.empty()) name.fail("must not be empty");
  controller_keys(root, r, /*complete=*/true, /*law_required=*/true);
  if (root.has("supervisor")) supervisor_keys(root.at("supervisor"), r.supervisor);
  if (board_checks) check_board(r);
  return r;
}

wire::BoardLimits board_limits(const Robot& r) {
  const SupervisorSettings& s = r.supervisor;
  wire::BoardLimits l;
  l.auto_start = s.auto_start;
  l.arm_ticks = s.arm_ticks;
  l.seam_ride_through_ticks = s.seam_ride_through_ticks;
  l.reach_limit = to_fixed<core::Angle>(s.reach_limit, "supervisor.reach_limit_rad");
  l.max_reach_ticks = s.max_reach_ticks;
  l.following_limit = to_fixed<core::Angle>(s.following_limit, "supervisor.following_limit_rad");
  l.max_following_ticks = s.max_following_ticks;
  l.max_saturated_ticks = s.max_saturated_ticks;
  l.max_singular_ticks = s.max_singular_ticks;
  l.encoder_glitch_counts = s.encoder_glitch_counts;
  l.encoder_glitch_periods = s.encoder_glitch_periods;
  l.encoder_stuck_periods = s.encoder_stuck_periods;
  l.encoder_stuck_min_speed = to_fixed<core::WheelRate>(s.encoder_stuck_min_speed, "supervisor.encoder_stuck_min_speed_rad_s");
  return l;
}

Robot load_robot(const std::string& path, bool board_checks) { return parse_robot(read_text(path), path, board_checks); }

Robot robot_of(const Scenario& sc) {
  Robot r;
  r.file = sc.file;
  r.name = sc.name;
  r.period = sc.period;
  r.k = sc.k;
  r.gamma = sc.gamma;
  r.gamma_p = sc.gamma_p;
  r.wheel_law = sc.wheel_law;
  r.pe = sc.pe;
  r.estimates = sc.estimates;
  r.robustness = sc.robustness;
  check_board(r);
  return r;
}

}  // namespace wmm::sim
