#pragma once
// Benchmark baseline only (never part of control_core or the firmware): the control tick of
// docs/control-law.md §4 (with §4b) written plainly in floating point, as one
// would without fixed point, for a scalar type T (double or float). Written from the spec's
// formulas: no extended-precision accumulators, no tables, libm's sin/cos; Ĵ⁻¹·(ẋ, ẏ, φ̇) by
// eliminating θ̇3 with Ĵ's third row and Cramer's rule on the remaining 2×2 system
// (det = L̂1·L̂2·sin θ2, one division). No heap, no exceptions: it compiles for Cortex-M.
// The robustness options of the core are not modelled (the benchmark runs with them off).
#include <array>
#include <cmath>
#include <cstddef>

namespace wmm::bench {

enum class Law { paper = 0, pe = 1, frozen = 2 };

template <class T>
struct FloatConfig {
  T period{};
  T k1{}, k2{}, k3{}, k4{}, k5{}, k6{};
  std::array<T, 3> gamma{};
  std::array<T, 2> gamma_p{};
  Law law = Law::paper;
  T tau{}, v_n{}, lambda{}, lo{}, hi{};
  std::array<T, 3> L0{};
  T a1_0{}, a2_0{};
};

template <class T>
struct FloatInputs {
  std::array<T, 3> theta{};
  T e1{}, e2{}, e3{}, v_R{}, omega_R{};
};

template <class T>
struct FloatOutputs {
  std::array<T, 3> theta_dot{};
  T v_P{}, omega_P{}, omega_rw{}, omega_lw{};
};

template <class T>
class FloatController {
 public:
  explicit FloatController(const FloatConfig<T>& c) : c_(c) {
    L_ = c.L0;
    a1_ = c.a1_0;
    a2_ = c.a2_0;
    alpha_ = T(1) - std::exp(-c.lambda * c.period);
  }

  FloatOutputs<T> step(const FloatInputs<T>& in) {
    const T pi = T(3.14159265358979323846);
    const T s1 = std::sin(in.theta[0]), c1 = std::cos(in.theta[0]);
    const T s2 = std::sin(in.theta[1]);
    const T t12 = in.theta[0] + in.theta[1], t123 = t12 + in.theta[2];
    const T s12 = std::sin(t12), c12 = std::cos(t12);
    const T s123 = std::sin(t123), c123 = std::cos(t123);
    const T s23 = std::sin(in.theta[1] + in.theta[2]), c23 = std::cos(in.theta[1] + in.theta[2]);
    const T s3 = std::sin(in.theta[2]), c3 = std::cos(in.theta[2]);

    // Section 3: configuration error.
    const T xE = L_[0] * c1 + L_[1] * c12 + L_[2] * c123;
    const T yE = L_[0] * s1 + L_[1] * s12 + L_[2] * s123;
    const T D = (L_[0] + L_[1]) * T(0.70710678118654752) + L_[2];
    const T e4 = xE, e5 = yE - D, e6 = wrap(t123 - pi / T(2), pi);
    const T se6 = std::sin(e6), ce6 = std::cos(e6);

    // 4.1 torch velocity.
    const T wE = in.omega_R + c_.k3 * in.e3;
    const T u = in.v_R * std::cos(in.e3) + c_.k1 * in.e1 + wE * in.e2;
    const T w = in.v_R * std::sin(in.e3) + c_.k2 * in.e2 - wE * in.e1;
    // 4.2 platform law, ω first.
    const T wP = wE + c_.k5 * e5 * u + c_.k6 * se6;
    const T vP = D * wP + u * ce6 + c_.k4 * e4;
    // 4.3 arm law in the moving frame; Rot(θ1+θ2+θ3 − π/2) = Rot(e6).
    const T xd = ce6 * u - se6 * w - vP + wP * yE;
    const T yd = se6 * u + ce6 * w - wP * xE;
    const T pd = wE - wP;
    // θ̇ = Ĵ⁻¹·(ẋ, ẏ, φ̇): θ̇3 = φ̇ − θ̇1 − θ̇2 into rows 1, 2, then Cramer.
    const T a11 = -L_[0] * s1 - L_[1] * s12, a12 = -L_[1] * s12;
    const T a21 = L_[0] * c1 + L_[1] * c12, a22 = L_[1] * c12;
    const T b1 = xd + L_[2] * s123 * pd, b2 = yd - L_[2] * c123 * pd;
    const T inv_det = T(1) / (L_[0] * L_[1] * s2);
    FloatOutputs<T> o;
    o.theta_dot[0] = (b1 * a22 - a12 * b2) * inv_det;
    o.theta_dot[1] = (a11 * b2 - a21 * b1) * inv_det;
    o.theta_dot[2] = pd - o.theta_dot[0] - o.theta_dot[1];
    // 4.4 wheels.
    o.v_P = vP;
    o.omega_P = wP;
    o.omega_rw = a1_ * vP + a2_ * wP;
    o.omega_lw = a1_ * vP - a2_ * wP;

    // 4.5 adaptation with this tick's values.
    const T O1 = wP + o.theta_dot[0], O2 = O1 + o.theta_dot[1], O3 = O2 + o.theta_dot[2];
    L_[0] += c_.period / c_.gamma[0] * O1 * (in.e1 * c23 - in.e2 * s23);
    L_[1] += c_.period / c_.gamma[1] * O2 * (in.e1 * c3 - in.e2 * s3);
    L_[2] += c_.period / c_.gamma[2] * O3 * in.e1;
    if (c_.law == Law::paper) {
      a1_ += c_.period * c_.gamma_p[0] * e4 * vP;
      a2_ += c_.period * c_.gamma_p[1] * wP * (e6 - e4 * D);
    } else if (c_.law == Law::pe) {
      pe_update(in, xE, yE, D, ce6, se6, vP, wP, pi);
    }
    return o;
  }

 private:
  using Row = std::array<T, 2>;
  using Mat = std::array<Row, 3>;

  static T wrap(T a, T pi) {
    while (a > pi) a -= T(2) * pi;
    while (a <= -pi) a += T(2) * pi;
    return a;
  }

  // Section 4b.
  void pe_update(const FloatInputs<T>& in, T xE, T yE, T D, T c, T s, T vP, T wP, T pi) {
    const T sv = vP / rho_, sw = wP / kappa_;  // (â1/a1(0))·v_Pd with â1 = a1(0)/ρ̂
    const Mat Wk = {{{-sv * c, sw * (in.e2 + yE * c - xE * s)},
                     {sv * s, sw * (-in.e1 - yE * s - xE * c)},
                     {T(0), -sw}}};
    const T rho_k = rho_, kappa_k = kappa_;
    const bool skip = !have_prev_ || in.v_R != prev_vR_ || in.omega_R != prev_wR_;
    if (!skip) {
      const std::array<T, 3> e = {in.e1, in.e2, in.e3};
      const std::array<T, 3> K = {c_.k1, c_.k2, c_.k3};
      std::array<T, 3> z{};
      for (std::size_t i = 0; i < 3; ++i) {
        T de = e[i] - prev_e_[i];
        if (i == 2) de = wrap(de, pi);
        z[i] = de / c_.period + K[i] * prev_e_[i] + prev_W_[i][0] * prev_rho_ + prev_W_[i][1] * prev_kappa_;
      }
      if (!filter_started_) {
        zf_ = z;
        Wf_ = prev_W_;
        filter_started_ = true;
      } else {
        for (std::size_t i = 0; i < 3; ++i) {
          zf_[i] += alpha_ * (z[i] - zf_[i]);
          for (std::size_t j = 0; j < 2; ++j) Wf_[i][j] += alpha_ * (prev_W_[i][j] - Wf_[i][j]);
        }
      }
      const std::array<T, 3> S = {T(1), T(1), D * D};
      T m2 = c_.v_n * c_.v_n;
      std::array<T, 3> eps{};
      for (std::size_t i = 0; i < 3; ++i) {
        eps[i] = zf_[i] - (Wf_[i][0] * rho_k + Wf_[i][1] * kappa_k);
        m2 += S[i] * (Wf_[i][0] * Wf_[i][0] + Wf_[i][1] * Wf_[i][1]);
      }
      std::array<T, 2> th = {rho_k, kappa_k};
      for (std::size_t j = 0; j < 2; ++j) {
        T g = T(0);
        for (std::size_t i = 0; i < 3; ++i) g += Wf_[i][j] * S[i] * eps[i];
        th[j] += (c_.period / c_.tau) * g / m2;
        if (th[j] < T(1) / c_.hi) th[j] = T(1) / c_.hi;
        if (th[j] > T(1) / c_.lo) th[j] = T(1) / c_.lo;
      }
      rho_ = th[0];
      kappa_ = th[1];
      a1_ = c_.a1_0 / rho_;
      a2_ = c_.a2_0 / kappa_;
    }
    prev_e_ = {in.e1, in.e2, in.e3};
    prev_vR_ = in.v_R;
    prev_wR_ = in.omega_R;
    prev_W_ = Wk;
    prev_rho_ = rho_k;
    prev_kappa_ = kappa_k;
    have_prev_ = true;
  }

  FloatConfig<T> c_;
  std::array<T, 3> L_{};
  T a1_{}, a2_{};
  T alpha_{};
  // pe state
  T rho_ = T(1), kappa_ = T(1);
  bool have_prev_ = false, filter_started_ = false;
  std::array<T, 3> prev_e_{};
  T prev_vR_{}, prev_wR_{};
  Mat prev_W_{};
  T prev_rho_ = T(1), prev_kappa_ = T(1);
  std::array<T, 3> zf_{};
  Mat Wf_{};
};

}  // namespace wmm::bench
