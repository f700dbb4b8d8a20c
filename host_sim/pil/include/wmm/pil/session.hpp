#pragma once
// Host side of processor-in-the-loop: starts QEMU on the firmware image, connects to its USART1
// over a unix socket, waits for the firmware's Hello, sends the config and then runs lockstep
// ticks (sensor frame out, actuator frame back). QEMU is killed on every exit path: the
// destructor, a fatal signal of this process (SIGINT/SIGTERM/SIGHUP/SIGQUIT), or this process
// dying outright (PR_SET_PDEATHSIG in the child).
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmm/core/controller.hpp"
#include "wmm/wire/frame.hpp"

namespace wmm::pil {

// How frames travel: USART1 (the board's link, as QEMU models it: ~20 KB/s) or semihosting
// reads/writes on two FIFOs (a frame per call, much faster; the same HostLink in the firmware).
enum class Transport { usart, semihost };

struct Options {
  std::string firmware;                  // ELF image (wmm_qemu.elf)
  std::string qemu = "qemu-system-arm";  // the emulator to run
  Transport transport = Transport::semihost;
  std::chrono::milliseconds start_timeout{10'000};  // QEMU connects and the firmware says Hello
  std::chrono::milliseconds tick_timeout{2'000};    // one actuator frame
  std::string log_path;                  // QEMU's stdout/stderr; empty: a file in the temp folder
};

// Every failure of the link or the firmware, with what happened and where.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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

  [[nodiscard]] const Stats& stats() const { return stats_; }
  [[nodiscard]] const std::string& build_id() const { return build_id_; }
  [[nodiscard]] const std::string& log_path() const { return log_path_; }

 private:
  template <class M>
  void send(const M& msg);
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
  wire::FrameDecoder decoder_;
  std::vector<std::uint8_t> pending_;  // bytes read but not yet decoded
  std::size_t pending_pos_ = 0;
  wire::SequenceCheck rx_seq_;
  std::uint16_t tx_seq_ = 0;
  Stats stats_{};
};

// Describes a firmware error report ("sequence gap: expected 12, got 14" ...).
std::string describe(const wire::ErrorReport& e);

}  // namespace wmm::pil
