#include "wmm/pil/session.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "wmm/fw/supervisor.hpp"

namespace wmm::pil {

namespace {

// QEMU children alive now, for the fatal-signal handler (async-signal-safe: atomics only).
constexpr std::size_t kMaxChildren = 16;
std::array<std::atomic<pid_t>, kMaxChildren> g_children{};
struct sigaction g_previous[32];

void on_fatal_signal(int sig) {
  for (auto& c : g_children) {
    const pid_t p = c.load();
    if (p > 0) kill(p, SIGKILL);
  }
  sigaction(sig, &g_previous[sig], nullptr);
  raise(sig);
}

void install_signal_handlers() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, &g_previous[sig]);
  }
}

void register_child(pid_t p) {
  for (auto& c : g_children) {
    pid_t empty = 0;
    if (c.compare_exchange_strong(empty, p)) return;
  }
}

void unregister_child(pid_t p) {
  for (auto& c : g_children) {
    pid_t mine = p;
    if (c.compare_exchange_strong(mine, 0)) return;
  }
}

std::string tail_of(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  if (s.size() > 1500) s = "..." + s.substr(s.size() - 1500);
  return s.empty() ? std::string("(empty)") : s;
}

std::string errno_text(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

const char* code_name(wire::ErrorCode c) {
  switch (c) {
    case wire::ErrorCode::none: return "none";
    case wire::ErrorCode::sequence_gap: return "sequence gap";
    case wire::ErrorCode::sequence_duplicate: return "duplicate frame";
    case wire::ErrorCode::corrupted: return "corrupted frames";
    case wire::ErrorCode::bad_config: return "bad config";
    case wire::ErrorCode::unexpected_type: return "unexpected message type";
    case wire::ErrorCode::overrun: return "overrun";
    case wire::ErrorCode::fault: return "supervisor stop";
    case wire::ErrorCode::wire_version: return "frame of another wire version refused";
    case wire::ErrorCode::bad_limits: return "bad limits";
  }
  return "unknown error code";
}


}  // namespace

std::string describe(const wire::ErrorReport& e) {
  using C = wire::ErrorCode;
  std::ostringstream o;
  o << code_name(e.code);
  switch (e.code) {  // only what the code's fields mean (wmm/wire/messages.hpp)
    case C::sequence_gap: o << " (expected seq " << e.expected_seq << ", got " << e.got_seq << ": " << e.detail << " lost)"; break;
    case C::sequence_duplicate: o << " (seq " << e.got_seq << " came twice)"; break;
    case C::corrupted: o << " (" << e.detail << " decoder errors)"; break;
    case C::bad_config: o << " (field " << core::config_field_name(static_cast<core::ConfigError>(e.detail)) << ")"; break;
    case C::unexpected_type: o << " (message type " << e.detail << ")"; break;
    case C::overrun: o << " (" << e.detail << " overruns so far)"; break;
    case C::fault: o << " (cause " << fw::to_string(static_cast<fw::Cause>(e.detail)) << ")"; break;
    case C::wire_version:
      o << " (the frame was version " << (e.detail & 0xFFu) << "; the firmware speaks version " << (e.detail >> 8u) << ")";
      break;
    case C::bad_limits: o << " (field " << wire::limits_field_name(static_cast<wire::LimitsError>(e.detail)) << ")"; break;
    case C::none: break;
  }
  return o.str();
}

Session::Session(const core::Config& config, const Options& options) : options_(options) {
  if (options_.firmware.empty() || access(options_.firmware.c_str(), R_OK) != 0) {
    throw Error("pil: firmware image '" + options_.firmware +
                "' not found or unreadable (build the m4 preset: cmake --build --preset m4, or pass --firmware)");
  }
  char tmpl[] = "/tmp/wmm-pil-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) throw Error(errno_text("pil: mkdtemp"));
  dir_ = tmpl;
  socket_path_ = dir_ + "/usart1.sock";
  log_path_ = options_.log_path.empty() ? dir_ + "/qemu.log" : options_.log_path;
  try {
    install_signal_handlers();
    std::vector<std::string> args = {options_.qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none",
                                     "-nodefaults", "-kernel", options_.firmware};
    if (options_.transport == Transport::semihost) {
      // FIFOs opened read-write here, so that neither side's open() waits for the other.
      fifo_in_ = dir_ + "/to-firmware";
      fifo_out_ = dir_ + "/from-firmware";
      if (mkfifo(fifo_in_.c_str(), 0600) != 0 || mkfifo(fifo_out_.c_str(), 0600) != 0) fail(errno_text("mkfifo"));
      out_fd_ = open(fifo_in_.c_str(), O_RDWR | O_CLOEXEC);
      fd_ = open(fifo_out_.c_str(), O_RDWR | O_CLOEXEC);
      if (out_fd_ < 0 || fd_ < 0) fail(errno_text("open fifo"));
      args.insert(args.end(), {"-semihosting-config",
                               "enable=on,target=native,arg=wmm,arg=semihost,arg=" + fifo_in_ + ",arg=" + fifo_out_});
      start_qemu(args);
    } else {
      listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      if (listen_fd_ < 0) fail(errno_text("socket"));
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      std::strncpy(addr.sun_path, socket_path_.c_str(), sizeof addr.sun_path - 1);
      if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail(errno_text("bind"));
      if (listen(listen_fd_, 1) != 0) fail(errno_text("listen"));
      args.insert(args.end(), {"-chardev", "socket,id=usart1,path=" + socket_path_, "-serial", "chardev:usart1",
                               "-semihosting-config", "enable=on,target=native"});
      start_qemu(args);
      connect_usart();
      out_fd_ = fd_;
    }

    // The firmware announces itself once its receiver is on; then the config, then "configured".
    wire::Hello hello;
    wire::FrameView f = receive(options_.start_timeout, "the firmware's Hello");
    if (!wire::decode_payload(f, hello)) fail("expected Hello, got message type " + std::to_string(int(f.type)));
    build_id_.assign(hello.build_id.data(), strnlen(hello.build_id.data(), hello.build_id.size()));
    const std::uint8_t sync = 0;
    if (::write(out_fd_, &sync, 1) != 1) fail(errno_text("write"));  // resync delimiter
    send(wire::BoardConfig{config, wire::lockstep_limits()});  // a scenario starts at tick 0
    f = receive(options_.start_timeout, "the firmware's reply to the config");
    if (f.type == wire::MsgType::error) {
      wire::ErrorReport e;
      wire::decode_payload(f, e);
      fail("firmware refused the config: " + describe(e));
    }
    if (!wire::decode_payload(f, hello) || hello.configured != 1) fail("firmware did not acknowledge the config");
  } catch (...) {
    stop();
    throw;
  }
}

void Session::start_qemu(const std::vector<std::string>& args_in) {
  std::vector<std::string> args = args_in;
  const int log_fd = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) fail(errno_text(("open " + log_path_).c_str()));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) fail(errno_text("fork"));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // dies with us, even on SIGKILL
    if (getppid() != parent) _exit(127);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    dprintf(log_fd, "exec %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  close(log_fd);
  pid_ = pid;
  register_child(pid);
}

bool Session::qemu_exited(std::string& why) {
  int status = 0;
  if (pid_ <= 0 || waitpid(pid_, &status, WNOHANG) != pid_) return false;
  unregister_child(pid_);
  pid_ = -1;
  why = WIFEXITED(status) ? "QEMU exited with status " + std::to_string(WEXITSTATUS(status))
                          : "QEMU was killed by signal " + std::to_string(WTERMSIG(status));
  return true;
}

void Session::connect_usart() {
  // Accept QEMU's connection to the USART1 socket, watching for it dying first.
  const auto deadline = std::chrono::steady_clock::now() + options_.start_timeout;
  while (fd_ < 0) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, 50) > 0) {
      fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd_ < 0) fail(errno_text("accept"));
      return;
    }
    std::string why;
    if (qemu_exited(why)) fail(why + " before connecting to the link");
    if (std::chrono::steady_clock::now() > deadline) fail("QEMU did not connect within the start timeout");
  }
}

Session::~Session() { stop(); }

void Session::stop() {
  if (out_fd_ >= 0 && out_fd_ != fd_) close(out_fd_);
  if (fd_ >= 0) close(fd_);
  if (listen_fd_ >= 0) close(listen_fd_);
  fd_ = listen_fd_ = out_fd_ = -1;
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    unregister_child(pid_);
    pid_ = -1;
  }
  for (const std::string& f : {socket_path_, fifo_in_, fifo_out_}) {
    if (!f.empty()) unlink(f.c_str());
  }
  if (options_.log_path.empty() && !log_path_.empty()) unlink(log_path_.c_str());
  if (!dir_.empty()) rmdir(dir_.c_str());
  socket_path_.clear();
  dir_.clear();
}

void Session::fail(const std::string& what) {
  std::string msg = "pil: " + what + " [firmware " + options_.firmware + "]";
  if (!log_path_.empty()) msg += "\nQEMU output: " + tail_of(log_path_);
  throw Error(msg);
}

void Session::write_all(const std::uint8_t* p, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(out_fd_, p + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(errno_text("send to the firmware"));
    done += static_cast<std::size_t>(w);
  }
}

template <class M>
void Session::send(const M& msg) {
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  const std::size_t n = wire::encode_frame(msg, tx_seq_, buf.data(), buf.size());
  tx_seq_ = static_cast<std::uint16_t>(tx_seq_ + 1u);
  write_all(buf.data(), n);
}

void flip_payload_bit(std::uint8_t* frame, std::size_t n) {
  std::uint8_t& b = frame[n / 2];  // a payload byte: never byte 0 (COBS overhead) or the delimiter
  b = static_cast<std::uint8_t>((b ^ 0x10u) != 0u ? b ^ 0x10u : b ^ 0x20u);  // and never a new 0x00
}

void Session::send_sensor_frame(const wire::SensorFrame& in) {
  using Kind = InjectedFault::Kind;
  const Kind kind = options_.inject.tick == in.tick ? options_.inject.kind : Kind::none;
  if (kind == Kind::none) return send(in);
  if (kind == Kind::drop) tx_seq_ = static_cast<std::uint16_t>(tx_seq_ + 1u);  // as if a frame was lost
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  const std::size_t n = wire::encode_frame(in, tx_seq_, buf.data(), buf.size());
  tx_seq_ = static_cast<std::uint16_t>(tx_seq_ + 1u);
  if (kind == Kind::corrupt) flip_payload_bit(buf.data(), n);
  write_all(buf.data(), n);
  if (kind == Kind::duplicate) write_all(buf.data(), n);
}

InjectedFault parse_injected_fault(const std::string& text) {
  const auto at = text.find('@');
  const std::string kind = text.substr(0, at), tick = at == std::string::npos ? "" : text.substr(at + 1);
  InjectedFault f;
  if (kind == "drop") f.kind = InjectedFault::Kind::drop;
  else if (kind == "duplicate") f.kind = InjectedFault::Kind::duplicate;
  else if (kind == "corrupt") f.kind = InjectedFault::Kind::corrupt;
  else throw Error("fault '" + text + "': kind must be drop, duplicate or corrupt (KIND@TICK)");
  if (tick.empty() || tick.find_first_not_of("0123456789") != std::string::npos || tick.size() > 9) {
    throw Error("fault '" + text + "': expected a tick number after '@' (KIND@TICK)");
  }
  f.tick = static_cast<std::uint32_t>(std::stoul(tick));
  return f;
}

bool FirmwareFrames::push(std::uint8_t b, const std::string& waiting_for) {
  const std::uint32_t before = decoder_.errors().total();
  const bool done = decoder_.push(b);
  if (decoder_.errors().total() != before) {
    const wire::DecodeErrors& e = decoder_.errors();
    throw Error("corrupted frame from the firmware (crc " + std::to_string(e.crc) + ", cobs " + std::to_string(e.cobs) +
                ", truncated " + std::to_string(e.truncated) + ", length " + std::to_string(e.length) + ", version " +
                std::to_string(e.version) + ", type " + std::to_string(e.unknown_type) + ", overflow " +
                std::to_string(e.overflow) + ") while waiting for " + waiting_for);
  }
  if (!done) return false;
  const std::uint16_t seq = decoder_.frame().seq, expected = seq_.expected();
  switch (seq_.accept(seq)) {
    case wire::SeqVerdict::in_order: return true;
    case wire::SeqVerdict::duplicate:
      throw Error("duplicate frame from the firmware (seq " + std::to_string(seq) + ") while waiting for " + waiting_for);
    case wire::SeqVerdict::gap:
      throw Error("lost frames from the firmware: expected seq " + std::to_string(expected) + ", got " +
                  std::to_string(seq) + " while waiting for " + waiting_for);
  }
  return true;
}

wire::FrameView Session::receive(std::chrono::milliseconds timeout, const char* waiting_for) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    while (pending_pos_ < pending_.size()) {
      bool done = false;
      try {
        done = incoming_.push(pending_[pending_pos_++], waiting_for);
      } catch (const Error& e) {
        fail(e.what());
      }
      if (!done) continue;
      const wire::FrameView f = incoming_.frame();
      if (f.type == wire::MsgType::status) {
        if (wire::decode_payload(f, stats_.firmware)) stats_.have_firmware_status = true;
        continue;
      }
      if (f.type == wire::MsgType::error && !options_.fault_run) {
        wire::ErrorReport e;
        if (wire::decode_payload(f, e) && e.code != wire::ErrorCode::bad_config) {
          fail("the firmware reported " + describe(e) + " while the host waited for " + waiting_for);
        }
      }
      return f;
    }
    pending_.clear();
    pending_pos_ = 0;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) fail(std::string("timeout waiting for ") + waiting_for);
    pollfd p{fd_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min<long>(left.count(), 100)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) fail(errno_text("poll"));
    if (r == 0) {
      std::string why;
      if (qemu_exited(why)) fail(why + " while the host waited for " + waiting_for);
      continue;
    }
    std::array<std::uint8_t, 4096> buf{};
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n == 0) fail(std::string("the firmware closed the link while the host waited for ") + waiting_for);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno_text("read"));
    }
    pending_.assign(buf.begin(), buf.begin() + n);
  }
}

FaultyTick Session::step_faulty(const wire::SensorFrame& in, Link link) {
  const auto t0 = std::chrono::steady_clock::now();
  FaultyTick got;
  std::array<std::uint8_t, wire::kMaxEncoded> buf{};
  const std::size_t n = wire::encode_frame(in, tx_seq_, buf.data(), buf.size());
  tx_seq_ = static_cast<std::uint16_t>(tx_seq_ + 1u);
  if (link == Link::drop) return got;  // lost on the way: the firmware sees the gap next tick
  if (link == Link::corrupt) flip_payload_bit(buf.data(), n);
  write_all(buf.data(), n);
  const std::string what = "the answer to tick " + std::to_string(in.tick);
  for (;;) {
    const wire::FrameView f = receive(options_.tick_timeout, what.c_str());
    wire::ErrorReport e;
    wire::ActuatorFrame out;
    if (wire::decode_payload(f, e)) {
      got.reports.push_back(e);
      if (link == Link::corrupt && e.code == wire::ErrorCode::corrupted) break;  // no tick runs on it
    } else if (wire::decode_payload(f, out)) {
      if (out.tick != in.tick) fail("actuator frame for tick " + std::to_string(out.tick) + " answered tick " + std::to_string(in.tick));
      got.frame = out;
      break;
    } else {
      fail("expected " + what + ", got message type " + std::to_string(int(f.type)));
    }
  }
  stats_.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.ticks;
  return got;
}

wire::ActuatorFrame Session::step(const wire::SensorFrame& in) {
  const auto t0 = std::chrono::steady_clock::now();
  send_sensor_frame(in);
  const std::string what = "the actuator frame of tick " + std::to_string(in.tick);
  const wire::FrameView f = receive(options_.tick_timeout, what.c_str());
  wire::ActuatorFrame out;
  if (!wire::decode_payload(f, out)) fail("expected " + what + ", got message type " + std::to_string(int(f.type)));
  if (out.tick != in.tick) fail("actuator frame for tick " + std::to_string(out.tick) + " answered tick " + std::to_string(in.tick));
  if (out.state != 3) {
    fail("firmware is in state " + std::string(wire::state_name(out.state)) + " at tick " + std::to_string(in.tick) +
         " (fw_flags 0x" + [&] { std::ostringstream o; o << std::hex << out.fw_flags; return o.str(); }() + ")");
  }
  stats_.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.ticks;
  return out;
}

}  // namespace wmm::pil

