#pragma once
// The controller keys a scenario and a `wmm-robot/1` file share (control_period_s, gains,
// adaptation, estimates, robustness), read with the json_check toolkit into either a Scenario
// or a Robot (the same member names). `complete`: every required key must be there (a robot
// file, a scenario without a robot); otherwise each key present overrides (a scenario naming a
// robot file).
#include <string>

#include "json_check.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim::json_check {

inline WheelLaw wheel_law(const Node& n) {
  const std::string s = n.string();
  if (s == "paper") return WheelLaw::paper;
  if (s == "pe") return WheelLaw::pe;
  if (s == "frozen") return WheelLaw::frozen;
  n.fail("unknown wheel_law \"" + s + "\" (expected \"paper\", \"pe\" or \"frozen\")");
}

inline void pe_params(const Node& n, PeParams& p) {
  n.expect_object({"tau_s", "v_n_mps", "lambda_per_s", "bounds"});
  if (n.has("tau_s")) p.tau = n.at("tau_s").positive();
  if (n.has("v_n_mps")) p.v_n = n.at("v_n_mps").positive();
  if (n.has("lambda_per_s")) p.lambda = n.at("lambda_per_s").positive();
  if (n.has("bounds")) {
    const Node b = n.at("bounds");
    const auto lohi = b.numbers<2>(positive);
    if (!(lohi[0] <= 1.0)) b.at(std::size_t{0}).fail("lower bound must be <= 1 (is " + fmt(lohi[0]) + ")");
    if (!(lohi[1] >= 1.0)) b.at(std::size_t{1}).fail("upper bound must be >= 1 (is " + fmt(lohi[1]) + ")");
    if (!(lohi[0] < lohi[1])) b.fail("lower bound must be below the upper bound");
    p.lo = lohi[0];
    p.hi = lohi[1];
  }
}

inline void robustness_keys(const Node& n, RobustnessOptions& r) {
  n.expect_object({"project_links", "link_bounds_m", "singularity_guard", "sin_theta2_min", "limit_joint_rates",
                   "joint_rate_max_rad_s", "limit_wheel_rates", "wheel_rate_max_rad_s"});
  if (n.has("project_links")) r.project_links = n.at("project_links").boolean();
  if (n.has("link_bounds_m")) {
    const Node b = n.at("link_bounds_m");
    const auto lohi = b.numbers<2>(positive);
    if (!(lohi[0] < lohi[1])) b.fail("lower bound must be below the upper bound");
    r.link_min = lohi[0];
    r.link_max = lohi[1];
  }
  if (n.has("singularity_guard")) r.singularity_guard = n.at("singularity_guard").boolean();
  if (n.has("sin_theta2_min")) r.sin_theta2_min = n.at("sin_theta2_min").positive();
  if (n.has("limit_joint_rates")) r.limit_joint_rates = n.at("limit_joint_rates").boolean();
  if (n.has("joint_rate_max_rad_s")) r.joint_rate_max = n.at("joint_rate_max_rad_s").positive();
  if (n.has("limit_wheel_rates")) r.limit_wheel_rates = n.at("limit_wheel_rates").boolean();
  if (n.has("wheel_rate_max_rad_s")) r.wheel_rate_max = n.at("wheel_rate_max_rad_s").positive();
}

// `law_required`: a robot file must say its wheel law (a scenario defaults to the paper's).
template <class T>
void controller_keys(const Node& root, T& out, bool complete, bool law_required) {
  if (complete || root.has("control_period_s")) {
    const Node period = root.at("control_period_s");
    out.period = period.positive();
    // 1 s is far beyond any sensible tick and keeps T inside the core's Period format (±2 s).
    if (out.period > 1.0) period.fail("must be <= 1 s (is " + fmt(out.period) + ")");
  }
  if (complete || root.has("gains")) {
    const Node gains = root.at("gains");
    gains.expect_object({"k"});
    if (complete || gains.has("k")) out.k = gains.at("k").numbers<6>(positive);
  }
  if (complete || root.has("adaptation")) {
    const Node adaptation = root.at("adaptation");
    adaptation.expect_object({"gamma", "gamma_p", "wheel_law", "pe"});
    if (complete || adaptation.has("gamma")) out.gamma = adaptation.at("gamma").numbers<3>(positive);
    if (complete || adaptation.has("gamma_p")) out.gamma_p = adaptation.at("gamma_p").numbers<2>(non_negative);
    if ((complete && law_required) || adaptation.has("wheel_law")) out.wheel_law = wheel_law(adaptation.at("wheel_law"));
    if (adaptation.has("pe")) pe_params(adaptation.at("pe"), out.pe);
  }
  if (complete || root.has("estimates")) {
    const Node estimates = root.at("estimates");
    estimates.expect_object({"link_lengths_m", "wheel_radius_m", "half_wheelbase_m"});
    if (complete || estimates.has("link_lengths_m")) out.estimates.links = estimates.at("link_lengths_m").numbers<3>(positive);
    if (complete || estimates.has("wheel_radius_m")) out.estimates.wheel_radius = estimates.at("wheel_radius_m").positive();
    if (complete || estimates.has("half_wheelbase_m")) {
      out.estimates.half_wheelbase = estimates.at("half_wheelbase_m").positive();
    }
  }
  if (root.has("robustness")) robustness_keys(root.at("robustness"), out.robustness);
}

}  // namespace wmm::sim::json_check
