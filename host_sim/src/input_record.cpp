#include "wmm/sim/input_record.hpp"

#include <array>
#include <cstring>
#include <stdexcept>

#include "wmm/sim/core_config.hpp"

namespace wmm::sim {
namespace {

void put_u32(std::ofstream& o, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                     static_cast<char>((v >> 16) & 0xff), static_cast<char>((v >> 24) & 0xff)};
  o.write(b, 4);
}

std::uint32_t get_u32(const unsigned char* b) {
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

}  // namespace

InputRecorder::InputRecorder(const std::string& path, const Scenario&) : path_(path) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  out_.write(kInputRecordMagic, 8);
  put_u32(out_, 0);  // count, patched by close()
  put_u32(out_, kInputRecordSize);
}

void InputRecorder::write(const TickInput& in) {
  const core::Inputs q = quantize_inputs(in);
  for (const auto& a : q.theta) put_u32(out_, static_cast<std::uint32_t>(a.raw()));
  for (std::int32_t w : {q.e1.raw(), q.e2.raw(), q.e3.raw(), q.v_R.raw(), q.omega_R.raw()}) {
    put_u32(out_, static_cast<std::uint32_t>(w));
  }
  ++count_;
}

void InputRecorder::close() {
  out_.seekp(8);
  put_u32(out_, count_);
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

std::vector<core::Inputs> read_input_record(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::array<unsigned char, 16> head{};
  in.read(reinterpret_cast<char*>(head.data()), 16);
  if (!in || std::memcmp(head.data(), kInputRecordMagic, 8) != 0) throw std::runtime_error(path + ": not an input record");
  const std::uint32_t count = get_u32(head.data() + 8), size = get_u32(head.data() + 12);
  if (size != kInputRecordSize) throw std::runtime_error(path + ": unexpected record size " + std::to_string(size));
  std::vector<core::Inputs> out(count);
  for (auto& q : out) {
    std::array<unsigned char, kInputRecordSize> r{};
    in.read(reinterpret_cast<char*>(r.data()), r.size());
    if (!in) throw std::runtime_error(path + ": truncated");
    const auto w = [&r](std::size_t i) { return static_cast<std::int32_t>(get_u32(r.data() + 4 * i)); };
    for (std::size_t i = 0; i < 3; ++i) q.theta[i] = core::Angle::from_raw(w(i));
    q.e1 = core::SeamError::from_raw(w(3));
    q.e2 = core::SeamError::from_raw(w(4));
    q.e3 = core::Angle::from_raw(w(5));
    q.v_R = core::Speed::from_raw(w(6));
    q.omega_R = core::Rate::from_raw(w(7));
  }
  return out;
}

}  // namespace wmm::sim
