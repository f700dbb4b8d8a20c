#include "commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "board_link.hpp"
#include "wmm/fw/supervisor.hpp"
#include "wmm/sim/quantize.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/robot.hpp"

namespace wmm::station {
namespace {

using std::chrono::duration;
using std::chrono::duration_cast;

// A failure with its message; caught in run().
struct Failed {
  std::string message;
};

Clock::time_point after(double s) { return Clock::now() + duration_cast<Clock::duration>(duration<double>(s)); }

std::string state_name(std::uint8_t s) {
  return s <= static_cast<std::uint8_t>(fw::State::fault) ? fw::to_string(static_cast<fw::State>(s)) : "?";
}
std::string cause_name(std::uint32_t c) {
  return c <= static_cast<std::uint32_t>(fw::Cause::estimate) ? fw::to_string(static_cast<fw::Cause>(c)) : "?";
}

std::string build_of(const std::array<char, 24>& id) {
  std::string s(id.data(), id.size());
  return s.substr(0, s.find('\0'));
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The port and what arrives on it.
struct Session {
  explicit Session(const Options& o) : opt(o), port(o.port), link(port) {}
  const Options& opt;
  SerialPort port;
  BoardLink link;
  std::unique_ptr<LogFile> log;
  bool logging = false;  // writing frames to log now
  std::uint32_t hellos_seen = 0;
  std::vector<std::uint8_t> states;  // the supervisor states the actuator frames showed, in order

  // The next frame (written to the log when logging); reports a board reset.
  std::optional<Frame> next(Clock::time_point deadline) {
    std::optional<Frame> f = link.next(deadline);
    if (!f) return f;
    if (f->view.type == wire::MsgType::hello && link.hellos != hellos_seen) {
      hellos_seen = link.hellos;
      std::cerr << "\nwmm-station: the board reset (a new Hello: build \"" << build_of(link.hello->build_id)
                << "\")" << (logging ? "; its log header starts a new log segment" : "") << "\n";
    }
    if (logging && log) log->write(f->bytes);
    if (link.actuator && (states.empty() || states.back() != link.actuator->state)) states.push_back(link.actuator->state);
    return f;
  }

  // Waits for the first actuator frame: the board runs and its state is known.
  void await_board() {
    const auto deadline = after(opt.timeout_s);
    while (!link.actuator) {
      if (!next(deadline)) {
        if (interrupted()) throw Failed{"interrupted"};
        std::ostringstream m;
        m << "no valid frame from " << opt.port << " within " << opt.timeout_s << " s";
        if (link.version_errors() > 0 && link.frames == 0) {
          m << ": the board speaks wire version " << int(link.last_version()) << " and this station version "
            << int(wire::kWireVersion) << " (" << link.version_errors()
            << " frames refused): flash the image built with this station, or use the station of the board's release";
        } else if (link.frames > 0) {
          m << " that says the board's state (" << link.frames << " other frames)";
        } else if (link.frame_errors() > 0) {
          m << " (" << link.frame_errors() << " invalid frames: a wrong baud rate? the board talks at 921,600 8N1)";
        } else {
          m << ": wrong port, wrong baud rate, or the board is not running";
        }
        throw Failed{m.str()};
      }
    }
  }

  [[nodiscard]] std::uint8_t state() const { return link.actuator->state; }

  // Frames until pred() holds, or the timeout; false on timeout.
  template <class Pred>
  bool watch(double seconds, Pred pred) {
    const auto deadline = after(seconds);
    while (!pred()) {
      if (!next(deadline)) return false;
    }
    return true;
  }

  void command(wire::OperatorCode c) {
    link.send_resync();
    link.send(wire::OperatorCommand{c});
  }

  [[nodiscard]] std::string why_not() const {
    std::string s = "the board is " + state_name(state());
    if (link.last_fault) s += " (cause " + cause_name(link.last_fault->detail) + ")";
    return s;
  }
};

// The live line: state, ticks, errors, estimates, link health.
class LiveLine {
 public:
  void update(const BoardLink& l, bool force = false) {
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 1000)) return;
    last_ = now;
    std::ostringstream s;
    if (l.record) {
      const wire::LogRecord& r = *l.record;
      const double e1 = sim::to_double(core::SeamError::from_raw(r.e1)) * 1e3;
      const double e2 = sim::to_double(core::SeamError::from_raw(r.e2)) * 1e3;
      const double e3 = sim::to_double(core::Angle::from_raw(r.e3)) * 1e3;
      const double a1 = sim::to_double(core::InvLength::from_raw(r.a1));
      const double a2 = sim::to_double(core::Ratio::from_raw(r.a2));
      s << state_name(r.state) << " tick " << r.tick << " e1 " << fixed(e1, 3) << " e2 " << fixed(e2, 3) << " mm e3 "
        << fixed(e3, 2) << " mrad";
      if ((r.log_flags & wire::kLogCoreStepped) != 0u && a1 > 0) {  // estimates: only where the core ran
        s << " L " << fixed(sim::to_double(core::Length::from_raw(r.links[0])) * 1e3, 1) << "/"
          << fixed(sim::to_double(core::Length::from_raw(r.links[1])) * 1e3, 1) << "/"
          << fixed(sim::to_double(core::Length::from_raw(r.links[2])) * 1e3, 1) << " r " << fixed(1e3 / a1, 2) << " b "
          << fixed(1e3 * a2 / a1, 1) << " mm";
      }
    } else if (l.actuator) {
      s << state_name(l.actuator->state) << " tick " << l.actuator->tick;
    } else {
      s << "waiting for the board";
    }
    s << " | lost " << l.lost() << " crc " << l.crc_errors();
    if (tty_) {
      std::cerr << "\r" << s.str() << "\033[K" << std::flush;
    } else {
      std::cerr << s.str() << "\n";
    }
  }
  void end() const {
    if (tty_) std::cerr << "\n";
  }

 private:
  bool tty_ = ::isatty(2) != 0;
  Clock::time_point last_{};
};

// The Config frame of a robot file (its supervisor block as the limits) or of a scenario file (the
// board's own limits), checked as the board would.
struct Upload {
  wire::BoardConfig config;
};

Upload load_upload(const std::string& file, bool board_checks) {
  // The schema says which loader; a file the loaders refuse never reaches the board.
  std::string schema;
  try {
    std::ifstream in(file, std::ios::binary);
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.is_object() && j.contains("schema") && j["schema"].is_string()) schema = j["schema"].get<std::string>();
  } catch (const nlohmann::json::exception&) {
  }
  Upload u;
  if (schema == "wmm-robot/1") {
    const sim::Robot r = sim::load_robot(file, board_checks);
    u.config = {sim::core_config(r), sim::board_limits(r)};
  } else {
    const sim::Scenario sc = sim::load_scenario(file);
    u.config = {board_checks ? sim::core_config(sim::robot_of(sc)) : sim::core_config(sc), wire::BoardLimits{}};
  }
  return u;
}

// Sends the config, waits for the log header that echoes it or for the board's refusal. With
// log_path, the log is opened (an existing one is replaced unless appending) only then, and
// starts with that header: a refused or unanswered upload leaves an existing log as it was.
void upload(Session& s, const Upload& u, const std::string& log_path = "", bool append = false) {
  if (s.state() == static_cast<std::uint8_t>(fw::State::tracking)) {
    throw Failed{"the board is tracking: stop it first (wmm-station stop); it refuses a new config mid-weld"};
  }
  s.link.send_resync();
  s.link.send(u.config);
  const auto want = wire::config_words(u.config.core);
  const auto deadline = after(s.opt.timeout_s);
  for (;;) {
    std::optional<Frame> f = s.next(deadline);
    if (!f) {
      if (interrupted()) throw Failed{"interrupted"};
      throw Failed{"no answer to the config from the board within " + fixed(s.opt.timeout_s, 1) +
                   " s (neither its log header nor a refusal)"};
    }
    if (f->view.type == wire::MsgType::log_header) {
      wire::LogHeader h;
      if (wire::decode_payload(f->view, h) && wire::config_words(h.config) == want) {
        if (!log_path.empty()) {
          s.log = std::make_unique<LogFile>(log_path, append);
          s.log->write(f->bytes);  // the segment starts with the header of this config
          s.logging = true;
        }
        return;
      }
    }
    wire::ErrorReport e;
    if (!wire::decode_payload(f->view, e)) continue;
    if (e.code == wire::ErrorCode::bad_config) {
      const auto field = static_cast<core::ConfigError>(e.detail);
      throw Failed{std::string("the board refused the config: field ") + core::config_field_name(field) +
                   " (core::ConfigError " + std::to_string(e.detail) + ")"};
    }
    if (e.code == wire::ErrorCode::bad_limits) {
      const auto field = static_cast<wire::LimitsError>(e.detail);
      throw Failed{std::string("the board refused the config: field ") + wire::limits_field_name(field) +
                   " (wire::LimitsError " + std::to_string(e.detail) + ")"};
    }
    if (e.code == wire::ErrorCode::wire_version) {
      throw Failed{"the board refused the config: it speaks wire version " + std::to_string(e.detail >> 8u) +
                   ", the frame was version " + std::to_string(e.detail & 0xFFu)};
    }
  }
}

template <class Body>
int run(const Options& o, Body body) {
  install_interrupt_handler();
  try {
    return body();
  } catch (const Failed& f) {
    std::cerr << (::isatty(2) ? "\n" : "") << "wmm-station: " << f.message << "\n";
  } catch (const PortError& e) {
    std::cerr << (::isatty(2) ? "\n" : "") << "wmm-station: " << e.what() << "\n";
  } catch (const sim::ScenarioError& e) {
    std::cerr << "wmm-station: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "wmm-station: " << o.port << ": " << e.what() << "\n";
  }
  return 1;
}

void print_flags(std::uint32_t fw) {
  std::cout << "actuators: wheels " << ((fw & wire::kFwWheelsBraked) ? "braked" : "driven") << ", servos "
            << ((fw & wire::kFwServosHolding) ? "holding" : "moving") << ", torch "
            << ((fw & wire::kFwTorchOn) ? "on" : "off") << "\n";
}

}  // namespace

int cmd_status(const Options& o) {
  return run(o, [&] {
    Session s(o);
    s.await_board();
    const bool got = s.watch(o.timeout_s, [&] { return s.link.status.has_value(); });
    if (s.link.hello) {
      const wire::Hello& h = *s.link.hello;
      std::cout << "hello: build \"" << build_of(h.build_id) << "\", configured " << int(h.configured) << ", state "
                << state_name(h.state) << "\n";
    } else {
      std::cout << "hello: not seen (the board says Hello at reset only)\n";
    }
    std::cout << "state: " << state_name(s.state()) << " at tick " << s.link.actuator->tick << "\n";
    if (!got) {
      std::cerr << "wmm-station: no Status frame within " << o.timeout_s << " s (the board sends one every 100 ticks)\n";
      return 1;
    }
    const wire::Status& st = *s.link.status;
    std::cout << "status: ticks " << st.ticks << ", stack used " << st.stack_used << " B, worst tick " << st.worst_tick
              << " counts";
    if (st.counter_hz > 0) std::cout << " (" << fixed(1e6 * st.worst_tick / st.counter_hz, 1) << " us)";
    std::cout << ", overruns " << st.overruns << ", link errors " << st.link_errors << ", seam errors " << st.seam_errors
              << ", uart overruns " << st.uart_overruns << "\n";
    return 0;
  });
}

int cmd_upload(const Options& o, const std::string& file) {
  return run(o, [&] {
    const Upload u = load_upload(file, o.board_checks);
    Session s(o);
    s.await_board();
    upload(s, u);
    std::cout << "upload: the board accepted " << file << " (its log header echoes the config)\n";
    if (!u.config.limits.auto_start) {
      std::cout << "note: the board takes an accepted config as a start request: it tracks after "
                << u.config.limits.arm_ticks << " ticks of valid sensors (supervisor.arm_ticks)\n";
    }
    return 0;
  });
}

int cmd_start(const Options& o) {
  return run(o, [&] {
    Session s(o);
    s.await_board();
    const auto st = static_cast<fw::State>(s.state());
    if (st == fw::State::tracking) {
      std::cout << "start: already tracking\n";
      return 0;
    }
    if (st == fw::State::safe_stop) throw Failed{s.why_not() + ": clear it first (wmm-station clear)"};
    if (st == fw::State::fault) throw Failed{"the board is in fault: only a reset leaves it"};
    s.command(wire::OperatorCode::start);
    const bool ok = s.watch(o.timeout_s, [&] {
      const auto now = static_cast<fw::State>(s.state());
      return now == fw::State::tracking || now == fw::State::safe_stop || now == fw::State::fault;
    });
    if (!ok) throw Failed{"the board did not start tracking within " + fixed(o.timeout_s, 1) + " s: " + s.why_not()};
    if (s.state() != static_cast<std::uint8_t>(fw::State::tracking)) throw Failed{"start refused: " + s.why_not()};
    std::cout << "start: tracking at tick " << s.link.actuator->tick << "\n";
    return 0;
  });
}

int cmd_stop(const Options& o) {
  return run(o, [&] {
    Session s(o);
    s.await_board();
    const bool was_tracking = s.state() == static_cast<std::uint8_t>(fw::State::tracking);
    s.command(wire::OperatorCode::stop);  // also drops a pending start
    if (!was_tracking) {
      std::cout << "stop: the board was not tracking (" << state_name(s.state()) << "); a pending start is dropped\n";
      return 0;
    }
    const bool ok = s.watch(o.timeout_s, [&] { return s.state() != static_cast<std::uint8_t>(fw::State::tracking); });
    if (!ok) throw Failed{"the board still tracks " + fixed(o.timeout_s, 1) + " s after the stop"};
    (void)s.watch(0.2, [&] { return s.link.last_fault.has_value(); });
    std::cout << "stop: " << s.why_not() << " at tick " << s.link.actuator->tick << "\n";
    print_flags(s.link.actuator->fw_flags);
    return s.state() == static_cast<std::uint8_t>(fw::State::safe_stop) ? 0 : 1;
  });
}

int cmd_clear(const Options& o) {
  return run(o, [&] {
    Session s(o);
    s.await_board();
    if (s.state() != static_cast<std::uint8_t>(fw::State::safe_stop)) {
      std::cout << "clear: nothing to clear (" << state_name(s.state()) << ")\n";
      return s.state() == static_cast<std::uint8_t>(fw::State::fault) ? 1 : 0;
    }
    s.command(wire::OperatorCode::clear);
    const bool ok = s.watch(o.timeout_s, [&] { return s.state() != static_cast<std::uint8_t>(fw::State::safe_stop); });
    if (!ok) throw Failed{"the board is still in safe_stop " + fixed(o.timeout_s, 1) + " s after the clear"};
    std::cout << "clear: " << state_name(s.state()) << "\n";
    return 0;
  });
}

namespace {

// Records (and shows) the stream until the time is up or Ctrl-C; `until` ends it early.
template <class Until>
void stream(Session& s, double seconds, Until until) {
  LiveLine line;
  const auto end = seconds > 0 ? after(seconds) : Clock::time_point::max();
  Clock::time_point last_frame = Clock::now();
  while (!interrupted() && Clock::now() < end) {
    const auto deadline = std::min(end, after(0.25));
    if (s.next(deadline)) {
      last_frame = Clock::now();
      line.update(s.link);
      if (until()) break;
    } else if (Clock::now() - last_frame > duration_cast<Clock::duration>(duration<double>(s.opt.timeout_s))) {
      line.end();
      throw Failed{"no frame from the board for " + fixed(s.opt.timeout_s, 1) + " s (board stopped or unplugged)"};
    }
  }
  line.update(s.link, true);
  line.end();
}

}  // namespace

int cmd_record(const Options& o, const std::string& log) {
  return run(o, [&] {
    Session s(o);
    s.log = std::make_unique<LogFile>(log, o.append);
    s.logging = true;
    try {
      stream(s, o.seconds, [] { return false; });
    } catch (const PortError& e) {
      throw Failed{std::string(e.what()) + "; " + log + " ends after its last complete frame"};
    } catch (const Failed& f) {
      throw Failed{f.message + "; " + log + " ends after its last complete frame"};
    }
    std::cout << "record: " << log << ": " << s.link.frames << " frames, " << s.link.lost() << " lost, "
              << s.link.crc_errors() << " CRC errors" << (interrupted() ? " (stopped by a signal)" : "") << "\n";
    return 0;
  });
}

int cmd_monitor(const Options& o) {
  return run(o, [&] {
    Session s(o);
    stream(s, o.seconds, [] { return false; });
    return 0;
  });
}

int cmd_weld(const Options& o, const std::string& file, const std::string& log) {
  return run(o, [&] {
    const Upload u = load_upload(file, o.board_checks);
    Session s(o);
    s.await_board();
    const auto st0 = static_cast<fw::State>(s.state());
    if (st0 == fw::State::safe_stop) throw Failed{s.why_not() + ": clear it first (wmm-station clear)"};
    if (st0 == fw::State::fault) throw Failed{"the board is in fault: only a reset leaves it"};
    std::uint32_t tracked = 0;
    std::deque<std::pair<std::int32_t, std::int32_t>> last;  // e1, e2 of the last 10 s of tracking
    const auto window = static_cast<std::size_t>(std::lround(10.0 / sim::to_double(u.config.core.period)));
    const auto is_tracking = [&] { return s.state() == static_cast<std::uint8_t>(fw::State::tracking); };
    std::optional<std::uint32_t> last_counted;
    const auto count = [&] {
      if (!s.link.record || s.link.record->tick == last_counted) return;
      last_counted = s.link.record->tick;
      if (s.link.record->state != static_cast<std::uint8_t>(fw::State::tracking)) return;
      ++tracked;
      last.emplace_back(s.link.record->e1, s.link.record->e2);
      if (last.size() > window) last.pop_front();
    };
    std::string ended;
    // A weld that fails after the config went out must not leave the board about to track.
    const auto stop_anyway = [&] {
      try {
        s.command(wire::OperatorCode::stop);
      } catch (const PortError&) {
      }
    };
    try {
      upload(s, u, log, o.append);
      std::cout << "weld: config accepted; waiting for tracking\n";
      if (st0 != fw::State::tracking) s.command(wire::OperatorCode::start);
      if (!s.watch(o.timeout_s, [&] { return is_tracking() || s.state() > 3; })) {
        throw Failed{"the board did not start tracking within " + fixed(o.timeout_s, 1) + " s: " + s.why_not()};
      }
      if (!is_tracking()) throw Failed{"start refused: " + s.why_not()};
      std::cout << "weld: tracking" << (o.seconds > 0 ? " for " + fixed(o.seconds, 1) + " s" : "") << "\n";
      stream(s, o.seconds, [&] {
        count();
        return !is_tracking();
      });
      ended = interrupted() ? "interrupted" : (is_tracking() ? "time up" : "the board left tracking");
      clear_interrupt();  // Ctrl-C ends the weld: stop it and wait for that as usual
      if (is_tracking()) {
        s.command(wire::OperatorCode::stop);
        if (!s.watch(o.timeout_s, [&] { count(); return !is_tracking(); })) {
          throw Failed{"the board still tracks " + fixed(o.timeout_s, 1) + " s after the stop"};
        }
      }
      (void)s.watch(0.3, [&] { return false; });  // the fault report and a few more frames into the log
    } catch (const PortError& e) {
      throw Failed{std::string(e.what()) + (s.log ? "; " + log + " ends after its last complete frame" : "")};
    } catch (const Failed&) {
      clear_interrupt();
      stop_anyway();
      throw;
    }
    double m1 = 0, m2 = 0;
    for (const auto& [e1, e2] : last) {
      m1 = std::max(m1, std::abs(sim::to_double(core::SeamError::from_raw(e1))));
      m2 = std::max(m2, std::abs(sim::to_double(core::SeamError::from_raw(e2))));
    }
    const std::string cause = s.link.last_fault ? cause_name(s.link.last_fault->detail) : "none";
    std::cout << "weld: " << ended << "; " << tracked << " ticks tracked; final state " << state_name(s.state())
              << " (cause " << cause << "); max |e1| " << fixed(m1 * 1e3, 4) << " mm, max |e2| " << fixed(m2 * 1e3, 4)
              << " mm over the last " << last.size() << " ticks tracked (10 s at most); frames lost " << s.link.lost()
              << "; log " << log << "\n";
    std::cout << "states:";
    for (std::size_t i = 0; i < s.states.size(); ++i) std::cout << (i == 0 ? " " : " -> ") << state_name(s.states[i]);
    std::cout << " (cause " << cause << ")\n";
    print_flags(s.link.actuator->fw_flags);
    const bool clean = tracked > 0 && s.state() == static_cast<std::uint8_t>(fw::State::safe_stop) &&
                       cause == "stop_request";
    return clean ? 0 : 1;
  });
}

}  // namespace wmm::station
