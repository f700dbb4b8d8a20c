#include "board_link.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace wmm::station {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }
}  // namespace

bool interrupted() { return g_interrupted; }
void clear_interrupt() { g_interrupted = false; }

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking poll returns at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

LogFile::LogFile(const std::string& path, bool append) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (fd_ < 0) throw PortError(path + ": cannot open the log for writing: " + std::strerror(errno));
}

LogFile::~LogFile() {
  if (fd_ >= 0) ::close(fd_);
}

void LogFile::write(const std::vector<std::uint8_t>& b) {
  const ssize_t n = ::write(fd_, b.data(), b.size());
  if (n != static_cast<ssize_t>(b.size())) {
    // A short write leaves a partial frame: cut it off again so the file ends after a whole one.
    if (n > 0) (void)::ftruncate(fd_, ::lseek(fd_, 0, SEEK_END) - n);
    throw PortError(path_ + ": log write failed: " + std::strerror(errno));
  }
}

std::optional<Frame> BoardLink::next(Clock::time_point deadline) {
  for (;;) {
    while (at_ < have_) {
      const std::uint8_t b = buf_[at_++];
      pending_.push_back(b);
      const bool done = decoder_.push(b);
      if (b == 0u) {
        std::vector<std::uint8_t> bytes;
        bytes.swap(pending_);
        if (done) {
          Frame f{decoder_.frame(), std::move(bytes)};
          note(f);
          return f;
        }
      }
    }
    if (interrupted()) return std::nullopt;
    const auto now = Clock::now();
    if (now >= deadline) return std::nullopt;
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
    have_ = port_.read(buf_, sizeof buf_, static_cast<int>(std::min<long long>(ms + 1, 200)));
    at_ = 0;
  }
}

void BoardLink::note(const Frame& f) {
  // A reset board numbers its frames from 0 again: a new count from its Hello.
  if (f.view.type == wire::MsgType::hello && frames > 0) {
    lost_done_ += seq_check_.lost() - lost_before_;
    seq_check_ = wire::SequenceCheck{};
    counting_ = false;
  }
  // Frames before the first one seen are not lost, and a frame cut by joining the stream mid-frame
  // is not corrupted: count from the first valid frame.
  (void)seq_check_.accept(f.view.seq);
  if (!counting_) {
    counting_ = true;
    lost_before_ = seq_check_.lost();
  }
  if (frames++ == 0) {
    crc_before_ = decoder_.errors().crc;
    errors_before_ = decoder_.errors().total();
  }
  switch (f.view.type) {
    case wire::MsgType::hello: {
      wire::Hello h;
      if (wire::decode_payload(f.view, h)) {
        hello = h;
        ++hellos;
      }
      break;
    }
    case wire::MsgType::status: {
      wire::Status s;
      if (wire::decode_payload(f.view, s)) status = s;
      break;
    }
    case wire::MsgType::actuator: {
      wire::ActuatorFrame a;
      if (wire::decode_payload(f.view, a)) actuator = a;
      break;
    }
    case wire::MsgType::log_record: {
      wire::LogRecord r;
      if (wire::decode_payload(f.view, r)) record = r;
      break;
    }
    case wire::MsgType::error: {
      wire::ErrorReport e;
      if (wire::decode_payload(f.view, e) && e.code == wire::ErrorCode::fault) last_fault = e;
      break;
    }
    default: break;
  }
}

void BoardLink::send_resync() {
  // Start far from wherever the board's counter is (a previous station began at 0 as well).
  seq_ = static_cast<std::uint16_t>(Clock::now().time_since_epoch().count() ^ ::getpid());
  send(wire::OperatorCommand{wire::OperatorCode::none});
}

}  // namespace wmm::station
