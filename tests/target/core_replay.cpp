// Replays a recorded run (docs/core.md, "Replay file") through the Controller and prints every
// tick's raw outputs. One source for the host (tests/core, reads with stdio) and the Cortex-M
// (tests/target/core.cmake, reads through semihosting): the bit-identity test compares the two.
// Host: core_replay FILE [paper|pe|frozen]; ARM: path and law compiled in (WMM_REPLAY_INPUTS,
// WMM_REPLAY_LAW). Without a law argument the file's own wheel law is used.
#include <array>
#include <cstddef>
#include <cstdint>

#include "text_out.hpp"
#include "wmm/core/controller.hpp"
#include "wmm/core/record.hpp"

#if defined(WMM_REPLAY_HOST)
#include <cstdio>
#include <cstring>
#else
#include "semihosting.hpp"
#endif

namespace {

using namespace wmm::core;

// --- the platform's file and console ------------------------------------------------------
#if defined(WMM_REPLAY_HOST)
std::FILE* g_file = nullptr;
bool open_input(const char* path) { return (g_file = std::fopen(path, "rb")) != nullptr; }
std::size_t read_input(unsigned char* buf, std::size_t len) { return std::fread(buf, 1, len, g_file); }
void write_out(const char* data, std::size_t len) { std::fwrite(data, 1, len, stdout); }
void write_err(const char* text) { std::fputs(text, stderr); }
#else
int g_fd = -1;
bool open_input(const char* path) { return (g_fd = wmm::rt::semihost_open(path, 1)) >= 0; }
std::size_t read_input(unsigned char* buf, std::size_t len) { return len - wmm::rt::semihost_read(g_fd, buf, len); }
void write_out(const char* data, std::size_t len) { wmm::rt::semihost_write(data, len); }
void write_err(const char* text) { wmm::rt::semihost_puts(text); }
#endif

wmm::rt::TextOut<write_out> g_out;  // decimal output, identical on both platforms

bool read_words(std::int32_t* words, std::size_t count) {
  unsigned char bytes[4 * 32];
  while (count > 0) {
    const std::size_t n = count < 32 ? count : 32;
    if (read_input(bytes, 4 * n) != 4 * n) return false;
    for (std::size_t i = 0; i < n; ++i) words[i] = record::word_at(bytes + 4 * i);
    words += n;
    count -= n;
  }
  return true;
}

// "paper" / "pe" / "frozen" -> law; anything else false.
bool parse_law(const char* s, WheelLaw& law) {
  auto same = [](const char* a, const char* b) {
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    return *a == *b;
  };
  if (same(s, "paper")) law = WheelLaw::paper;
  else if (same(s, "pe")) law = WheelLaw::pe;
  else if (same(s, "frozen")) law = WheelLaw::frozen;
  else return false;
  return true;
}

int replay(const char* path, const char* law_name) {
  if (!open_input(path)) {
    write_err("core_replay: cannot open the input file ");
    write_err(path);
    write_err("\n");
    return 2;
  }
  record::HeaderWords header{};
  std::uint32_t ticks = 0;
  if (!read_words(header.data(), header.size()) || !record::valid_header(header, ticks)) {
    write_err("core_replay: not a version-1 replay file (magic, version, config size, tick count)\n");
    return 3;
  }
  record::ConfigWords cw{};
  Config config;
  if (!read_words(cw.data(), cw.size()) || !record::decode(cw, config)) {
    write_err("core_replay: bad Config words in the header\n");
    return 3;
  }
  if (law_name != nullptr && !parse_law(law_name, config.wheel_law)) {
    write_err("core_replay: law must be paper, pe or frozen\n");
    return 2;
  }
  Controller controller(config);
  if (controller.config_error() != ConfigError::kOk) {
    write_err("core_replay: invalid Config field ");
    write_err(config_field_name(controller.config_error()));
    write_err("\n");
    return 3;
  }
  std::uint32_t saturations = 0;
  for (std::uint32_t k = 0; k < ticks; ++k) {
    record::InputWords iw{};
    if (!read_words(iw.data(), iw.size())) {
      g_out.flush();
      write_err("core_replay: file ends before its tick count\n");
      return 3;
    }
    const Outputs o = controller.step(record::decode(iw));
    saturations += o.saturations;
    const std::int32_t words[] = {o.theta_dot[0].raw(), o.theta_dot[1].raw(), o.theta_dot[2].raw(),
                                  o.v_P.raw(),          o.omega_P.raw(),      o.omega_rw.raw(),
                                  o.omega_lw.raw(),     o.e4.raw(),           o.e5.raw(),
                                  o.e6.raw(),           o.used.links[0].raw(), o.used.links[1].raw(),
                                  o.used.links[2].raw(), o.used.a1.raw(),     o.used.a2.raw()};
    g_out.number(k);
    for (const std::int32_t w : words) {
      g_out.put(' ');
      g_out.number(w);
    }
    g_out.put(' ');
    g_out.number(o.flags);
    g_out.put(' ');
    g_out.number(o.saturations);
    g_out.put('\n');
  }
  g_out.text("end ticks ");
  g_out.number(ticks);
  g_out.text(" saturations ");
  g_out.number(saturations);
  g_out.text(" pe_projections ");
  g_out.number(controller.pe_projections());
  g_out.put('\n');
  g_out.flush();
  return 0;
}

}  // namespace

#if defined(WMM_REPLAY_HOST)
int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || std::strcmp(argv[1], "--help") == 0) {
    std::fputs("usage: core_replay FILE [paper|pe|frozen]\n", stderr);
    return 2;
  }
  return replay(argv[1], argc == 3 ? argv[2] : nullptr);
}
#else
int main() { return replay(WMM_REPLAY_INPUTS, WMM_REPLAY_LAW); }
#endif
