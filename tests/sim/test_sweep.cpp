// wmm-sim sweep: the loader's error classes, reproducible runs, shards that merge back into the
// whole sweep, atomic output. CI uses sweeps/ci-small.json (20 short runs).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim_test_util.hpp"
#include "wmm/sim/sweep.hpp"

namespace wmm::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSmall = std::string(WMM_SCENARIO_DIR) + "/../sweeps/ci-small.json";

struct BadSweep {
  const char* label;
  const char* pointer;
  const char* value;  // nullptr removes the key
  const char* expect;
};

const BadSweep kBad[] = {
    {"unknown_key", "/runs", "10", "/runs: unknown key"},
    {"wrong_schema", "/schema", R"("wmm-sweep/2")", "/schema: must be \"wmm-sweep/1\""},
    {"missing_scenario", "/scenario", nullptr, "/scenario: required key missing"},
    {"missing_scenario_file", "/scenario", R"("nope.json")", "nope.json: cannot open the file"},
    {"zero_samples", "/samples", "0", "/samples: must be a whole number in [1"},
    {"fractional_seed", "/seed", "1.5", "/seed: must be a whole number"},
    {"bad_law", "/wheel_law", R"("magic")", "/wheel_law: must be \"paper\", \"pe\" or \"frozen\""},
    {"pil_controller", "/controller", R"("pil")", "/controller: unknown or unsuitable controller"},
    {"duration_not_multiple", "/duration_s", "1.005", "/duration_s: must be > 0 and a whole multiple"},
    {"window_too_long", "/steady_window_s", "100", "/steady_window_s: must be > 0 and at most"},
    {"unknown_variable", "/variables/k7", R"({"grid": [1]})", "/variables/k7: unknown variable"},
    {"two_kinds", "/variables/k1", R"({"grid": [1], "uniform": [0, 1]})", "/variables/k1: must have exactly one of"},
    {"no_kind", "/variables/k1", R"({"relative": true})", "/variables/k1: must have exactly one of"},
    {"empty_grid", "/variables/k1", R"({"grid": []})", "/variables/k1/grid: must not be empty"},
    {"short_uniform", "/variables/offset_heading_deg", R"({"uniform": [1]})",
     "/variables/offset_heading_deg/uniform: must have 2 elements"},
    {"reversed_uniform", "/variables/offset_heading_deg", R"({"uniform": [1, 0]})",
     "/variables/offset_heading_deg/uniform: lower end must not be above"},
    {"negative_sd", "/variables/offset_heading_deg", R"({"normal": [0, -1]})",
     "/variables/offset_heading_deg/normal/1: standard deviation must be >= 0"},
    {"string_value", "/variables/k1", R"({"grid": ["a"]})", "/variables/k1/grid/0: must be a number"},
    {"relative_not_bool", "/variables/k1", R"({"grid": [1], "relative": 1})", "/variables/k1/relative: must be true or false"},
};

void PrintTo(const BadSweep& c, std::ostream* os) { *os << c.label; }
class BadSweepFile : public ::testing::TestWithParam<BadSweep> {};

TEST_P(BadSweepFile, NamesFileAndKeyAndWritesNothing) {
  const BadSweep& c = GetParam();
  json j = json::parse(test::read_text(kSmall));
  j["scenario"] = std::string(WMM_SCENARIO_DIR) + "/paper-straight-realistic.json";
  const json::json_pointer ptr(c.pointer);
  if (c.value) {
    j[ptr] = json::parse(c.value);
  } else {
    j[ptr.parent_pointer()].erase(ptr.back());
  }
  const fs::path dir = test::scratch(std::string("badsweep_") + c.label);
  const fs::path file = dir / "bad.json";
  std::ofstream(file) << j.dump(2);
  try {
    (void)load_sweep(file.string());
    FAIL() << "loaded a sweep with " << c.label;
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "message: " << msg << "\nexpected: " << c.expect;
    if (std::string(c.label) != "missing_scenario_file") {
      EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
    }
  }
  std::string output;
  const fs::path out = dir / "out";
  EXPECT_EQ(test::run_wmm_sim("sweep " + file.string() + " --out " + out.string(), output, dir), 1) << output;
  EXPECT_NE(output.find(c.expect), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out)) << "wrote output for a bad sweep";
}

INSTANTIATE_TEST_SUITE_P(Errors, BadSweepFile, ::testing::ValuesIn(kBad),
                         [](const auto& p) { return std::string(p.param.label); });

// 22 grids of 8 values: 8^22 = 2^66 runs, which a 64-bit product wraps to 0 (so "at most 1e8 runs"
// held, and the sweep ran nothing); the loader must see the true count and refuse it.
TEST(Sweep, RunCountBeyond64BitsIsRefused) {
  json j = json::parse(test::read_text(kSmall));
  j["scenario"] = std::string(WMM_SCENARIO_DIR) + "/paper-straight-realistic.json";
  j["variables"] = json::object();
  ASSERT_GE(sweep_variable_names().size(), 22u);
  for (std::size_t v = 0; v < 22; ++v) j["variables"][sweep_variable_names()[v]] = {{"grid", {1, 2, 3, 4, 5, 6, 7, 8}}};
  try {
    const SweepSpec sp = parse_sweep(j.dump(), "overflow.json");
    FAIL() << "loaded a sweep of 8^22 runs as " << sp.runs() << " runs";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("overflow.json: /variables: more than 1e8 runs"), std::string::npos) << e.what();
  }
}

TEST(Sweep, RunsAreDeterministicAndGridsAreCrossed) {
  const SweepSpec sp = load_sweep(kSmall);
  EXPECT_EQ(sp.runs(), 20u);
  std::vector<double> a, b;
  const Scenario s1 = sweep_scenario(sp, 7, a), s2 = sweep_scenario(sp, 7, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(s1.models.seam_sensor.seed, s2.models.seam_sensor.seed);
  std::vector<double> c;
  (void)sweep_scenario(sp, 8, c);
  EXPECT_NE(a[0], c[0]);
  // k1 is the grid: samples 0..4 at 1.0, 5..9 at 1.4, ...
  std::vector<double> v;
  for (std::uint64_t i = 0; i < 20; ++i) {
    const Scenario sc = sweep_scenario(sp, i, v);
    EXPECT_DOUBLE_EQ(sc.k[0], (std::array<double, 4>{1.0, 1.4, 2.0, 3.0})[i / 5]);
    EXPECT_GE(sc.plant.wheel_radius, 0.85 * 0.025);
    EXPECT_LE(sc.plant.wheel_radius, 1.15 * 0.025);
    EXPECT_DOUBLE_EQ(v[0], sc.plant.wheel_radius);
  }
  EXPECT_EQ(sweep_csv_row(sweep_run(sp, 3)), sweep_csv_row(sweep_run(sp, 3)));
}

TEST(Sweep, ShardsMergeIntoTheWholeSweep) {
  const fs::path dir = test::scratch("sweep_shards");
  std::string out;
  ASSERT_EQ(test::run_wmm_sim("sweep " + kSmall + " --out " + (dir / "all").string() + " --jobs 2", out, dir), 0) << out;
  EXPECT_NE(out.find("runs/s"), std::string::npos) << out;
  ASSERT_EQ(test::run_wmm_sim("sweep " + kSmall + " --out " + (dir / "s0").string() + " --jobs 1 --shard 0/2 -q", out, dir), 0) << out;
  ASSERT_EQ(test::run_wmm_sim("sweep " + kSmall + " --out " + (dir / "s1").string() + " --jobs 2 --shard 1/2 -q", out, dir), 0) << out;
  // Missing a shard: refused, nothing written.
  EXPECT_EQ(test::run_wmm_sim("sweep-merge " + (dir / "s0").string() + " --out " + (dir / "bad").string(), out, dir), 1) << out;
  EXPECT_NE(out.find("missing shards"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "bad" / "runs.csv"));
  ASSERT_EQ(test::run_wmm_sim("sweep-merge " + (dir / "s1").string() + " " + (dir / "s0").string() + " --out " +
                                  (dir / "merged").string(), out, dir), 0) << out;
  const std::string whole = test::read_text(dir / "all" / "runs.csv");
  EXPECT_EQ(test::read_text(dir / "merged" / "runs.csv"), whole);
  // One header and one row per run; no temporary files left.
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 21);
  for (const auto& e : fs::recursive_directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part") << e.path();
  const json meta = json::parse(test::read_text(dir / "all" / "sweep.json"));
  EXPECT_EQ(meta["runs"], 20);
  EXPECT_GT(meta["runs_per_second"].get<double>(), 0.0);
  EXPECT_EQ(test::run_wmm_sim("sweep " + kSmall + " --out " + (dir / "x").string() + " --shard 2/2", out, dir), 1) << out;
}

// The merge streams shard by shard and checks every row's run number: each way a shard can be
// wrong is refused with the folder and the run named, and nothing is written.
TEST(Sweep, MergeNamesMissingRunsAndBrokenShards) {
  const fs::path dir = test::scratch("sweep_merge_errors");
  std::string out;
  for (const char* i : {"0", "1"}) {
    ASSERT_EQ(test::run_wmm_sim("sweep " + kSmall + " --out " + (dir / ("s" + std::string(i))).string() + " --jobs 2 -q --shard " +
                                    i + "/2", out, dir), 0) << out;
  }
  fs::create_directories(dir / "unfinished");  // a task that never wrote its results
  const std::string s0 = (dir / "s0").string(), s1 = (dir / "s1").string();
  const auto merge = [&](const std::string& dirs) {
    fs::remove_all(dir / "m");
    const int rc = test::run_wmm_sim("sweep-merge " + dirs + " --out " + (dir / "m").string(), out, dir);
    EXPECT_FALSE(fs::exists(dir / "m" / "runs.csv")) << dirs;
    return rc;
  };
  // ci-small has 20 runs: shard 1 of 2 holds the odd ones.
  EXPECT_EQ(merge(s0 + " " + (dir / "unfinished").string()), 1);
  EXPECT_NE(out.find("shards hold 10 of the sweep's 20 runs; missing shards: 1/2 (10 runs: 1, 3, 5, ..., 19)"),
            std::string::npos) << out;
  EXPECT_NE(out.find("No sweep.json (shard not finished) in: " + (dir / "unfinished").string()), std::string::npos) << out;
  EXPECT_EQ(merge(s0 + " " + s0), 1);
  EXPECT_NE(out.find(s0 + ": shard 0 given twice"), std::string::npos) << out;

  // Copies of shard 0 with one thing wrong in runs.csv; its rows are runs 0, 2, 4, ...
  const std::string csv = test::read_text(dir / "s0" / "runs.csv");
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = csv.find('\n', a)) != std::string::npos; a = b + 1) lines.push_back(csv.substr(a, b - a + 1));
  ASSERT_EQ(lines.size(), 11u);
  const auto broken = [&](const std::string& name, std::vector<std::string> l) {
    const fs::path d = dir / name;
    fs::create_directories(d);
    fs::copy_file(dir / "s0" / "sweep.json", d / "sweep.json", fs::copy_options::overwrite_existing);
    std::ofstream(d / "runs.csv", std::ios::binary) << [&] {
      std::string t;
      for (const auto& x : l) t += x;
      return t;
    }();
    return d.string();
  };
  auto dup = lines;
  dup.insert(dup.begin() + 3, lines[2]);  // run 2 twice
  EXPECT_EQ(merge(broken("dup", dup) + " " + s1), 1);
  EXPECT_NE(out.find("dup/runs.csv: run 2 twice"), std::string::npos) << out;
  auto gap = lines;
  gap.erase(gap.begin() + 3);  // run 4 missing
  EXPECT_EQ(merge(broken("gap", gap) + " " + s1), 1);
  EXPECT_NE(out.find("gap/runs.csv: run 6 where run 4 belongs"), std::string::npos) << out;
  auto extra = lines;
  extra.push_back("20" + lines[1].substr(lines[1].find(',')));
  EXPECT_EQ(merge(broken("extra", extra) + " " + s1), 1);
  EXPECT_NE(out.find("extra/runs.csv: run 20 beyond the shard's 10 runs"), std::string::npos) << out;
  auto short_ = lines;
  short_.pop_back();  // run 18 missing at the end
  EXPECT_EQ(merge(broken("short", short_) + " " + s1), 1);
  EXPECT_NE(out.find("short/runs.csv: ends after 9 rows; run 18 missing"), std::string::npos) << out;
  auto header = lines;
  header[0] = "run,k1" + header[0].substr(header[0].find(','));
  EXPECT_EQ(merge(broken("header", header) + " " + s1), 1);
  EXPECT_NE(out.find("runs.csv: header differs from " + (dir / "header").string()), std::string::npos) << out;
  // The copies are faithful: unchanged, the copy merges.
  EXPECT_EQ(test::run_wmm_sim("sweep-merge " + broken("intact", lines) + " " + s1 + " --out " + (dir / "m").string(), out, dir), 0)
      << out;
}

}  // namespace
}  // namespace wmm::sim
