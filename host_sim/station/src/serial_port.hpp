#pragma once
// The board's serial link as a file descriptor: a serial device set to 921,600 baud 8N1, raw, no
// flow control, locked for this process (flock, and TIOCEXCL on a serial device), or a
// pseudo-terminal (QEMU, tools/qemu-board) set raw the same way. Every failure is a PortError whose message says what
// to do (the dialout group, another program holding the port, a wrong path).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace wmm::station {

class PortError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SerialPort {
 public:
  explicit SerialPort(const std::string& path);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Up to cap bytes, waiting at most timeout_ms; 0 on timeout. Throws PortError when the port
  // is gone (unplugged, the emulator stopped).
  std::size_t read(std::uint8_t* out, std::size_t cap, int timeout_ms);
  void write_all(const std::uint8_t* p, std::size_t n);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  bool exclusive_ = false;
};

}  // namespace wmm::station
