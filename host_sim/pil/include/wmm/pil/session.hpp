#pragma once
// Host side of processor-in-the-loop: starts QEMU on the firmware image, connects to its USART1
// over a unix socket, waits for the firmware's Hello, sends the config and then runs lockstep
// ticks (sensor frame out, actuator frame back). QEMU is killed on every exit path: the
// destructor, a fatal signal of this process (SIGINT/SIGTERM/SIGHUP/SIGQUIT), or this process
// dying outright (PR_SET_PDEATHSIG in the child).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmm/core/controller.hpp"
#include "wmm/sim/backend.hpp"
#include "wmm/wire/frame.hpp"

namespace wmm::pil {

// How frames travel: USART1 (the board's link, as QEMU models it: ~20 KB/s) or semihosting
// reads/writes on two FIFOs (a frame per call, much faster; the same HostLink in the firmware).
enum class Transport { usart, semihost };

// A link fault the host injects into its own sensor frames at one tick, to show that the
// firmware detects and reports it (tests; `wmm-pil-compare --inject KIND@TICK`).
struct InjectedFault {
  enum class Kind { none, drop, duplicate, corrupt } kind = Kind::none;
  std::uint32_t tick = 0;
};
// Parses "drop@120", "duplicate@5", "corrupt@0"; throws Error naming what is wrong.
InjectedFault parse_injected_fault(const std::string& text);

struct Options {
  std::string firmware;                  // ELF image (wmm_qemu.elf)
  std::string qemu = "qemu-system-arm";  // the emulator to run
  Transport transport = Transport::semihost;
  std::chrono::milliseconds start_timeout{10'000};  // QEMU connects and the firmware says Hello
  std::chrono::milliseconds tick_timeout{2'000};    // one actuator frame
  std::string log_path;                  // QEMU's stdout/stderr; empty: a file in the temp folder
  InjectedFault inject{};
  // A fault run (docs/faults.md): the firmware may leave tracking and report errors; step_faulty()
  // returns them instead of failing.
  bool fault_run = false;
};

// What one tick of a fault run brought back.
struct FaultyTick {
  std::vector<wire::ErrorReport> reports;    // in the order the firmware sent them
  std::optional<wire::ActuatorFrame> frame;  // none: the firmware did not run a tick
};

// Every failure of the link or the firmware, with what happened and where.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The firmware's byte stream as the host checks it: COBS/CRC framing, then the sequence number.
// A corrupted frame, a duplicate or a gap is never skipped: push() throws Error describing it.
class FirmwareFrames {
 public:
  // Feeds one byte; true when it completed an in-order frame, which frame() then describes.
  bool push(std::uint8_t b, const std::string& waiting_for);
  [[nodiscard]] const wire::FrameView& frame() const { return decoder_.frame(); }

 private:
  wire::FrameDecoder decoder_;
  wire::SequenceCheck seq_;
};

struct Stats {
  std::uint32_t ticks = 0;
  double wall_seconds = 0;         // time spent inside step()
  wire::Status firmware{};         // the firmware's last Status frame (stack, worst tick)
  bool have_firmware_status = false;
};

class Session {
 public:
  Session(const core::Config& config, const Options& options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // One lockstep tick; throws Error on a timeout, a corrupted/lost/duplicated frame, an error
  // report from the firmware, or a firmware that is not tracking.
  wire::ActuatorFrame step(const wire::SensorFrame& in);
  // One tick of a fault run (Options::fault_run): the frame is sent, lost (drop) or sent with a
  // flipped bit (corrupt); any state is accepted. A corrupted frame is answered by an
  // ErrorReport only, a lost one by nothing.
  using Link = sim::TickInput::Link;
  FaultyTick step_faulty(const wire::SensorFrame& in, Link link);

  [[nodiscard]] const Stats& stats() const { return stats_; }
  [[nodiscard]] const Options& options() const { return options_; }
  [[nodiscard]] const std::string& build_id() const { return build_id_; }
  [[nodiscard]] const std::string& log_path() const { return log_path_; }

 private:
  template <class M>
  void send(const M& msg);
  void send_sensor_frame(const wire::SensorFrame& in);  // applies options_.inject
  void write_all(const std::uint8_t* p, std::size_t n);
  // Next frame from the firmware (status frames are consumed here); throws on timeout.
  wire::FrameView receive(std::chrono::milliseconds timeout, const char* waiting_for);
  [[noreturn]] void fail(const std::string& what);
  void stop();
  void start_qemu(const std::vector<std::string>& args);
  void connect_usart();
  [[nodiscard]] bool qemu_exited(std::string& why);

  Options options_;
  std::string dir_, socket_path_, log_path_, build_id_;
  int listen_fd_ = -1, fd_ = -1;  // fd_: the firmware's bytes arrive here
  int out_fd_ = -1;                // and ours leave here (== fd_ for the socket)
  std::string fifo_in_, fifo_out_;
  int pid_ = -1;
  FirmwareFrames incoming_;
  std::vector<std::uint8_t> pending_;  // bytes read but not yet decoded
  std::size_t pending_pos_ = 0;
  std::uint16_t tx_seq_ = 0;
  Stats stats_{};
};

// Corrupts an encoded frame of n bytes in place: one bit of a payload byte, so the receiver's
// CRC (not its framing) catches it. Every injected corruption (PIL and sitl) goes through here.
void flip_payload_bit(std::uint8_t* frame, std::size_t n);

// Describes a firmware error report ("sequence gap: expected 12, got 14" ...).
std::string describe(const wire::ErrorReport& e);

}  // namespace wmm::pil
