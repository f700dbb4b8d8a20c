// Scenario loader: one case per class of error (message names file and key path, the CLI
// exits non-zero and writes nothing), plus defaults and unit conversion.
#include <gtest/gtest.h>

#include <numbers>

#include <nlohmann/json.hpp>

#include "sim_test_util.hpp"
#include "wmm/sim/scenario.hpp"

namespace wmm::sim {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct BadCase {
  const char* label;
  const char* pointer;  // JSON pointer of the mutated key
  const char* value;    // JSON text of the new value; nullptr removes the key
  const char* expect;   // must appear in the message after "FILE: "
};

const BadCase kBad[] = {
    {"unknown_root_key", "/durration_s", "60", "/durration_s: unknown key"},
    {"unknown_nested_key", "/plant/wheel_radius", "0.025", "/plant/wheel_radius: unknown key"},
    {"unknown_pe_key", "/adaptation/pe", R"({"tau": 0.5})", "/adaptation/pe/tau: unknown key"},
    {"wrong_schema", "/schema", R"("wmm-scenario/2")", "/schema: must be \"wmm-scenario/1\""},
    {"string_for_number", "/duration_s", R"("60")", "/duration_s: must be a number"},
    {"bool_for_number", "/plant/wheel_radius_m", "true", "/plant/wheel_radius_m: must be a number"},
    {"number_for_string", "/adaptation/wheel_law", "1", "/adaptation/wheel_law: must be a string"},
    {"number_for_object", "/initial/torch", "0", "/initial/torch: must be an object"},
    {"wrong_element_type", "/gains/k/2", R"("x")", "/gains/k/2: must be a number"},
    {"short_array", "/plant/link_lengths_m", "[0.2, 0.2]", "/plant/link_lengths_m: must have 3 elements"},
    {"long_array", "/gains/k", "[1, 1, 1, 1, 1, 1, 1]", "/gains/k: must have 6 elements"},
    {"missing_key", "/estimates/wheel_radius_m", nullptr, "/estimates/wheel_radius_m: required key missing"},
    {"missing_block", "/seam", nullptr, "/seam: required key missing"},
    {"negative_length", "/plant/link_lengths_m/1", "-0.2", "/plant/link_lengths_m/1: must be > 0"},
    {"zero_estimate", "/estimates/half_wheelbase_m", "0", "/estimates/half_wheelbase_m: must be > 0"},
    {"zero_period", "/control_period_s", "0", "/control_period_s: must be > 0"},
    {"negative_period", "/control_period_s", "-0.01", "/control_period_s: must be > 0"},
    {"huge_period", "/control_period_s", "5", "/control_period_s: must be <= 1 s"},
    {"duration_not_multiple", "/duration_s", "60.005", "/duration_s: must be a whole multiple"},
    {"non_finite", "/duration_s", "1e999", "/duration_s: must be finite"},
    {"negative_speed", "/seam/speed_mps", "-0.0075", "/seam/speed_mps: must be >= 0"},
    {"zero_arc_radius", "/seam/segments/0", R"({"arc": {"radius_m": 0, "angle_deg": 90}})",
     "/seam/segments/0/arc/radius_m: must be > 0"},
    {"zero_arc_angle", "/seam/segments/0", R"({"arc": {"radius_m": 0.1, "angle_deg": 0}})",
     "/seam/segments/0/arc/angle_deg: must be non-zero"},
    {"zero_line", "/seam/segments/0/line/length_m", "0", "/seam/segments/0/line/length_m: must be > 0"},
    {"empty_segments", "/seam/segments", "[]", "/seam/segments: must not be empty"},
    {"unknown_segment_kind", "/seam/segments/0", R"({"spline": {"length_m": 1}})",
     "/seam/segments/0/spline: unknown key"},
    {"two_segment_kinds", "/seam/segments/0", R"({"line": {"length_m": 1}, "arc": {"radius_m": 1, "angle_deg": 9}})",
     "/seam/segments/0: must be an object with exactly one key"},
    {"unknown_wheel_law", "/adaptation/wheel_law", R"("magic")", "/adaptation/wheel_law: unknown wheel_law"},
    {"pe_lower_bound_above_one", "/adaptation/pe", R"({"bounds": [1.2, 1.4]})",
     "/adaptation/pe/bounds/0: lower bound must be <= 1"},
    {"pe_upper_bound_below_one", "/adaptation/pe", R"({"bounds": [0.7, 0.9]})",
     "/adaptation/pe/bounds/1: upper bound must be >= 1"},
    {"pe_equal_bounds", "/adaptation/pe", R"({"bounds": [1, 1]})", "/adaptation/pe/bounds: lower bound must be below"},
    {"pe_zero_tau", "/adaptation/pe", R"({"tau_s": 0})", "/adaptation/pe/tau_s: must be > 0"},
    {"zero_gamma", "/adaptation/gamma/0", "0", "/adaptation/gamma/0: must be > 0"},
    {"negative_gain", "/gains/k/4", "-65", "/gains/k/4: must be > 0"},
    {"empty_name", "/name", R"("")", "/name: must not be empty"},
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, NamesFileAndKeyAndWritesNothing) {
  const BadCase& c = GetParam();
  json j = json::parse(test::read_text(test::scenario_path("paper-straight")));
  const json::json_pointer ptr(c.pointer);
  const bool raw_literal = c.value && !json::accept(c.value);  // e.g. 1e999: spliced in as text
  if (raw_literal) {
    j[ptr] = "@@literal@@";
  } else if (c.value) {
    j[ptr] = json::parse(c.value);
  } else {
    ASSERT_TRUE(j.contains(ptr)) << "test case removes a key that is not there";
    j[ptr.parent_pointer()].erase(ptr.back());
  }
  const fs::path dir = test::scratch(std::string("bad_") + c.label);
  const fs::path file = dir / "bad.json";
  {
    std::string text = j.dump(2);
    if (raw_literal) text.replace(text.find("\"@@literal@@\""), 13, c.value);
    std::ofstream(file) << text;
  }

  try {
    (void)load_scenario(file.string());
    FAIL() << "loaded a scenario with " << c.label;
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "message: " << msg << "\nexpected: " << c.expect;
  }

  std::string output;
  const fs::path out = dir / "out";
  const int status = test::run_wmm_sim("run " + file.string() + " --out " + out.string() + " --controller double", output, dir);
  EXPECT_NE(status, 0) << output;
  EXPECT_NE(output.find(c.expect), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out)) << "wrote output for a bad scenario";
}

INSTANTIATE_TEST_SUITE_P(Errors, BadScenario, ::testing::ValuesIn(kBad),
                         [](const auto& p) { return std::string(p.param.label); });

TEST(Scenario, InvalidJsonAndMissingFileAreNamed) {
  EXPECT_THROW(
      {
        try {
          (void)parse_scenario("{ \"schema\": ", "x.json");
        } catch (const ScenarioError& e) {
          EXPECT_NE(std::string(e.what()).find("x.json: /schema: invalid JSON"), std::string::npos) << e.what();
          throw;
        }
      },
      ScenarioError);
  EXPECT_THROW((void)load_scenario("/nonexistent/none.json"), ScenarioError);
}

TEST(Scenario, PaperFileReadsAsTheSpecSays) {
  const Scenario sc = test::repo_scenario("paper-straight");
  EXPECT_EQ(sc.name, "paper-straight");
  EXPECT_EQ(sc.ticks(), 6000u);
  EXPECT_DOUBLE_EQ(sc.joints0[0], 3 * std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(sc.joints0[1], -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(sc.torch0.heading, -15 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(sc.seam_offset.heading, 15 * std::numbers::pi / 180);
  EXPECT_EQ(sc.wheel_law, WheelLaw::paper);
  ASSERT_EQ(sc.segments.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.segments[0].length, 1.0);
  EXPECT_DOUBLE_EQ(sc.k[4], 65);
  EXPECT_DOUBLE_EQ(sc.estimates.wheel_radius, 0.027);
}

TEST(Scenario, OptionalKeysTakeTheSpecDefaults) {
  json j = json::parse(test::read_text(test::scenario_path("paper-straight")));
  j["adaptation"].erase("wheel_law");
  j["adaptation"].erase("pe");
  j["adaptation"]["pe"] = json::parse(R"({"lambda_per_s": 2.0})");
  const Scenario sc = parse_scenario(j.dump(), "defaults.json");
  EXPECT_EQ(sc.wheel_law, WheelLaw::paper);
  EXPECT_DOUBLE_EQ(sc.pe.tau, 0.5);
  EXPECT_DOUBLE_EQ(sc.pe.v_n, 0.0075);
  EXPECT_DOUBLE_EQ(sc.pe.lambda, 2.0);
  EXPECT_DOUBLE_EQ(sc.pe.lo, 0.7);
  EXPECT_DOUBLE_EQ(sc.pe.hi, 1.4);
}

TEST(Scenario, EveryRepoScenarioLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(WMM_SCENARIO_DIR)) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_NO_THROW((void)load_scenario(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 6);
}

}  // namespace
}  // namespace wmm::sim
