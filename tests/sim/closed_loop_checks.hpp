#pragma once
// Issue 3's closed-loop figures on the paper scenario, asserted the same way for every
// controller backend (the double reference and the fixed-point core).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "wmm/sim/runner.hpp"

namespace wmm::sim::test {

inline std::vector<TraceRow> trace_of(const Scenario& sc, ControllerBackend& backend) {
  std::vector<TraceRow> rows;
  RunOptions opt;
  opt.on_row = [&rows](const TraceRow& r) { rows.push_back(r); };
  (void)run(sc, backend, opt);
  return rows;
}

// Law paper, control-law.md §4a: e1 settles at v_R·(r̂/r − 1)/k1 (about 0.5 mm); e2, e3 go to zero.
inline void expect_section4a_lag(const Scenario& sc, const std::vector<TraceRow>& rows, const char* who) {
  const TraceRow& end = rows.back();
  const double predicted = sc.speed * (end.r_hat / sc.plant.wheel_radius - 1) / sc.k[0];
  std::printf("%s, paper law: e1(%g s) = %.4f mm, v_R(r̂/r−1)/k1 = %.4f mm, r̂ = %.4f mm\n", who, end.t,
              end.e[0] * 1e3, predicted * 1e3, end.r_hat * 1e3);
  EXPECT_GT(end.e[0], 0.4e-3);
  EXPECT_LT(end.e[0], 0.6e-3);
  EXPECT_NEAR(end.e[0], predicted, 0.05 * predicted);
  EXPECT_NEAR(rows[rows.size() - 1001].e[0], end.e[0], 1e-6);  // steady over the last 10 s
  EXPECT_LT(std::abs(end.e[1]), 1e-5);
  EXPECT_LT(std::abs(end.e[2]), 1e-5);
}

// Law pe: |e1|, |e2| < 0.1 mm and |e3| < 1 mrad from 10 s on, r̂ within 1 % at the end.
inline void expect_pe_figures(const Scenario& sc, const std::vector<TraceRow>& rows, const char* who) {
  double max_e12 = 0, max_e3 = 0;
  for (const TraceRow& r : rows) {
    if (r.t < 10.0 - 1e-9) continue;
    max_e12 = std::max({max_e12, std::abs(r.e[0]), std::abs(r.e[1])});
    max_e3 = std::max(max_e3, std::abs(r.e[2]));
  }
  const double r_err = (rows.back().r_hat - sc.plant.wheel_radius) / sc.plant.wheel_radius;
  std::printf("%s, pe: from 10 s max |e1|,|e2| = %.2e m, max |e3| = %.2e rad; r̂(%g s) error %+.4f %%\n", who,
              max_e12, max_e3, rows.back().t, 100 * r_err);
  EXPECT_LT(max_e12, 1e-4);
  EXPECT_LT(max_e3, 1e-3);
  EXPECT_LT(std::abs(r_err), 0.01);
}

}  // namespace wmm::sim::test
