#include "serial_port.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

namespace wmm::station {
namespace {

std::string open_advice(const std::string& path, int err) {
  switch (err) {
    case ENOENT:
      return path + ": no such port (is the board plugged in? `ls /dev/ttyACM* /dev/ttyUSB*` lists serial devices; "
                    "tools/qemu-board prints the port of the emulated board)";
    case EACCES:
    case EPERM:
      return path + ": permission denied (serial devices belong to the `dialout` group: "
                    "`sudo usermod -aG dialout $USER`, then log in again)";
    case EBUSY:
      return path + ": port busy: another program has it open (close the other wmm-station, screen or minicom)";
    default: return path + ": cannot open: " + std::strerror(err);
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw PortError(open_advice(path, errno));
  if (!::isatty(fd_)) {
    ::close(fd_);
    throw PortError(path + ": not a serial port or pseudo-terminal");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno == EWOULDBLOCK ? EBUSY : errno;
    ::close(fd_);
    throw PortError(open_advice(path, err));
  }
  // Nobody else may open a serial device while the station runs. Not on a pseudo-terminal: there
  // the flag outlives the station (the emulator keeps the master open), so a station that was
  // killed would lock every later one out; flock covers it.
  struct stat st {};
  const bool pty = ::fstat(fd_, &st) == 0 && major(st.st_rdev) >= 136 && major(st.st_rdev) <= 143;
  exclusive_ = !pty && ::ioctl(fd_, TIOCEXCL) == 0;
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const int err = errno;
    ::close(fd_);
    throw PortError(path + ": cannot read the port settings: " + std::strerror(err));
  }
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, B921600) != 0 || ::cfsetospeed(&t, B921600) != 0 || ::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int err = errno;
    ::close(fd_);
    throw PortError(path + ": cannot set 921600 baud 8N1 raw: " + std::strerror(err));
  }
  (void)::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ < 0) return;
  if (exclusive_) (void)::ioctl(fd_, TIOCNXCL);
  ::close(fd_);
}

std::size_t SerialPort::read(std::uint8_t* out, std::size_t cap, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw PortError(path_ + ": " + std::strerror(errno));
  }
  if (r == 0) return 0;
  const ssize_t n = ::read(fd_, out, cap);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  // EOF, EIO or a hang-up: the other end is gone.
  throw PortError(path_ + ": the port closed (board unplugged or reset, or its emulator stopped)");
}

void SerialPort::write_all(const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EAGAIN || errno == EINTR) {
        pollfd q{fd_, POLLOUT, 0};
        if (::poll(&q, 1, 1000) == 0) throw PortError(path_ + ": write timed out (is the board running?)");
        continue;
      }
      throw PortError(path_ + ": write failed: " + std::strerror(errno));
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace wmm::station
