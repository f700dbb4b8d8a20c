// One main loop, three images: the same config, sensor readings, operator commands and faults
// through the board's loop (fake role backends, the board's SysTick pacing with a fake timer),
// wmm_qemu's lockstep node (sensors in frames) and SITL's node (sensors in frames, actuator
// commands to the plant) give the same supervisor states, error reports and actuator frames,
// tick by tick.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <utility>
#include <string>
#include <vector>

#include "wmm/core/paper_config.hpp"
#include "wmm/fw/board_pacing.hpp"
#include "wmm/fw/lockstep_node.hpp"
#include "wmm/fw/main_loop.hpp"
#include "wmm/fw/schedule.hpp"
#include "wmm/pil/sitl_roles.hpp"

namespace core = wmm::core;
namespace fw = wmm::fw;
namespace hal = wmm::hal;
namespace w = wmm::wire;

namespace {

struct FakeSerial {
  std::deque<std::uint8_t> rx;
  std::vector<std::uint8_t> tx;
  void write(const std::uint8_t* p, std::size_t n) { tx.insert(tx.end(), p, p + n); }
  bool read(std::uint8_t& b) {
    if (rx.empty()) return false;
    b = rx.front();
    rx.pop_front();
    return true;
  }
};
struct FakeCycles {
  std::uint32_t t = 0;
  void start() {}
  std::uint32_t now() { return t += 10; }
};
struct FakeTimer {
  std::uint32_t pending = 0;
  void start(std::uint32_t) {}
  std::uint32_t take() { return std::exchange(pending, 0u); }
};
struct FakeWatchdog {
  int kicks = 0;
  void start(std::uint32_t) {}
  void kick() { ++kicks; }
};
static_assert(hal::SerialLink<FakeSerial> && hal::CycleCounter<FakeCycles> && hal::TickTimer<FakeTimer> &&
              hal::Watchdog<FakeWatchdog>);

// The board's roles, reading the readings the script sets (not through any frame).
struct Readings {
  hal::SeamSample seam;
  hal::JointReading joints;
  bool encoders = true;
};
struct BoardSeam {
  const Readings* r;
  [[nodiscard]] hal::SeamSample read() const { return r->seam; }
};
struct BoardJoints {
  const Readings* r;
  std::array<core::Angle, 3> target{};
  [[nodiscard]] hal::JointReading read() const { return r->joints; }
  void set_targets(const std::array<core::Angle, 3>& p, const std::array<core::Rate, 3>&) { target = p; }
};
struct BoardWheels {
  const Readings* r;
  std::array<core::WheelRate, 2> speeds{};
  bool braked = true;
  void set_speeds(const std::array<core::WheelRate, 2>& s) {
    speeds = s;
    braked = false;
  }
  void brake() {
    speeds = {};
    braked = true;
  }
  [[nodiscard]] bool feedback_valid() const { return r->encoders; }
};
struct BoardTorch {
  bool on = false;
  void set(bool v) { on = v; }
};
struct BoardHal {
  BoardSeam seam;
  BoardJoints joints;
  BoardWheels wheels;
  BoardTorch torch;
};
static_assert(hal::SeamSensor<BoardSeam> && hal::JointServos<BoardJoints> && hal::WheelDrive<BoardWheels> &&
              hal::TorchOutput<BoardTorch>);

struct NoStack {
  std::uint32_t operator()() const { return 0; }
};

template <class M>
std::vector<std::uint8_t> frame(const M& m, std::uint16_t seq) {
  std::vector<std::uint8_t> buf(w::kMaxEncoded);
  buf.resize(w::encode_frame(m, seq, buf.data(), buf.size()));
  return buf;
}

// What an image sent in one step: error reports and actuator frames, in order, as text.
std::vector<std::string> sent(std::vector<std::uint8_t>& tx, w::FrameDecoder& dec) {
  std::vector<std::string> out;
  for (const std::uint8_t b : tx) {
    if (!dec.push(b)) continue;
    w::ErrorReport e;
    w::ActuatorFrame a;
    if (w::decode_payload(dec.frame(), e)) {
      out.push_back("error " + std::to_string(static_cast<int>(e.code)) + " detail " + std::to_string(e.detail));
    } else if (w::decode_payload(dec.frame(), a)) {
      std::string s = "tick " + std::to_string(a.tick) + " state " + w::state_name(a.state) + " fw " +
                      std::to_string(a.fw_flags) + " core " + std::to_string(a.core_flags);
      for (auto v : a.theta_dot) s += " " + std::to_string(v);
      s += " " + std::to_string(a.omega_rw) + " " + std::to_string(a.omega_lw) + " " + std::to_string(a.e4) + " " +
           std::to_string(a.e6) + " " + std::to_string(a.links[0]) + " " + std::to_string(a.a1);
      out.push_back(s);
    }
  }
  tx.clear();
  EXPECT_EQ(dec.errors().total(), 0u);
  return out;
}

// One step of the script: an optional operator command, then one tick on these readings.
struct Step {
  w::OperatorCode command = w::OperatorCode::none;
  Readings readings;
};

Readings home() {
  Readings r;
  r.seam = {core::SeamError::from(0.005), core::SeamError::from(0.005), core::Angle::from(0.26),
            core::Speed::from(0.0075), core::Rate::from(0.0), true};
  r.joints = {{core::Angle::from(2.356194490192345), core::Angle::from(-1.5707963267948966),
               core::Angle::from(0.7853981633974483)},
              true};
  return r;
}

std::vector<Step> script() {
  std::vector<Step> s;
  auto add = [&](int n, Readings r, w::OperatorCode c = w::OperatorCode::none) {
    for (int i = 0; i < n; ++i) s.push_back({i == 0 ? c : w::OperatorCode::none, r});
  };
  Readings r = home();
  add(10, r);                           // armed; the config was the start request: tracking after arm_ticks
  Readings lost = r;
  lost.seam.valid = false;
  add(3, lost);                         // ridden through (seam_ride_through_ticks = 5)
  add(10, r);
  add(8, lost);                         // → safe_stop (sensor_invalid)
  add(5, r, w::OperatorCode::clear);    // → idle → armed
  add(20, r, w::OperatorCode::start);   // → tracking after arm_ticks
  Readings off = r;
  off.joints.theta[1] = core::Angle::from(-1.5707963267948966 + 0.2);  // beyond the 0.1 rad reach limit
  add(6, off);                          // → safe_stop (reach)
  add(3, r, w::OperatorCode::clear);
  add(10, r, w::OperatorCode::start);
  Readings no_enc = r;
  no_enc.encoders = false;
  add(4, no_enc);                       // → safe_stop (sensor_invalid)
  add(2, r, w::OperatorCode::clear);
  add(12, r, w::OperatorCode::start);
  add(5, r, w::OperatorCode::stop);     // → safe_stop (stop_request)
  return s;
}

w::BoardConfig config() {
  w::BoardConfig c{core::paper_config(core::WheelLaw::pe), w::BoardLimits{}};
  c.limits.arm_ticks = 4;
  c.limits.reach_limit = core::Angle::from(0.1);
  return c;
}

// The board image's loop on fake backends.
struct BoardRig {
  Readings now = home();
  BoardHal board{{&now}, {&now, {}}, {&now, {}, true}, {}};
  FakeSerial serial;
  hal::HostLink<FakeSerial> link{serial};
  FakeCycles cycles;
  fw::PeriodicSchedule schedule{{1000, 1'000'000, 50}};
  FakeTimer timer;
  FakeWatchdog dog;
  using Pacing = fw::BoardPacing<FakeTimer, FakeWatchdog>;
  Pacing pacing{schedule, timer, dog};
  fw::MainLoop<BoardHal, FakeSerial, FakeCycles, Pacing> loop{
      board, link, cycles, pacing, fw::LoopOptions{1'000'000, 100, true, w::LogSource::board}};
};

}  // namespace

TEST(MainLoop, BoardLockstepAndSitlRunTheSameTicks) {
  const std::vector<Step> steps = script();

  // The board: roles read the script's readings; SysTick pacing, one period per step.
  BoardRig rig;
  Readings& now = rig.now;
  BoardHal& board = rig.board;
  FakeSerial& board_serial = rig.serial;
  FakeTimer& timer = rig.timer;
  FakeWatchdog& dog = rig.dog;
  auto& board_loop = rig.loop;
  w::FrameDecoder board_dec;

  // The lockstep node: readings in sensor frames.
  FakeSerial node_serial;
  FakeCycles node_cycles;
  fw::LockstepNode<FakeSerial, FakeCycles, fw::QemuRoles<FakeSerial, NoStack>> node(node_serial, node_cycles,
                                                                                    fw::LockstepOptions{}, node_serial, NoStack{});
  w::FrameDecoder node_dec;

  // SITL: the lockstep pacing, and roles that hand the commands to the plant.
  FakeSerial sitl_serial;
  FakeCycles sitl_cycles;
  wmm::pil::PlantCommands plant;
  fw::LockstepNode<FakeSerial, FakeCycles, wmm::pil::SitlHal> sitl(sitl_serial, sitl_cycles, fw::LockstepOptions{}, plant);
  w::FrameDecoder sitl_dec;

  std::uint16_t board_seq = 0, node_seq = 0;
  auto to_board = [&](const auto& m) {
    const auto f = frame(m, board_seq++);
    board_serial.rx.insert(board_serial.rx.end(), f.begin(), f.end());
  };
  auto to_node = [&](const auto& m) {  // the same frames to wmm_qemu's node and to SITL's
    const auto f = frame(m, node_seq++);
    node_serial.rx.insert(node_serial.rx.end(), f.begin(), f.end());
    sitl_serial.rx.insert(sitl_serial.rx.end(), f.begin(), f.end());
  };
  auto run_node = [&] {
    while (!node_serial.rx.empty()) node.poll();
    while (!sitl_serial.rx.empty()) sitl.poll();
  };

  to_board(config());
  board_loop.run_once();  // no period elapsed: the config only
  to_node(config());
  run_node();
  (void)sent(board_serial.tx, board_dec);
  (void)sent(node_serial.tx, node_dec);
  (void)sent(sitl_serial.tx, sitl_dec);

  std::vector<std::string> states;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& st = steps[k];
    if (st.command != w::OperatorCode::none) {
      to_board(w::OperatorCommand{st.command});
      to_node(w::OperatorCommand{st.command});
    }
    now = st.readings;
    timer.pending = 10;  // 10 ms of 1 kHz SysTick
    board_loop.run_once();  // the command (if any), then the tick
    w::SensorFrame f;
    f.tick = static_cast<std::uint32_t>(k);
    for (std::size_t i = 0; i < 3; ++i) f.theta[i] = st.readings.joints.theta[i].raw();
    f.e1 = st.readings.seam.e1.raw();
    f.e2 = st.readings.seam.e2.raw();
    f.e3 = st.readings.seam.e3.raw();
    f.v_R = st.readings.seam.v_R.raw();
    f.omega_R = st.readings.seam.omega_R.raw();
    f.valid = static_cast<std::uint8_t>((st.readings.seam.valid ? w::kValidSeam : 0u) |
                                        (st.readings.joints.valid ? w::kValidJoints : 0u) |
                                        (st.readings.encoders ? w::kValidEncoders : 0u));
    to_node(f);
    run_node();
    const std::vector<std::string> b = sent(board_serial.tx, board_dec);
    const std::vector<std::string> n = sent(node_serial.tx, node_dec);
    ASSERT_EQ(b, n) << "step " << k;
    ASSERT_EQ(sent(sitl_serial.tx, sitl_dec), n) << "step " << k;
    ASSERT_FALSE(b.empty()) << "step " << k;
    states.push_back(w::state_name(board_loop.app().frame().state));
    // The board's actuators did what its frame says.
    EXPECT_EQ(board.torch.on, (board_loop.app().frame().fw_flags & w::kFwTorchOn) != 0u) << "step " << k;
    EXPECT_EQ(board.wheels.braked, (board_loop.app().frame().fw_flags & w::kFwWheelsBraked) != 0u) << "step " << k;
    // SITL's plant receives the board's commands.
    EXPECT_EQ(plant.torch, board.torch.on) << "step " << k;
    EXPECT_EQ(plant.braked, board.wheels.braked) << "step " << k;
    EXPECT_EQ(plant.wheel_speeds, board.wheels.speeds) << "step " << k;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(plant.joint_rates[i].raw(), board_loop.app().frame().theta_dot[i]) << "step " << k;
    }
  }
  EXPECT_EQ(dog.kicks, static_cast<int>(steps.size()));  // once per control tick

  // The script went where it was written to go (so the comparison covered every state change).
  auto count = [&](const std::string& s) { return std::count(states.begin(), states.end(), s); };
  EXPECT_GT(count("tracking"), 30);
  EXPECT_GT(count("safe_stop"), 4);
  EXPECT_GT(count("armed"), 4);
  EXPECT_EQ(states.back(), "safe_stop");
  EXPECT_EQ(board_loop.app().supervisor().cause(), fw::Cause::stop_request);
  EXPECT_EQ(node.app().supervisor().cause(), fw::Cause::stop_request);
}

TEST(MainLoop, BoardRefusesBadLimitsAndKeepsItsConfig) {
  BoardRig rig;
  auto& loop = rig.loop;
  FakeSerial& serial = rig.serial;
  ASSERT_EQ(loop.boot_with(config()), core::ConfigError::kOk);
  w::BoardConfig bad = config();
  bad.limits.following_limit = core::Angle::from(0.5);  // beyond the 0.3 rad envelope
  bad.core.wheel_law = core::WheelLaw::paper;
  const auto f = frame(bad, 0);
  serial.rx.insert(serial.rx.end(), f.begin(), f.end());
  serial.tx.clear();
  loop.run_once();
  w::FrameDecoder dec;
  const std::vector<std::string> out = sent(serial.tx, dec);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], "error " + std::to_string(static_cast<int>(w::ErrorCode::bad_limits)) + " detail " +
                        std::to_string(static_cast<int>(w::LimitsError::kFollowingLimit)));
  EXPECT_EQ(loop.config().core.wheel_law, core::WheelLaw::pe);
  EXPECT_EQ(loop.config().limits, config().limits);
}
