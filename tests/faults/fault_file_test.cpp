// Fault lists as input: the scenario's `faults` key and wmm-faults/1 files, loaded strictly;
// the runner refuses faults a backend without the supervisor cannot act on; the sitl backend
// computes exactly what the fixed-point core computes while it tracks.
#include "fault_run.hpp"

#include "wmm/sim/backends.hpp"
#include "wmm/sim/fixed_backend.hpp"

namespace wmm::faults_test {
namespace {

using nlohmann::json;

std::string error_of(const json& scenario) {
  try {
    (void)sim::parse_scenario(scenario.dump(), "f.json");
  } catch (const sim::ScenarioError& e) {
    return e.what();
  }
  return "";
}

json one_fault(const char* text) {
  json sc = paper();
  sc["faults"] = json::array({json::parse(text)});
  return sc;
}

TEST(FaultFile, ParsesEveryKind) {
  json sc = paper_with_wheels();
  sc["faults"] = json::parse(R"([
    {"kind": "seam_invalid", "start_s": 1},
    {"kind": "encoder_glitch", "start_s": 1, "wheel": "left", "counts": -4000},
    {"kind": "encoder_stuck", "start_s": 1, "duration_s": 2},
    {"kind": "wheel_slip", "start_s": 1, "duration_s": 2, "wheel": "right", "scale": 0.5},
    {"kind": "servo_stuck", "start_s": 1, "joint": 3},
    {"kind": "servo_rate_limit", "start_s": 1, "joint": 1, "max_rate_deg_s": 2},
    {"kind": "reference", "start_s": 1, "v_R_mps": -1, "omega_R_rad_s": 3},
    {"kind": "tick_overrun", "start_s": 1, "duration_s": 0.03, "tick_s": 0.008},
    {"kind": "frame_corrupt", "start_s": 1, "duration_s": 0.01},
    {"kind": "frame_drop", "start_s": 1}])");
  const sim::Scenario s = sim::parse_scenario(sc.dump(), "f.json");
  ASSERT_EQ(s.faults.size(), 10u);
  EXPECT_EQ(s.faults[1].wheel, 1);
  EXPECT_EQ(s.faults[1].value, -4000);
  EXPECT_DOUBLE_EQ(s.faults[1].end, 1.01);  // a glitch is one tick
  EXPECT_EQ(s.faults[2].wheel, -1);
  EXPECT_DOUBLE_EQ(s.faults[2].end, 3.0);
  EXPECT_EQ(s.faults[4].joint, 2u);
  EXPECT_NEAR(s.faults[5].value, 2 * 3.14159265358979 / 180, 1e-12);
  EXPECT_EQ(s.faults[6].v_R, -1);
  EXPECT_TRUE(std::isinf(s.faults[0].end));
}

TEST(FaultFile, BadEntriesNameWhatAndWhere) {
  EXPECT_NE(error_of(one_fault(R"({"kind": "gremlin", "start_s": 1})")).find("f.json: /faults/0/kind: unknown fault \"gremlin\" (known: seam_invalid"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "seam_invalid"})")).find("/faults/0/start_s: required key missing"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "seam_invalid", "start_s": 1, "joint": 2})")).find("/faults/0/joint: unknown key"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "servo_stuck", "start_s": 1, "joint": 4})")).find("/faults/0/joint: must be <= 3"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "wheel_slip", "start_s": 1, "scale": 1.5})")).find("/faults/0/scale: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "encoder_stuck", "start_s": 1})")).find("/faults/0: encoder faults need the wheel model"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "reference", "start_s": 1})")).find("/faults/0: needs v_R_mps or omega_R_rad_s"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "reference", "start_s": 1, "v_R_mps": 9})")).find("/faults/0/v_R_mps: must be within"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "seam_invalid", "start_s": -1})")).find("/faults/0/start_s: must be >= 0"), std::string::npos);
  EXPECT_NE(error_of(one_fault(R"({"kind": "seam_invalid", "start_s": 1, "duration_s": 0})")).find("/faults/0/duration_s: must be > 0"), std::string::npos);
  json v1 = paper();
  v1["schema"] = "wmm-scenario/1";
  v1["faults"] = json::array();
  EXPECT_NE(error_of(v1).find("f.json: /faults: unknown key"), std::string::npos);
}

TEST(FaultFile, FaultsFileNeedsItsSchema) {
  const sim::Scenario sc = sim::parse_scenario(paper().dump(), "p.json");
  EXPECT_EQ(sim::parse_faults(R"({"schema": "wmm-faults/1", "faults": [{"kind": "frame_drop", "start_s": 2}]})", "x.json", sc).size(), 1u);
  const auto message = [&](const char* text) {
    try {
      (void)sim::parse_faults(text, "x.json", sc);
    } catch (const sim::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(R"({"schema": "wmm-faults/2", "faults": []})").find("x.json: /schema: must be \"wmm-faults/1\""), std::string::npos);
  EXPECT_NE(message(R"({"schema": "wmm-faults/1"})").find("x.json: /faults: required key missing"), std::string::npos);
  EXPECT_NE(message(R"({"schema": "wmm-faults/1", "faults": [}")").find("x.json: "), std::string::npos);
  EXPECT_NE(message(R"({"schema": "wmm-faults/1", "faults": {}})").find("/faults: must be an array"), std::string::npos);
}

TEST(FaultFile, CoreOnlyBackendsRefuseSupervisorFaults) {
  const sim::Scenario sc = sim::parse_scenario(one_fault(R"({"kind": "seam_invalid", "start_s": 1})").dump(), "f.json");
  sim::FixedBackend fixed(sc);
  try {
    (void)sim::run(sc, fixed, {});
    FAIL() << "ran a seam fault without the supervisor";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fault seam_invalid needs the firmware's supervisor"), std::string::npos) << e.what();
  }
}

// While it tracks, the node's tick is the core's: raw outputs equal the fixed backend's.
TEST(Sitl, TracksBitForBitLikeTheFixedCore) {
  const sim::Scenario sc = sim::parse_scenario(paper(20.0).dump(), "p.json");
  sim::FixedBackend fixed(sc);
  pil::SitlBackend sitl(sc);
  std::vector<sim::RawOutputs> a, b;
  sim::RunOptions oa, ob;
  oa.on_tick = [&a](const sim::TickInput&, const sim::TickOutput& o) { a.push_back(*o.raw); };
  ob.on_tick = [&b](const sim::TickInput&, const sim::TickOutput& o) { b.push_back(*o.raw); };
  (void)sim::run(sc, fixed, oa);
  (void)sim::run(sc, sitl, ob);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "tick " << k;
}

}  // namespace
}  // namespace wmm::faults_test
