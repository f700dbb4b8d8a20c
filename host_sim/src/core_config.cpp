#include "wmm/sim/core_config.hpp"

#include "wmm/sim/quantize.hpp"
#include "wmm/sim/robot.hpp"

namespace wmm::sim {

namespace {

// Scenario and Robot hold the controller settings under the same names.
template <class Settings>
core::Config build_config(const Settings& sc) {
  using namespace core;
  Config c;
  c.period = to_fixed<Period>(sc.period, "control_period_s");
  for (std::size_t i = 0; i < 4; ++i) c.k14[i] = to_fixed<Gain>(sc.k[i], "gains.k[" + std::to_string(i) + "]");
  c.k5 = to_fixed<CurvatureGain>(sc.k[4], "gains.k[4]");
  c.k6 = to_fixed<AngleGain>(sc.k[5], "gains.k[5]");
  for (std::size_t i = 0; i < 3; ++i) c.gamma[i] = to_fixed<Gamma>(sc.gamma[i], "gamma[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < 2; ++i) {
    c.gamma_p[i] = to_fixed<GammaP>(sc.gamma_p[i], "gamma_p[" + std::to_string(i) + "]");
  }
  switch (sc.wheel_law) {
    case sim::WheelLaw::paper: c.wheel_law = core::WheelLaw::paper; break;
    case sim::WheelLaw::pe: c.wheel_law = core::WheelLaw::pe; break;
    case sim::WheelLaw::frozen: c.wheel_law = core::WheelLaw::frozen; break;
  }
  c.pe.tau = to_fixed<TimeConstant>(sc.pe.tau, "pe.tau_s");
  c.pe.v_n = to_fixed<Speed>(sc.pe.v_n, "pe.v_n_mps");
  c.pe.lambda = to_fixed<Gain>(sc.pe.lambda, "pe.lambda_per_s");
  c.pe.lo = to_fixed<Bound>(sc.pe.lo, "pe.bounds[0]");
  c.pe.hi = to_fixed<Bound>(sc.pe.hi, "pe.bounds[1]");
  for (std::size_t i = 0; i < 3; ++i) {
    c.initial.links[i] = to_fixed<Length>(sc.estimates.links[i], "estimates.link_lengths_m[" + std::to_string(i) + "]");
  }
  c.initial.a1 = to_fixed<InvLength>(1.0 / sc.estimates.wheel_radius, "1/estimates.wheel_radius_m");
  c.initial.a2 = to_fixed<Ratio>(sc.estimates.half_wheelbase / sc.estimates.wheel_radius,
                                 "estimates.half_wheelbase_m/wheel_radius_m");
  const RobustnessOptions& r = sc.robustness;
  c.robustness.project_links = r.project_links;
  c.robustness.link_min = to_fixed<Length>(r.link_min, "robustness.link_bounds_m[0]");
  c.robustness.link_max = to_fixed<Length>(r.link_max, "robustness.link_bounds_m[1]");
  c.robustness.singularity_guard = r.singularity_guard;
  c.robustness.sin_theta2_min = to_fixed<Unit>(r.sin_theta2_min, "robustness.sin_theta2_min");
  c.robustness.limit_joint_rates = r.limit_joint_rates;
  c.robustness.joint_rate_max = to_fixed<Rate>(r.joint_rate_max, "robustness.joint_rate_max_rad_s");
  c.robustness.limit_wheel_rates = r.limit_wheel_rates;
  c.robustness.wheel_rate_max = to_fixed<WheelRate>(r.wheel_rate_max, "robustness.wheel_rate_max_rad_s");
  return c;
}

}  // namespace

core::Config core_config(const Scenario& sc) { return build_config(sc); }
core::Config core_config(const Robot& robot) { return build_config(robot); }

core::Inputs quantize_inputs(const TickInput& in) {
  using namespace core;
  Inputs q;
  for (std::size_t i = 0; i < 3; ++i) q.theta[i] = to_fixed<Angle>(in.theta[i], "theta" + std::to_string(i + 1));
  q.e1 = to_fixed<SeamError>(in.e1, "e1");
  q.e2 = to_fixed<SeamError>(in.e2, "e2");
  q.e3 = to_fixed<Angle>(in.e3, "e3");
  q.v_R = to_fixed<Speed>(in.v_R, "v_R");
  q.omega_R = to_fixed<Rate>(in.omega_R, "omega_R");
  return q;
}

TickOutput to_tick_output(const core::Outputs& o) {
  TickOutput t;
  RawOutputs raw;
  for (std::size_t i = 0; i < 3; ++i) {
    t.theta_dot[i] = to_double(o.theta_dot[i]);
    raw.theta_dot[i] = o.theta_dot[i].raw();
    t.L_hat[i] = to_double(o.used.links[i]);
    raw.links[i] = o.used.links[i].raw();
  }
  t.v_P = to_double(o.v_P);
  t.omega_P = to_double(o.omega_P);
  t.omega_rw = to_double(o.omega_rw);
  t.omega_lw = to_double(o.omega_lw);
  t.e4 = to_double(o.e4);
  t.e5 = to_double(o.e5);
  t.e6 = to_double(o.e6);
  const double a1 = to_double(o.used.a1), a2 = to_double(o.used.a2);
  t.r_hat = 1.0 / a1;
  t.b_hat = a2 / a1;
  t.flags = o.flags;
  raw.v_P = o.v_P.raw();
  raw.omega_P = o.omega_P.raw();
  raw.omega_rw = o.omega_rw.raw();
  raw.omega_lw = o.omega_lw.raw();
  raw.e4 = o.e4.raw();
  raw.e5 = o.e5.raw();
  raw.e6 = o.e6.raw();
  raw.a1 = o.used.a1.raw();
  raw.a2 = o.used.a2.raw();
  raw.flags = o.flags;
  raw.saturations = o.saturations;
  t.raw = raw;
  return t;
}

}  // namespace wmm::sim
