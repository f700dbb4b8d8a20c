// libFuzzer target: the wire format's FrameDecoder on arbitrary bytes. Every decoded frame must
// have a known type and exactly its payload size, and unpack without reading out of bounds.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "wmm/wire/frame.hpp"
#include "wmm/wire/log.hpp"

namespace w = wmm::wire;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  w::FrameDecoder dec;
  for (std::size_t i = 0; i < size; ++i) {
    if (!dec.push(data[i])) continue;
    const w::FrameView& f = dec.frame();
    if (w::payload_size(static_cast<std::uint8_t>(f.type)) != f.size) std::abort();
    switch (f.type) {
      case w::MsgType::hello: { w::Hello m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::config: { w::BoardConfig m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::sensor: { w::SensorFrame m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::actuator: { w::ActuatorFrame m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::error: { w::ErrorReport m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::status: { w::Status m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::command: { w::OperatorCommand m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::log_header: { w::LogHeader m; (void)w::decode_payload(f, m); break; }
      case w::MsgType::log_record: { w::LogRecord m; if (!w::decode_payload(f, m)) std::abort(); break; }
      default: std::abort();
    }
  }
  return 0;
}
