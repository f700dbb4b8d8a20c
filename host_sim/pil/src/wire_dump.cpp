// wmm-wire-dump: decodes a byte stream in the wire format (a telemetry capture, a PIL log) and
// prints its frames and a summary line with counts per type, supervisor states and errors.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "wmm/wire/frame.hpp"

namespace w = wmm::wire;

int main(int argc, char** argv) {
  bool verbose = false;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-v" || a == "--verbose") verbose = true;
    else if (a == "-h" || a == "--help") {
      std::printf("usage: wmm-wire-dump [-v] FILE\n");
      return 0;
    } else path = a;
  }
  if (path.empty()) {
    std::fprintf(stderr, "wmm-wire-dump: no input file (usage: wmm-wire-dump [-v] FILE)\n");
    return 2;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "wmm-wire-dump: cannot open '%s'\n", path.c_str());
    return 2;
  }
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  w::FrameDecoder dec{w::kOldestLogVersion};  // captures and logs of older versions too
  w::SequenceCheck seq;
  std::map<std::string, unsigned> types;
  unsigned states[6] = {}, torch_on = 0, configured = 0;
  static const char* state_names[] = {"boot", "idle", "armed", "tracking", "safe_stop", "fault"};
  for (unsigned char b : bytes) {
    if (!dec.push(b)) continue;
    const w::FrameView& fr = dec.frame();
    seq.accept(fr.seq);
    w::Hello h;
    w::ActuatorFrame a;
    w::Status s;
    w::ErrorReport e;
    if (w::decode_payload(fr, h)) {
      ++types["hello"];
      configured += h.configured;
      if (verbose) std::printf("%5u hello '%.24s' configured %u\n", fr.seq, h.build_id.data(), h.configured);
    } else if (w::decode_payload(fr, a)) {
      ++types["actuator"];
      if (a.state < 6) ++states[a.state];
      if ((a.fw_flags & w::kFwTorchOn) != 0u) ++torch_on;
      if (verbose) {
        std::printf("%5u actuator tick %u state %s fw_flags 0x%x core_flags 0x%x theta_dot %d %d %d wheels %d %d\n",
                    fr.seq, a.tick, a.state < 6 ? state_names[a.state] : "?", a.fw_flags, a.core_flags,
                    a.theta_dot[0], a.theta_dot[1], a.theta_dot[2], a.omega_rw, a.omega_lw);
      }
    } else if (w::decode_payload(fr, s)) {
      ++types["status"];
      if (verbose) {
        std::printf("%5u status ticks %u stack %u worst_tick %u overruns %u link_errors %u seam_errors %u"
                    " uart_overruns %u\n", fr.seq, s.ticks, s.stack_used, s.worst_tick, s.overruns, s.link_errors,
                    s.seam_errors, s.uart_overruns);
      }
    } else if (w::decode_payload(fr, e)) {
      ++types["error"];
      if (verbose) std::printf("%5u error code %u detail %u\n", fr.seq, unsigned(e.code), e.detail);
    } else if (fr.type == w::MsgType::log_header || fr.type == w::MsgType::log_record) {
      ++types[fr.type == w::MsgType::log_header ? "log_header" : "log_record"];  // wmm-replay decodes these
      if (verbose) std::printf("%5u %s\n", fr.seq, fr.type == w::MsgType::log_header ? "log header" : "log record");
    } else {
      ++types["other"];
    }
  }
  std::printf("summary: hello %u configured %u actuator %u status %u error %u", types["hello"], configured,
              types["actuator"], types["status"], types["error"]);
  for (int i = 0; i < 6; ++i) std::printf(" %s %u", state_names[i], states[i]);
  std::printf(" torch_on %u decoder_errors %u lost %u duplicates %u log_header %u log_record %u\n", torch_on,
              dec.errors().total(), seq.lost(), seq.duplicates(), types["log_header"], types["log_record"]);
  return 0;
}
