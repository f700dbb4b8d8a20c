// libFuzzer target: the flight-recorder log reader (wmm::replay::parse_log) on arbitrary bytes:
// never a crash; every issue's offset lies inside the input; records' offsets are increasing.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "wmm/replay/log_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const wmm::replay::LogContents c = wmm::replay::parse_log(data, size);
  for (const auto& i : c.issues) {
    if (i.offset > size || i.message.empty()) std::abort();
  }
  for (std::size_t k = 1; k < c.record_offsets.size(); ++k) {
    if (c.record_offsets[k] <= c.record_offsets[k - 1]) std::abort();
  }
  if (c.records.size() != c.record_offsets.size()) std::abort();
  return 0;
}
