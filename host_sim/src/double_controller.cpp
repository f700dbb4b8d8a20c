#include "wmm/sim/double_controller.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "wmm/sim/kinematics.hpp"

namespace wmm::sim {

DoubleController::DoubleController(const Scenario& sc)
    : T_(sc.period),
      k_(sc.k),
      gamma_(sc.gamma),
      gamma_p_(sc.gamma_p),
      law_(sc.wheel_law),
      pe_(sc.pe),
      L_(sc.estimates.links),
      a1_(1.0 / sc.estimates.wheel_radius),
      a2_(sc.estimates.half_wheelbase / sc.estimates.wheel_radius),
      a1_0_(a1_),
      a2_0_(a2_) {}

TickOutput DoubleController::step(const TickInput& in) {
  const auto& q = in.theta;
  const double k1 = k_[0], k2 = k_[1], k3 = k_[2], k4 = k_[3], k5 = k_[4], k6 = k_[5];
  const double e1 = in.e1, e2 = in.e2, e3 = in.e3;

  // Configuration error (section 3) with the estimated links.
  const ArmPoint tip = arm_tip(q, L_);
  const double D = home_reach(L_);
  const double psi = torch_relative_heading(q);
  const double e4 = tip.x, e5 = tip.y - D, e6 = wrap_angle(psi);

  // 1. Commanded torch velocity in the torch frame.
  const double w_E = in.omega_R + k3 * e3;
  const double u = in.v_R * std::cos(e3) + k1 * e1 + w_E * e2;
  const double w = in.v_R * std::sin(e3) + k2 * e2 - w_E * e1;
  const double v_E = u;

  // 2. Platform law, ω first.
  const double w_Pd = w_E + k5 * e5 * v_E + k6 * std::sin(e6);
  const double v_Pd = D * w_Pd + v_E * std::cos(e6) + k4 * e4;

  // 3. Arm law in the moving frame, solved with the estimated Jacobian.
  const double cp = std::cos(psi), sp = std::sin(psi);
  const Eigen::Vector3d rhs(cp * u - sp * w - v_Pd + w_Pd * tip.y, sp * u + cp * w - w_Pd * tip.x, w_E - w_Pd);
  const double s1 = std::sin(q[0]), s12 = std::sin(q[0] + q[1]), s123 = std::sin(q[0] + q[1] + q[2]);
  const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]), c123 = std::cos(q[0] + q[1] + q[2]);
  Eigen::Matrix3d J;
  J << -L_[0] * s1 - L_[1] * s12 - L_[2] * s123, -L_[1] * s12 - L_[2] * s123, -L_[2] * s123,
      L_[0] * c1 + L_[1] * c12 + L_[2] * c123, L_[1] * c12 + L_[2] * c123, L_[2] * c123,  //
      1, 1, 1;
  const Eigen::Vector3d qd = J.partialPivLu().solve(rhs);

  TickOutput out;
  out.theta_dot = {qd(0), qd(1), qd(2)};
  out.v_P = v_Pd;
  out.omega_P = w_Pd;
  // 4. Wheel commands.
  out.omega_rw = a1_ * v_Pd + a2_ * w_Pd;
  out.omega_lw = a1_ * v_Pd - a2_ * w_Pd;
  out.e4 = e4;
  out.e5 = e5;
  out.e6 = e6;
  out.L_hat = L_;
  out.r_hat = 1.0 / a1_;
  out.b_hat = a2_ / a1_;

  // 5. Adaptation with this tick's values; the next tick sees the results.
  const std::array<double, 3> beta{q[1] + q[2], q[2], 0.0};
  double Omega = w_Pd;
  std::array<double, 3> L_next = L_;
  for (std::size_t i = 0; i < 3; ++i) {
    Omega += qd(static_cast<Eigen::Index>(i));
    L_next[i] += T_ / gamma_[i] * Omega * (e1 * std::cos(beta[i]) - e2 * std::sin(beta[i]));
  }
  switch (law_) {
    case WheelLaw::paper: {
      const double a1_next = a1_ + T_ * gamma_p_[0] * e4 * v_Pd;
      const double a2_next = a2_ + T_ * gamma_p_[1] * w_Pd * (e6 - e4 * D);
      a1_ = a1_next;
      a2_ = a2_next;
      break;
    }
    case WheelLaw::pe: update_pe(in, tip.x, tip.y, D, e6, v_Pd, w_Pd); break;
    case WheelLaw::frozen: break;
  }
  L_ = L_next;
  return out;
}

void DoubleController::update_pe(const TickInput& in, double x_E, double y_E, double D, double e6, double v_Pd,
                                 double w_Pd) {
  const double c = std::cos(e6), s = std::sin(e6);
  const double sv = (a1_ / a1_0_) * v_Pd, sw = (a2_ / a2_0_) * w_Pd;
  const Mat32 W{{{-sv * c, sw * (in.e2 + y_E * c - x_E * s)},
                 {sv * s, sw * (-in.e1 - y_E * s - x_E * c)},
                 {0.0, -sw}}};
  const Vec3 e{in.e1, in.e2, in.e3};
  const Vec3 n{-k_[0] * in.e1, -k_[1] * in.e2, -k_[2] * in.e3};
  const std::array<double, 2> theta_k = theta_hat_;

  const bool reference_changed = in.v_R != v_R_prev_ || in.omega_R != omega_R_prev_;
  if (have_prev_ && !reference_changed) {
    // 2. Measured regression z = W_{k−1}·θ from the one-tick error difference.
    Vec3 z{};
    for (std::size_t i = 0; i < 3; ++i) {
      const double de = i == 2 ? wrap_angle(e[i] - e_prev_[i]) : e[i] - e_prev_[i];
      z[i] = de / T_ - n_prev_[i] + W_prev_[i][0] * theta_prev_[0] + W_prev_[i][1] * theta_prev_[1];
    }
    // 3. First-order filter of both sides.
    if (!filter_started_) {
      z_f_ = z;
      W_f_ = W_prev_;
      filter_started_ = true;
    } else {
      const double alpha = 1.0 - std::exp(-pe_.lambda * T_);
      for (std::size_t i = 0; i < 3; ++i) {
        z_f_[i] += alpha * (z[i] - z_f_[i]);
        for (std::size_t j = 0; j < 2; ++j) W_f_[i][j] += alpha * (W_prev_[i][j] - W_f_[i][j]);
      }
    }
    // 4. Normalised gradient step, heading row weighted by D̂².
    const std::array<double, 3> S{1.0, 1.0, D * D};
    double m2 = pe_.v_n * pe_.v_n;
    std::array<double, 2> grad{0.0, 0.0};
    for (std::size_t i = 0; i < 3; ++i) {
      const double eps = z_f_[i] - (W_f_[i][0] * theta_k[0] + W_f_[i][1] * theta_k[1]);
      m2 += S[i] * (W_f_[i][0] * W_f_[i][0] + W_f_[i][1] * W_f_[i][1]);
      grad[0] += W_f_[i][0] * S[i] * eps;
      grad[1] += W_f_[i][1] * S[i] * eps;
    }
    // 5. Projection into [1/hi, 1/lo].
    bool clipped = false;
    for (std::size_t j = 0; j < 2; ++j) {
      const double next = theta_k[j] + (T_ / pe_.tau) * grad[j] / m2;
      const double bounded = std::clamp(next, 1.0 / pe_.hi, 1.0 / pe_.lo);
      clipped = clipped || bounded != next;
      theta_hat_[j] = bounded;
    }
    if (clipped) ++pe_clips_;
    a1_ = a1_0_ / theta_hat_[0];
    a2_ = a2_0_ / theta_hat_[1];
  }
  have_prev_ = true;
  e_prev_ = e;
  W_prev_ = W;
  n_prev_ = n;
  theta_prev_ = theta_k;
  v_R_prev_ = in.v_R;
  omega_R_prev_ = in.omega_R;
}

}  // namespace wmm::sim
