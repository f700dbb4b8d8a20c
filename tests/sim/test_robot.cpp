// wmm-robot/1 files (docs/robot.md): robots/paper.json is the board's built-in config, its
// defaults are the firmware's constants, bad files are refused with the exact message, and a
// scenario naming a robot file means what the same settings written inline mean.
#include <gtest/gtest.h>

#include <array>

#include <nlohmann/json.hpp>

#include "sim_test_util.hpp"
#include "wmm/core/envelope.hpp"
#include "wmm/core/paper_config.hpp"
#include "wmm/fw/board_limits.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/fw/wheel_pi.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/quantize.hpp"
#include "wmm/sim/robot.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::sim {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kRobots = std::string(WMM_SCENARIO_DIR) + "/../robots";
const std::string kPaperRobot = kRobots + "/paper.json";
const std::string kInline = std::string(WMM_SIM_TEST_DATA) + "/paper-straight-pe-inline.json";

// The words the board receives.
std::array<std::uint8_t, wire::kCoreConfigSize> words(const core::Config& c) { return wire::config_words(c); }

TEST(Robot, PaperFileIsTheBoardsBuiltInConfig) {
  const Robot r = load_robot(kPaperRobot);
  EXPECT_EQ(r.name, "paper");
  EXPECT_EQ(r.wheel_law, WheelLaw::pe);
  // paper_config() is written from the paper by hand (control_core); the board boots with it.
  EXPECT_EQ(words(core_config(r)), words(core::paper_config(core::WheelLaw::pe)));
}

TEST(Robot, SupervisorDefaultsAreTheBoardsLimits) {
  const SupervisorSettings s{};
  Robot r;
  r.supervisor = s;
  // wire::BoardLimits{} is what the board boots with (firmware/board/main.cpp).
  EXPECT_EQ(board_limits(r), wire::BoardLimits{});
  // Written out independently of the struct: the values docs/robot.md gives.
  EXPECT_FALSE(s.auto_start);
  EXPECT_EQ(s.arm_ticks, 50);
  EXPECT_EQ(s.seam_ride_through_ticks, 5);
  EXPECT_EQ(s.max_reach_ticks, 2);
  EXPECT_EQ(s.max_following_ticks, 10);
  EXPECT_EQ(s.max_saturated_ticks, 100);
  EXPECT_EQ(s.max_singular_ticks, 100);
  EXPECT_EQ(to_fixed<core::Angle>(s.reach_limit, "reach"), core::envelope::kJointOffset);
  // The board's limits become the firmware's: the supervisor's counts, the wheel loops' checks.
  const wire::BoardLimits b = board_limits(r);
  const fw::SupervisorLimits lim = fw::supervisor_limits(b);
  EXPECT_EQ(lim.seam_grace_ticks, s.seam_ride_through_ticks);
  EXPECT_EQ(lim.arm_ticks, s.arm_ticks);
  EXPECT_EQ(lim.auto_start, s.auto_start);
  const fw::EncoderChecks enc = fw::encoder_checks(b);
  const fw::EncoderChecks pi{};  // the wheel loop's own defaults
  EXPECT_EQ(enc.max_step_counts, pi.max_step_counts);
  EXPECT_EQ(enc.glitch_fault_after, pi.glitch_fault_after);
  EXPECT_EQ(enc.stuck_periods, pi.stuck_periods);
  EXPECT_NEAR(enc.stuck_min_speed, pi.stuck_min_speed, 1e-6);
  // robots/paper.json writes every default out.
  EXPECT_EQ(load_robot(kPaperRobot).supervisor, s);
}

TEST(Robot, SupervisorBlockBecomesTheConfigFramesLimits) {
  json j = json::parse(test::read_text(kPaperRobot));
  j["supervisor"]["arm_ticks"] = 7;
  j["supervisor"]["auto_start"] = true;
  j["supervisor"]["following_limit_rad"] = 0.05;
  j["supervisor"]["encoder_glitch_counts"] = 90;
  const wire::BoardLimits b = board_limits(parse_robot(j.dump(), "lim.json"));
  EXPECT_EQ(b.arm_ticks, 7);
  EXPECT_TRUE(b.auto_start);
  EXPECT_EQ(b.following_limit, core::Angle::from(0.05));
  EXPECT_EQ(b.encoder_glitch_counts, 90);
  EXPECT_EQ(b.max_reach_ticks, wire::BoardLimits{}.max_reach_ticks);
}

TEST(Robot, LimitsTheBoardWouldRefuseAreRefusedByTheLoader) {
  // Positive for the key check, zero once quantized: the board's wire::validate refuses it.
  json j = json::parse(test::read_text(kPaperRobot));
  j["supervisor"]["reach_limit_rad"] = 1e-12;
  try {
    (void)parse_robot(j.dump(), "tiny.json");
    FAIL() << "a reach limit of 0 words was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("tiny.json: /supervisor/reach_limit_rad: the board refuses it"), std::string::npos)
        << e.what();
  }
  // Without the board's checks the file loads (for testing the board's own refusal).
  EXPECT_EQ(board_limits(parse_robot(j.dump(), "tiny.json", /*board_checks=*/false)).reach_limit, core::Angle{});
}

TEST(Robot, OptionalBlocksTakeTheirDefaults) {
  json j = json::parse(test::read_text(kPaperRobot));
  j.erase("robustness");
  j.erase("supervisor");
  j["adaptation"].erase("pe");
  const Robot r = parse_robot(j.dump(), "min.json");
  EXPECT_EQ(r.supervisor, SupervisorSettings{});
  EXPECT_FALSE(r.robustness.any());
  EXPECT_EQ(words(core_config(r)), words(core::paper_config(core::WheelLaw::pe)));
}

struct BadRobot {
  const char* label;
  const char* pointer;  // JSON pointer of the mutated key
  const char* value;    // JSON text of the new value; nullptr removes the key
  const char* message;  // the whole message after "FILE: "
};

const BadRobot kBadRobots[] = {
    {"unknown_key", "/gains/k7", "1", "/gains/k7: unknown key"},
    {"unknown_root_key", "/plant", "{}", "/plant: unknown key"},
    {"unknown_supervisor_key", "/supervisor/arm_seconds", "1", "/supervisor/arm_seconds: unknown key"},
    {"wrong_type", "/supervisor/auto_start", "1", "/supervisor/auto_start: must be true or false"},
    {"wrong_type_number", "/gains/k/0", R"("1.4")", "/gains/k/0: must be a number"},
    {"missing_key", "/estimates/wheel_radius_m", nullptr, "/estimates/wheel_radius_m: required key missing"},
    {"missing_wheel_law", "/adaptation/wheel_law", nullptr, "/adaptation/wheel_law: required key missing"},
    {"missing_period", "/control_period_s", nullptr, "/control_period_s: required key missing"},
    {"wrong_schema", "/schema", R"("wmm-scenario/1")", "/schema: must be \"wmm-robot/1\" (is \"wmm-scenario/1\")"},
    {"out_of_range_negative", "/gains/k/2", "-1.7", "/gains/k/2: must be > 0 (is -1.7)"},
    {"out_of_range_ticks", "/supervisor/arm_ticks", "70000", "/supervisor/arm_ticks: must be <= 65535 (is 70000)"},
    {"out_of_range_reach", "/supervisor/reach_limit_rad", "0.5",
     "/supervisor/reach_limit_rad: must be <= 0.3 rad, the core's operating envelope (is 0.5)"},
    {"word_too_large", "/gains/k/4", "5000",
     "/gains/k/4: does not fit the core's fixed-point word (|value| < 2048, is 5000)"},
    {"core_refuses_gamma", "/adaptation/gamma/1", "0.05",
     "/adaptation/gamma: the board refuses it (core::validate, field gamma): each must be > 1/16"},
    {"core_refuses_tau", "/adaptation/pe/tau_s", "0.01",
     "/adaptation/pe/tau_s: the board refuses it (core::validate, field pe.tau): must be > control_period_s and > 1/64 s"},
    {"core_refuses_links", "/estimates/link_lengths_m/0", "3",
     "/estimates/link_lengths_m: the board refuses it (core::validate, field initial.links): each must be in [1/32, 2] m"},
    {"core_refuses_guard", "/robustness", R"({"singularity_guard": true, "sin_theta2_min": 0.01})",
     "/robustness/sin_theta2_min: the board refuses it (core::validate, field robustness.sin_theta2_min): must be in "
     "(1/64, 1) with singularity_guard"},
    {"scheduler_refuses_period", "/control_period_s", "0.0125",
     "/control_period_s: the board's scheduler refuses it: must be a whole number of 1 ms scheduler ticks, at most "
     "25 ms (half the watchdog timeout) (is 0.0125 s)"},
    {"scheduler_refuses_long_period", "/control_period_s", "0.03",
     "/control_period_s: the board's scheduler refuses it: must be a whole number of 1 ms scheduler ticks, at most "
     "25 ms (half the watchdog timeout) (is 0.03 s)"},
};

void PrintTo(const BadRobot& c, std::ostream* os) { *os << c.label; }

class BadRobotFile : public ::testing::TestWithParam<BadRobot> {};

fs::path write_mutated(const BadRobot& c, const fs::path& dir) {
  json j = json::parse(test::read_text(kPaperRobot));
  const json::json_pointer ptr(c.pointer);
  if (c.value) {
    j[ptr] = json::parse(c.value);
  } else {
    j[ptr.parent_pointer()].erase(ptr.back());
  }
  const fs::path file = dir / "bad.json";
  std::ofstream(file) << j.dump(2);
  return file;
}

TEST_P(BadRobotFile, ExactMessage) {
  const BadRobot& c = GetParam();
  const fs::path dir = test::scratch(std::string("robot_") + c.label);
  const fs::path file = write_mutated(c, dir);
  try {
    (void)load_robot(file.string());
    FAIL() << "loaded a robot file with " << c.label;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": " + c.message);
  }
}

INSTANTIATE_TEST_SUITE_P(Errors, BadRobotFile, ::testing::ValuesIn(kBadRobots),
                         [](const auto& p) { return std::string(p.param.label); });

TEST(Robot, ScenarioControllerPartIsCheckedAsTheBoardWould) {
  EXPECT_EQ(words(core_config(robot_of(test::repo_scenario("paper-straight")))),
            words(core::paper_config(core::WheelLaw::paper)));
  // slow-tick's 50 ms period runs in the simulator, not on the board (25 ms at most).
  try {
    (void)robot_of(test::repo_scenario("slow-tick"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), test::scenario_path("slow-tick") +
                                         ": /control_period_s: the board's scheduler refuses it: must be a whole number "
                                         "of 1 ms scheduler ticks, at most 25 ms (half the watchdog timeout) (is 0.05 s)");
  }
  // Without the board checks the same settings load (wmm-station upload --skip-board-checks).
  json j = json::parse(test::read_text(kPaperRobot));
  j["control_period_s"] = 0.0125;
  EXPECT_THROW((void)parse_robot(j.dump(), "slow.json"), ScenarioError);
  EXPECT_EQ(parse_robot(j.dump(), "slow.json", false).period, 0.0125);
}

// A scenario naming the robot file, in a scratch folder next to a copy of the robot file.
fs::path scenario_with_robot(const fs::path& dir, const json& overrides, const json* robot = nullptr) {
  fs::create_directories(dir / "robots");
  fs::create_directories(dir / "scenarios");
  std::ofstream(dir / "robots" / "r.json") << (robot ? robot->dump(2) : test::read_text(kPaperRobot));
  json sc = json::parse(test::read_text(kInline));
  for (const char* k : {"control_period_s", "gains", "adaptation", "estimates"}) sc.erase(k);
  sc["robot"] = "../robots/r.json";
  for (const auto& [k, v] : overrides.items()) sc[k] = v;
  const fs::path file = dir / "scenarios" / "s.json";
  std::ofstream(file) << sc.dump(2);
  return file;
}

TEST(ScenarioRobot, RepoFileNamesTheRobotAndMeansTheInlineSettings) {
  const Scenario by_robot = test::repo_scenario("paper-straight-pe");
  const Scenario inline_sc = load_scenario(kInline);
  EXPECT_FALSE(by_robot.robot_file.empty());
  EXPECT_TRUE(inline_sc.robot_file.empty());
  EXPECT_EQ(words(core_config(by_robot)), words(core_config(inline_sc)));
  EXPECT_EQ(by_robot.period, inline_sc.period);
  EXPECT_EQ(by_robot.duration, inline_sc.duration);
}

TEST(ScenarioRobot, BothFormsGiveTheSameTrace) {
  const fs::path dir = test::scratch("robot_same_trace");
  for (const char* controller : {"fixed", "double"}) {
    std::string out;
    const std::string c = controller;
    ASSERT_EQ(test::run_wmm_sim("run " + test::scenario_path("paper-straight-pe") + " --out " + (dir / ("robot_" + c)).string() +
                                    " --controller " + c + " --quiet",
                                out, dir), 0) << out;
    ASSERT_EQ(test::run_wmm_sim("run " + kInline + " --out " + (dir / ("inline_" + c)).string() + " --controller " + c + " --quiet",
                                out, dir), 0) << out;
    const std::string a = test::read_text(dir / ("robot_" + c) / "trace.csv");
    const std::string b = test::read_text(dir / ("inline_" + c) / "trace.csv");
    EXPECT_GT(a.size(), 100000u);
    EXPECT_TRUE(a == b) << controller << ": trace.csv differs between the robot-file and the inline scenario";
  }
}

TEST(ScenarioRobot, ScenarioKeysOverrideSingleRobotKeys) {
  const fs::path dir = test::scratch("robot_override");
  const Scenario sc = load_scenario(
      scenario_with_robot(dir, json::parse(R"({"adaptation": {"wheel_law": "paper"}, "gains": {"k": [1, 1, 1, 1, 60, 1]}})")).string());
  const Robot r = load_robot(kPaperRobot);
  EXPECT_EQ(sc.wheel_law, WheelLaw::paper);
  EXPECT_EQ(sc.k[4], 60.0);
  EXPECT_EQ(sc.gamma, r.gamma);  // not overridden: the robot's
  EXPECT_EQ(sc.gamma_p, r.gamma_p);
  EXPECT_EQ(sc.estimates.wheel_radius, r.estimates.wheel_radius);
  EXPECT_EQ(sc.period, r.period);
  EXPECT_EQ(sc.pe.lambda, r.pe.lambda);
}

TEST(ScenarioRobot, ProblemsNameTheFileTheyAreIn) {
  const fs::path dir = test::scratch("robot_problems");
  // In the scenario's override: the scenario file.
  const fs::path s1 = scenario_with_robot(dir / "a", json::parse(R"({"adaptation": {"gamma": [1, 2]}})"));
  try {
    (void)load_scenario(s1.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), s1.string() + ": /adaptation/gamma: must have 3 elements (has 2)");
  }
  // In the robot file: the robot file, as the scenario named it.
  json robot = json::parse(test::read_text(kPaperRobot));
  robot["supervisor"]["arm_tick"] = 3;
  const fs::path s2 = scenario_with_robot(dir / "b", json::object(), &robot);
  try {
    (void)load_scenario(s2.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "b" / "scenarios" / ".." / "robots" / "r.json").string() +
                                         ": /supervisor/arm_tick: unknown key");
  }
  // No such robot file.
  const fs::path s3 = scenario_with_robot(dir / "c", json::parse(R"({"robot": "../robots/none.json"})"));
  try {
    (void)load_scenario(s3.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "c" / "scenarios" / ".." / "robots" / "none.json").string() +
                                         ": cannot open the file");
  }
  // A device is not a robot file (reading /dev/zero would never end).
  const fs::path s4 = scenario_with_robot(dir / "d", json::parse(R"({"robot": "/dev/zero"})"));
  try {
    (void)load_scenario(s4.string());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), s4.string() + ": /robot: must name a robot file (/dev/zero is not a regular file)");
  }
  // Robustness is a robot setting: a scenario without a robot file has none.
  json plain = json::parse(test::read_text(kInline));
  plain["robustness"] = json::object();
  try {
    (void)parse_scenario(plain.dump(), "plain.json");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "plain.json: /robustness: unknown key");
  }
}

TEST(ScenarioRobot, RobustnessReachesTheCoreConfig) {
  const fs::path dir = test::scratch("robot_robustness");
  const Scenario sc = load_scenario(
      scenario_with_robot(dir, json::parse(R"({"robustness": {"limit_wheel_rates": true, "wheel_rate_max_rad_s": 40}})")).string());
  const core::Config c = core_config(sc);
  EXPECT_TRUE(c.robustness.limit_wheel_rates);
  EXPECT_EQ(c.robustness.wheel_rate_max, to_fixed<core::WheelRate>(40.0, "w"));
  EXPECT_FALSE(c.robustness.project_links);
  // Off everywhere else, as core::Robustness{} (the words of a scenario without a robot file).
  EXPECT_EQ(words(core_config(load_scenario(kInline))), words([] {
              core::Config p = core::paper_config(core::WheelLaw::pe);
              p.robustness = core::Robustness{};
              return p;
            }()));
}

}  // namespace
}  // namespace wmm::sim
