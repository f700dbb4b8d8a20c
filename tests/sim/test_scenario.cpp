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
    {"wrong_schema", "/schema", R"("wmm-scenario/3")", "/schema: must be \"wmm-scenario/1\" or \"wmm-scenario/2\""},
    {"models_in_v1", "/models", R"({"slip": {"right_scale": 0.9}})", "/models: unknown key"},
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

// wmm-scenario/2: every class of error in the models block (base: paper-straight-realistic).
const BadCase kBadV2[] = {
    {"v2_unknown_models_key", "/models/motor", "{}", "/models/motor: unknown key"},
    {"v2_models_not_object", "/models", "[]", "/models: must be an object"},
    {"v2_unknown_wheels_key", "/models/wheels/tau_s", "0.02", "/models/wheels/tau_s: unknown key"},
    {"v2_negative_motor_lag", "/models/wheels/time_constant_s", "-0.02", "/models/wheels/time_constant_s: must be >= 0"},
    {"v2_string_motor_lag", "/models/wheels/time_constant_s", R"("20ms")", "/models/wheels/time_constant_s: must be a number"},
    {"v2_zero_max_speed", "/models/wheels/max_speed_rad_s", "0", "/models/wheels/max_speed_rad_s: must be > 0"},
    {"v2_fractional_counts", "/models/wheels/encoder_counts_per_rev", "1000.5",
     "/models/wheels/encoder_counts_per_rev: must be a whole number"},
    {"v2_zero_counts", "/models/wheels/encoder_counts_per_rev", "0", "/models/wheels/encoder_counts_per_rev: must be >= 1"},
    {"v2_inner_period_not_divisor", "/models/wheels/inner_period_s", "0.003",
     "/models/wheels/inner_period_s: control_period_s must be a whole multiple"},
    {"v2_inner_period_too_long", "/models/wheels/inner_period_s", "0.5", "/models/wheels/inner_period_s: must be <= 0.1 s"},
    {"v2_unknown_servo_key", "/models/servos", R"({"lag_s": 0.1})", "/models/servos/lag_s: unknown key"},
    {"v2_zero_servo_rate", "/models/servos", R"({"max_rate_deg_s": 0})", "/models/servos/max_rate_deg_s: must be > 0"},
    {"v2_servo_limits_short", "/models/servos", R"({"position_limits_deg": [[0, 1], [0, 1]]})",
     "/models/servos/position_limits_deg: must have 3 elements"},
    {"v2_servo_limits_reversed", "/models/servos", R"({"position_limits_deg": [[0, 180], [10, -10], [0, 90]]})",
     "/models/servos/position_limits_deg/1: lower limit must be below"},
    {"v2_negative_servo_resolution", "/models/servos", R"({"resolution_deg": -0.1})",
     "/models/servos/resolution_deg: must be >= 0"},
    {"v2_unknown_sensor_key", "/models/seam_sensor/noise", "1e-5", "/models/seam_sensor/noise: unknown key"},
    {"v2_negative_noise", "/models/seam_sensor/noise_m", "-1e-5", "/models/seam_sensor/noise_m: must be >= 0"},
    {"v2_fractional_latency", "/models/seam_sensor/latency_ticks", "1.5",
     "/models/seam_sensor/latency_ticks: must be a whole number"},
    {"v2_huge_latency", "/models/seam_sensor/latency_ticks", "5000", "/models/seam_sensor/latency_ticks: must be <= 1000"},
    {"v2_dropout_one", "/models/seam_sensor/dropout_probability", "1",
     "/models/seam_sensor/dropout_probability: must be < 1"},
    {"v2_negative_seed", "/models/seam_sensor/seed", "-1", "/models/seam_sensor/seed: must be a whole number"},
    {"v2_bool_seed", "/models/seam_sensor/seed", "true", "/models/seam_sensor/seed: must be a number"},
    {"v2_zero_slip", "/models/slip", R"({"right_scale": 0})", "/models/slip/right_scale: must be > 0"},
    {"v2_slip_window_reversed", "/models/slip", R"({"window_s": [20, 10]})", "/models/slip/window_s: start must be before end"},
    {"v2_slip_window_short", "/models/slip", R"({"window_s": [20]})", "/models/slip/window_s: must have 2 elements"},
    {"v2_unknown_slip_key", "/models/slip", R"({"scale": 0.9})", "/models/slip/scale: unknown key"},
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, NamesFileAndKeyAndWritesNothing) {
  const BadCase& c = GetParam();
  const bool v2 = std::string(c.label).rfind("v2_", 0) == 0;
  json j = json::parse(test::read_text(test::scenario_path(v2 ? "paper-straight-realistic" : "paper-straight")));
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
INSTANTIATE_TEST_SUITE_P(ErrorsV2, BadScenario, ::testing::ValuesIn(kBadV2),
                         [](const auto& p) { return std::string(p.param.label); });

TEST(Scenario, V2ModelsDefaultToTheIdealPlant) {
  json j = json::parse(test::read_text(test::scenario_path("paper-straight")));
  j["schema"] = "wmm-scenario/2";
  j["models"] = json::parse(R"({"wheels": {}, "servos": {}, "seam_sensor": {}, "slip": {}})");
  const Scenario sc = parse_scenario(j.dump(), "v2.json");
  EXPECT_EQ(sc.schema_version, 2);
  EXPECT_TRUE(sc.models.ideal());
  EXPECT_EQ(sc.models.wheels.counts_per_rev, 2000u);
  EXPECT_DOUBLE_EQ(sc.models.wheels.inner_period, 0.001);
  EXPECT_EQ(sc.models.seam_sensor.seed, 1u);
  j.erase("models");
  EXPECT_TRUE(parse_scenario(j.dump(), "v2.json").models.ideal());
  EXPECT_EQ(test::repo_scenario("paper-straight").schema_version, 1);
}

TEST(Scenario, RealisticFileReadsItsModels) {
  const Scenario sc = test::repo_scenario("paper-straight-realistic");
  EXPECT_EQ(sc.schema_version, 2);
  EXPECT_FALSE(sc.models.ideal());
  EXPECT_TRUE(sc.models.wheels_on());
  EXPECT_DOUBLE_EQ(sc.models.wheels.time_constant, 0.02);
  EXPECT_EQ(sc.models.wheels.counts_per_rev, 1000u);
  EXPECT_DOUBLE_EQ(sc.models.seam_sensor.noise, 1e-5);
  EXPECT_EQ(sc.wheel_law, WheelLaw::pe);
}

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
