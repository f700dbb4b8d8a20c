// Runner and CLI: trace layout (columns, rows 0..N, t = k·T), reference stop at the seam end,
// summary figures against an independent scan of the trace, whole-file output.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim_test_util.hpp"
#include "wmm/sim/backends.hpp"
#include "wmm/sim/double_controller.hpp"
#include "wmm/sim/runner.hpp"

namespace wmm::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

TEST(Runner, CliWritesTraceWithSpecColumnsAndSummary) {
  const fs::path dir = test::scratch("cli_run");
  std::string output;
  const int status = test::run_wmm_sim("run " + test::scenario_path("slow-tick") + " --out " + (dir / "out").string() +
                                           " --controller double --quiet",
                                       output, dir);
  ASSERT_EQ(status, 0) << output;
  EXPECT_NE(output.find("e1 [mm]"), std::string::npos) << output;
  EXPECT_EQ(output.find("wmm-sim:"), std::string::npos) << "--quiet printed to stderr:\n" << output;

  std::ifstream csv(dir / "out" / "trace.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = split(line);
  const char* spec[] = {"t", "e1", "e2", "e3", "e4", "e5", "e6", "L1_hat", "L2_hat", "L3_hat", "r_hat", "b_hat",
                        "X_E", "Y_E", "Phi_E", "X_P", "Y_P", "Phi_P", "X_R", "Y_R", "Phi_R", "theta1", "theta2",
                        "theta3", "theta1_dot_cmd", "theta2_dot_cmd", "theta3_dot_cmd", "v_P_cmd", "omega_P_cmd",
                        "omega_rw_cmd", "omega_lw_cmd"};
  for (const char* name : spec) {
    EXPECT_NE(std::find(header.begin(), header.end(), name), header.end()) << "missing column " << name;
  }
  std::size_t rows = 0;
  double last_t = -1;
  while (std::getline(csv, line)) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), header.size()) << "row " << rows;
    last_t = std::stod(cells[0]);
    EXPECT_NEAR(last_t, 0.05 * static_cast<double>(rows), 1e-12);
    ++rows;
  }
  EXPECT_EQ(rows, 1201u);  // k = 0..N with N = 60 / 0.05
  EXPECT_DOUBLE_EQ(last_t, 60.0);

  const auto summary = nlohmann::json::parse(test::read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["scenario"], "slow-tick");
  EXPECT_EQ(summary["controller"], "double");
  EXPECT_EQ(summary["ticks"], 1200);
  EXPECT_TRUE(summary["errors"]["e1"].contains("max_abs"));
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    EXPECT_NE(e.path().extension(), ".part") << "temporary file left: " << e.path();
  }
}

TEST(Runner, SummaryAgreesWithTheTrace) {
  Scenario sc = test::repo_scenario("paper-straight-pe");
  sc.duration = 20.0;
  DoubleController ctl(sc);
  std::vector<TraceRow> rows;
  RunOptions opt;
  opt.on_row = [&rows](const TraceRow& r) { rows.push_back(r); };
  const Summary s = run(sc, ctl, opt);
  ASSERT_EQ(rows.size(), 2001u);
  for (std::size_t i = 0; i < 6; ++i) {
    double m = 0;
    for (const auto& r : rows) m = std::max(m, std::abs(r.e[i]));
    EXPECT_EQ(s.errors[i].max_abs, m);
    EXPECT_EQ(s.errors[i].initial, rows.front().e[i]);
    EXPECT_EQ(s.errors[i].final, rows.back().e[i]);
  }
  // Settling time: scan back from the end for the last row outside the band.
  std::size_t first_settled = rows.size();
  while (first_settled > 0) {
    const auto& r = rows[first_settled - 1];
    if (std::abs(r.e[0]) >= 1e-4 || std::abs(r.e[1]) >= 1e-4 || std::abs(r.e[2]) >= 1e-3) break;
    --first_settled;
  }
  ASSERT_LT(first_settled, rows.size());
  ASSERT_TRUE(s.settling_time.has_value());
  EXPECT_EQ(*s.settling_time, rows[first_settled].t);
  EXPECT_GT(*s.settling_time, 1.0);
  EXPECT_EQ(s.r_hat, rows.back().r_hat);
}

TEST(Runner, ReferenceStopsAtTheSeamEnd) {
  Scenario sc = test::repo_scenario("paper-straight");
  sc.segments = {{Segment::Kind::line, 0.05, 0, 0}};  // ends at t = 6.67 s
  sc.duration = 10.0;
  DoubleController ctl(sc);
  std::vector<TraceRow> rows;
  RunOptions opt;
  opt.on_row = [&rows](const TraceRow& r) { rows.push_back(r); };
  (void)run(sc, ctl, opt);
  for (const auto& r : rows) {
    const bool moving = r.t < 0.05 / 0.0075 - 1e-9;
    EXPECT_EQ(r.v_R, moving ? 0.0075 : 0.0) << r.t;
    EXPECT_EQ(r.omega_R, 0.0);
    EXPECT_NEAR(r.X_R, 0.280 + 0.0075 * std::min(r.t, 0.05 / 0.0075), 1e-12) << r.t;
  }
}

TEST(Runner, TraceHeadingsAreContinuous) {
  Scenario sc = test::repo_scenario("paper-straight");
  sc.segments = {{Segment::Kind::arc, 0.1 * 4, 0.1, 4.0}};  // 229°: heading passes π
  sc.speed = 0.05;
  sc.duration = 10.0;
  DoubleController ctl(sc);
  double prev_R = 0, prev_E = 0;
  bool first = true;
  RunOptions opt;
  opt.on_row = [&](const TraceRow& r) {
    if (!first) {
      EXPECT_LT(std::abs(r.Phi_R - prev_R), 0.1) << r.t;
      EXPECT_LT(std::abs(r.Phi_E - prev_E), 0.1) << r.t;
    }
    EXPECT_LE(std::abs(r.e[2]), std::numbers::pi);
    first = false;
    prev_R = r.Phi_R;
    prev_E = r.Phi_E;
  };
  (void)run(sc, ctl, opt);
  EXPECT_GT(prev_R, std::numbers::pi);
}

TEST(Runner, UnknownControllerIsRefusedWithTheKnownNames) {
  const fs::path dir = test::scratch("cli_bad_controller");
  std::string output;
  const int status = test::run_wmm_sim("run " + test::scenario_path("slow-tick") + " --out " + (dir / "out").string() +
                                           " --controller nonsense",
                                       output, dir);
  EXPECT_NE(status, 0);
  EXPECT_NE(output.find("unknown controller \"nonsense\""), std::string::npos) << output;
  EXPECT_NE(output.find("double"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "out" / "trace.csv"));
  EXPECT_THROW((void)make_backend("nonsense", test::repo_scenario("slow-tick")), std::invalid_argument);
}

}  // namespace
}  // namespace wmm::sim
