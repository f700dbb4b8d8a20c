#include "wmm/sim/input_record.hpp"

#include <array>
#include <stdexcept>

#include "wmm/core/record.hpp"
#include "wmm/sim/core_config.hpp"

namespace wmm::sim {
namespace {

namespace rec = core::record;

void put(std::ofstream& o, std::int32_t w) {
  unsigned char b[4];
  rec::put_word(b, w);
  o.write(reinterpret_cast<const char*>(b), 4);
}

template <std::size_t N>
std::array<std::int32_t, N> get(std::ifstream& in, const std::string& path, const char* what) {
  std::array<unsigned char, 4 * N> b{};
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!in) throw std::runtime_error(path + ": truncated " + what);
  std::array<std::int32_t, N> w{};
  for (std::size_t i = 0; i < N; ++i) w[i] = rec::word_at(b.data() + 4 * i);
  return w;
}

}  // namespace

InputRecorder::InputRecorder(const std::string& path, const Scenario& sc) : path_(path) {
  const rec::ConfigWords config = rec::encode(core_config(sc));
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path + ": cannot open for writing");
  put(out_, static_cast<std::int32_t>(rec::kMagic));
  put(out_, static_cast<std::int32_t>(rec::kVersion));
  put(out_, static_cast<std::int32_t>(rec::kConfigWords));
  put(out_, 0);  // tick count, patched by close()
  for (std::int32_t w : config) put(out_, w);
}

void InputRecorder::write(const TickInput& in) {
  for (std::int32_t w : rec::encode(quantize_inputs(in))) put(out_, w);
  ++count_;
}

void InputRecorder::close() {
  out_.seekp(3 * 4);
  put(out_, static_cast<std::int32_t>(count_));
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

InputRecord read_input_record(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const auto head = get<rec::kHeaderWords>(in, path, "header");
  if (static_cast<std::uint32_t>(head[0]) != rec::kMagic) throw std::runtime_error(path + ": not a replay file");
  if (static_cast<std::uint32_t>(head[1]) != rec::kVersion) throw std::runtime_error(path + ": unknown version");
  if (static_cast<std::size_t>(head[2]) != rec::kConfigWords) throw std::runtime_error(path + ": unexpected config size");
  if (head[3] < 0) throw std::runtime_error(path + ": negative tick count");
  InputRecord r;
  if (!rec::decode(get<rec::kConfigWords>(in, path, "config"), r.config)) {
    throw std::runtime_error(path + ": invalid config words");
  }
  r.inputs.reserve(static_cast<std::size_t>(head[3]));
  for (std::int32_t k = 0; k < head[3]; ++k) r.inputs.push_back(rec::decode(get<rec::kInputWords>(in, path, "inputs")));
  return r;
}

}  // namespace wmm::sim
