#pragma once
// The station's end of the board's USART1 link (docs/telemetry.md): frames in through the
// project's wire decoder, with their exact bytes kept for the log; frames out with the station's
// own sequence numbers; what the stream says about the board (state, cause, latest Status);
// optionally every valid frame appended to a flight-recorder log as it arrives.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "serial_port.hpp"
#include "wmm/wire/frame.hpp"
#include "wmm/wire/log.hpp"

namespace wmm::station {

using Clock = std::chrono::steady_clock;

// One decoded frame and the bytes it came in (delimiter included).
struct Frame {
  wire::FrameView view;
  std::vector<std::uint8_t> bytes;
};

// A log file written one whole frame per write(2): a crash, Ctrl-C or an unplugged port leaves
// a file that ends after its last complete frame.
class LogFile {
 public:
  LogFile(const std::string& path, bool append);
  ~LogFile();
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;
  void write(const std::vector<std::uint8_t>& frame_bytes);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

class BoardLink {
 public:
  explicit BoardLink(SerialPort& port) : port_(port) {}

  // The next valid frame before `deadline`; nothing on timeout or when stop() says so.
  std::optional<Frame> next(Clock::time_point deadline);

  template <class M>
  void send(const M& msg) {
    std::uint8_t buf[wire::kMaxEncoded];
    const std::size_t n = wire::encode_frame(msg, seq_++, buf, sizeof buf);
    port_.write_all(buf, n);
  }
  // The board drops a frame whose sequence number repeats its last one: a harmless command
  // first (the board counts one sequence gap), then frames in order.
  void send_resync();

  // What the stream said so far.
  std::optional<wire::Hello> hello;       // the last Hello
  std::optional<wire::Status> status;     // the last Status
  std::optional<wire::ActuatorFrame> actuator;
  std::optional<wire::LogRecord> record;
  std::optional<wire::ErrorReport> last_fault;  // the last ErrorReport fault (detail: fw::Cause)
  std::uint32_t hellos = 0;
  std::uint32_t frames = 0;
  [[nodiscard]] std::uint32_t lost() const { return lost_done_ + seq_check_.lost() - lost_before_; }
  [[nodiscard]] std::uint32_t crc_errors() const { return decoder_.errors().crc - crc_before_; }
  [[nodiscard]] std::uint32_t frame_errors() const { return decoder_.errors().total() - errors_before_; }
  // Frames refused for their wire version, and the version of the last one (a board image of
  // another release).
  [[nodiscard]] std::uint32_t version_errors() const { return decoder_.errors().version; }
  [[nodiscard]] std::uint8_t last_version() const { return decoder_.errors().last_version; }

 private:
  void note(const Frame& f);
  SerialPort& port_;
  wire::FrameDecoder decoder_;
  wire::SequenceCheck seq_check_;
  std::vector<std::uint8_t> pending_;
  std::uint8_t buf_[512]{};
  std::size_t have_ = 0, at_ = 0;
  std::uint16_t seq_ = 0;
  std::uint32_t lost_before_ = 0, lost_done_ = 0;
  std::uint32_t crc_before_ = 0, errors_before_ = 0;
  bool counting_ = false;
};

// Set by SIGINT/SIGTERM: every wait ends early.
bool interrupted();
void clear_interrupt();
void install_interrupt_handler();

}  // namespace wmm::station
