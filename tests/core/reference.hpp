#pragma once
// Independent double-precision evaluation of control-law.md section 4, written from the spec
// formulas (not from the fixed-point code): the tests compare each equation group with it.
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace wmm::core::ref {

constexpr double kPi = 3.14159265358979323846;

inline double wrap(double a) {
  double r = std::remainder(a, 2.0 * kPi);  // [−π, π]
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

struct Gains {
  double k1, k2, k3, k4, k5, k6;
  std::array<double, 3> gamma;
  std::array<double, 2> gamma_p;
  double T;
};

struct In {
  std::array<double, 3> th;
  double e1, e2, e3, vR, wR;
};

struct Est {
  std::array<double, 3> L;
  double a1, a2;
};

struct Tick {
  double xE, yE, D, e4, e5, e6;
  double wE, u, w;
  double wP, vP;
  double xd, yd, pd;           // moving-frame target (ẋ, ẏ, φ̇)
  std::array<double, 3> thd;   // Ĵ⁻¹ solve
  double wr, wl;
  std::array<std::array<double, 3>, 3> J;
};

// Arm Jacobian J(θ, L) of section 1.
inline std::array<std::array<double, 3>, 3> jacobian(const std::array<double, 3>& th, const std::array<double, 3>& L) {
  const double t1 = th[0], t12 = th[0] + th[1], t123 = th[0] + th[1] + th[2];
  return {{{-L[0] * std::sin(t1) - L[1] * std::sin(t12) - L[2] * std::sin(t123),
            -L[1] * std::sin(t12) - L[2] * std::sin(t123), -L[2] * std::sin(t123)},
           {L[0] * std::cos(t1) + L[1] * std::cos(t12) + L[2] * std::cos(t123),
            L[1] * std::cos(t12) + L[2] * std::cos(t123), L[2] * std::cos(t123)},
           {1.0, 1.0, 1.0}}};
}

// Gaussian elimination with partial pivoting (a generic solve, not the closed form).
inline std::array<double, 3> solve(std::array<std::array<double, 3>, 3> A, std::array<double, 3> b) {
  for (std::size_t c = 0; c < 3; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < 3; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[p][c])) p = r;
    std::swap(A[c], A[p]);
    std::swap(b[c], b[p]);
    for (std::size_t r = c + 1; r < 3; ++r) {
      const double f = A[r][c] / A[c][c];
      for (std::size_t k = c; k < 3; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  std::array<double, 3> x{};
  for (std::size_t r = 3; r-- > 0;) {
    double s = b[r];
    for (std::size_t k = r + 1; k < 3; ++k) s -= A[r][k] * x[k];
    x[r] = s / A[r][r];
  }
  return x;
}

// Steps 1–4 of section 4 (the outputs of one tick).
inline Tick outputs(const In& in, const Est& est, const Gains& g) {
  Tick t{};
  const auto& L = est.L;
  const double t1 = in.th[0], t12 = in.th[0] + in.th[1], t123 = in.th[0] + in.th[1] + in.th[2];
  t.xE = L[0] * std::cos(t1) + L[1] * std::cos(t12) + L[2] * std::cos(t123);
  t.yE = L[0] * std::sin(t1) + L[1] * std::sin(t12) + L[2] * std::sin(t123);
  t.D = L[0] * std::sin(3.0 * kPi / 4.0) + L[1] * std::sin(kPi / 4.0) + L[2];
  t.e4 = t.xE;
  t.e5 = t.yE - t.D;
  t.e6 = wrap(t123 - kPi / 2.0);
  t.wE = in.wR + g.k3 * in.e3;
  t.u = in.vR * std::cos(in.e3) + g.k1 * in.e1 + t.wE * in.e2;
  t.w = in.vR * std::sin(in.e3) + g.k2 * in.e2 - t.wE * in.e1;
  const double vE = t.u;
  t.wP = t.wE + g.k5 * t.e5 * vE + g.k6 * std::sin(t.e6);
  t.vP = t.D * t.wP + vE * std::cos(t.e6) + g.k4 * t.e4;
  const double rot = t123 - kPi / 2.0;
  t.xd = std::cos(rot) * t.u - std::sin(rot) * t.w - t.vP - t.wP * (-t.yE);
  t.yd = std::sin(rot) * t.u + std::cos(rot) * t.w - t.wP * t.xE;
  t.pd = t.wE - t.wP;
  t.J = jacobian(in.th, L);
  t.thd = solve(t.J, {t.xd, t.yd, t.pd});
  t.wr = est.a1 * t.vP + est.a2 * t.wP;
  t.wl = est.a1 * t.vP - est.a2 * t.wP;
  return t;
}

// Step 5, link lengths (eq. 29).
inline std::array<double, 3> link_update(const In& in, const Est& est, const Tick& t, const Gains& g,
                                         const std::array<double, 3>& thd) {
  const std::array<double, 3> beta = {in.th[1] + in.th[2], in.th[2], 0.0};
  const std::array<double, 3> Om = {t.wP + thd[0], t.wP + thd[0] + thd[1], t.wP + thd[0] + thd[1] + thd[2]};
  std::array<double, 3> L = est.L;
  for (std::size_t i = 0; i < 3; ++i) {
    L[i] += g.T * (1.0 / g.gamma[i]) * Om[i] * (in.e1 * std::cos(beta[i]) - in.e2 * std::sin(beta[i]));
  }
  return L;
}

// Step 5, wheel law `paper` (eqs. 47, 48 as printed).
inline std::array<double, 2> paper_update(const Est& est, const Tick& t, const Gains& g) {
  return {est.a1 + g.T * g.gamma_p[0] * t.e4 * t.vP, est.a2 + g.T * g.gamma_p[1] * t.wP * (t.e6 - t.e4 * t.D)};
}

// Section 4b, the pe identifier with its memory.
struct Pe {
  double tau = 0.5, vn = 0.0075, lambda = 5.0, lo = 0.7, hi = 1.4;
  double a10 = 0, a20 = 0;
  double rho = 1, kappa = 1;
  bool have_prev = false, filter_started = false;
  std::array<double, 3> e_prev{};
  double vR_prev = 0, wR_prev = 0;
  std::array<std::array<double, 2>, 3> W_prev{};
  double rho_prev = 1, kappa_prev = 1;
  std::array<double, 3> zf{};
  std::array<std::array<double, 2>, 3> Wf{};
  int clips = 0;

  [[nodiscard]] double a1() const { return a10 / rho; }
  [[nodiscard]] double a2() const { return a20 / kappa; }

  static std::array<std::array<double, 2>, 3> regressor(const In& in, const Tick& t, double a1, double a2,
                                                        double a10, double a20) {
    const double c = std::cos(t.e6), s = std::sin(t.e6);
    const double sv = (a1 / a10) * t.vP, sw = (a2 / a20) * t.wP;
    return {{{-sv * c, sw * (in.e2 + t.yE * c - t.xE * s)},
             {sv * s, sw * (-in.e1 - t.yE * s - t.xE * c)},
             {0.0, -sw}}};
  }

  // Returns {skipped, clipped}.
  std::array<bool, 2> update(const In& in, const Tick& t, const Gains& g) {
    const auto Wk = regressor(in, t, a1(), a2(), a10, a20);
    const double rho_k = rho, kappa_k = kappa;
    bool skipped = !have_prev || in.vR != vR_prev || in.wR != wR_prev;
    bool clipped = false;
    if (!skipped) {
      const std::array<double, 3> e = {in.e1, in.e2, in.e3};
      const std::array<double, 3> K = {g.k1, g.k2, g.k3};
      std::array<double, 3> z{};
      for (std::size_t i = 0; i < 3; ++i) {
        double de = e[i] - e_prev[i];
        if (i == 2) de = wrap(de);
        const double n_prev = -K[i] * e_prev[i];
        z[i] = de / g.T - n_prev + W_prev[i][0] * rho_prev + W_prev[i][1] * kappa_prev;
      }
      const double alpha = 1.0 - std::exp(-lambda * g.T);
      if (!filter_started) {
        zf = z;
        Wf = W_prev;
        filter_started = true;
      } else {
        for (std::size_t i = 0; i < 3; ++i) {
          zf[i] += alpha * (z[i] - zf[i]);
          for (std::size_t j = 0; j < 2; ++j) Wf[i][j] += alpha * (W_prev[i][j] - Wf[i][j]);
        }
      }
      const std::array<double, 3> S = {1.0, 1.0, t.D * t.D};
      std::array<double, 3> eps{};
      double m2 = vn * vn;
      for (std::size_t i = 0; i < 3; ++i) {
        eps[i] = zf[i] - (Wf[i][0] * rho_k + Wf[i][1] * kappa_k);
        m2 += S[i] * (Wf[i][0] * Wf[i][0] + Wf[i][1] * Wf[i][1]);
      }
      std::array<double, 2> th = {rho_k, kappa_k};
      for (std::size_t j = 0; j < 2; ++j) {
        double gj = 0;
        for (std::size_t i = 0; i < 3; ++i) gj += Wf[i][j] * S[i] * eps[i];
        th[j] += (g.T / tau) * gj / m2;
        if (th[j] < 1.0 / hi) { th[j] = 1.0 / hi; clipped = true; }
        if (th[j] > 1.0 / lo) { th[j] = 1.0 / lo; clipped = true; }
      }
      if (clipped) ++clips;
      rho = th[0];
      kappa = th[1];
    }
    e_prev = {in.e1, in.e2, in.e3};
    vR_prev = in.vR;
    wR_prev = in.wR;
    W_prev = Wk;
    rho_prev = rho_k;
    kappa_prev = kappa_k;
    have_prev = true;
    return {skipped, clipped};
  }
};

}  // namespace wmm::core::ref
