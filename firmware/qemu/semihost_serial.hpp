#pragma once
// The QEMU image's SerialLink over ARM semihosting (firmware/rt): bytes come from and go to host
// files, typically FIFOs the PIL host created. About 100× the USART model's throughput, because a
// whole frame moves per call. read() blocks inside QEMU until the host writes; fine for lockstep.
#include <array>
#include <cstddef>
#include <cstdint>

#include "semihosting.hpp"
#include "wmm/hal/roles.hpp"

namespace wmm::fw {

class SemihostSerial {
 public:
  // Opens the two host paths; ok() is false if either failed.
  SemihostSerial(const char* in_path, const char* out_path)
      : in_(rt::semihost_open(in_path, 1)), out_(rt::semihost_open(out_path, 5)) {}
  [[nodiscard]] bool ok() const { return in_ >= 0 && out_ >= 0; }

  void write(const std::uint8_t* p, std::size_t n) { rt::semihost_write_fd(out_, p, n); }

  bool read(std::uint8_t& b) {
    if (pos_ == len_) {
      const std::size_t not_read = rt::semihost_read(in_, buf_.data(), buf_.size());
      if (not_read >= buf_.size()) return false;  // end of file or error
      len_ = buf_.size() - not_read;
      pos_ = 0;
    }
    b = buf_[pos_++];
    return true;
  }

 private:
  int in_, out_;
  std::array<std::uint8_t, 128> buf_{};
  std::size_t pos_ = 0, len_ = 0;
};
static_assert(hal::SerialLink<SemihostSerial>);

}  // namespace wmm::fw
