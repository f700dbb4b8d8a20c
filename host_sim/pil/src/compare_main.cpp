// wmm-pil-compare: runs one scenario with the SIL fixed backend and with the firmware under
// QEMU (PIL), and requires identical RawOutputs on every tick. Exit 0 only if all match.
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include <CLI/CLI.hpp>

#include "wmm/pil/backend.hpp"
#include "wmm/sim/cli.hpp"
#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/backends.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/progress.hpp"
#include "wmm/sim/runner.hpp"

namespace {

using wmm::sim::RawOutputs;

std::vector<RawOutputs> collect(const wmm::sim::Scenario& sc, wmm::sim::ControllerBackend& b, const char* what) {
  std::vector<RawOutputs> raw;
  wmm::sim::RunOptions opt;
  opt.on_progress = wmm::sim::progress_on_stderr(std::string("wmm-pil-compare: ") + what);
  opt.on_tick = [&](const wmm::sim::TickInput& in, const wmm::sim::TickOutput& out) {
    if (!out.raw) throw std::runtime_error(std::string(what) + " gave no raw words at tick " + std::to_string(in.tick));
    raw.push_back(*out.raw);
  };
  (void)wmm::sim::run(sc, b, opt);
  return raw;
}

void write_raw(const std::string& path, const std::vector<RawOutputs>& v) {
  wmm::sim::stream_file_atomically(path, [&v](std::ostream& f) {
    f << "tick,theta1_dot,theta2_dot,theta3_dot,v_P,omega_P,omega_rw,omega_lw,e4,e5,e6,L1,L2,L3,a1,a2,flags,saturations\n";
    for (std::size_t k = 0; k < v.size(); ++k) {
      const RawOutputs& r = v[k];
      f << k << ',' << r.theta_dot[0] << ',' << r.theta_dot[1] << ',' << r.theta_dot[2] << ',' << r.v_P << ','
        << r.omega_P << ',' << r.omega_rw << ',' << r.omega_lw << ',' << r.e4 << ',' << r.e5 << ',' << r.e6 << ','
        << r.links[0] << ',' << r.links[1] << ',' << r.links[2] << ',' << r.a1 << ',' << r.a2 << ',' << r.flags << ','
        << r.saturations << '\n';
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("SIL (fixed) versus PIL (firmware under QEMU), tick by tick");
  std::string scenario, law, out_dir;
  double duration = 0;
  wmm::pil::Options opt;
  opt.firmware = wmm::pil::default_firmware();
  app.add_option("scenario", scenario, "scenario file")->required();
  app.add_option("--firmware", opt.firmware, "QEMU firmware image (default " + opt.firmware + ")");
  app.add_option("--qemu", opt.qemu, "QEMU executable");
  std::string transport = "semihost";
  app.add_option("--transport", transport, "PIL link: semihost (fast) or usart (USART1 as on the board)")
      ->check(CLI::IsMember({"semihost", "usart"}));
  app.add_option("--wheel-law", law, "override the scenario's wheel law")->check(CLI::IsMember({"paper", "pe", "frozen"}));
  app.add_option("--duration", duration, "override the scenario's duration (s)")->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "write sil.raw.csv and pil.raw.csv into this folder");
  bool perturb = false;
  app.add_flag("--perturb-pil", perturb, "give the firmware L1_hat(0) one LSB off (the comparison must then fail)");
  std::string inject;
  app.add_option("--inject", inject,
                 "corrupt the host's sensor frame at one tick: drop@TICK, duplicate@TICK or corrupt@TICK "
                 "(the firmware must detect and report it)");
  if (const int rc = wmm::sim::parse_command_line(app, argc, argv); rc >= 0) return rc;
  opt.transport = transport == "usart" ? wmm::pil::Transport::usart : wmm::pil::Transport::semihost;
  try {
    if (!inject.empty()) opt.inject = wmm::pil::parse_injected_fault(inject);
    wmm::sim::Scenario sc = wmm::sim::load_scenario(scenario);
    if (law == "paper") sc.wheel_law = wmm::sim::WheelLaw::paper;
    if (law == "pe") sc.wheel_law = wmm::sim::WheelLaw::pe;
    if (law == "frozen") sc.wheel_law = wmm::sim::WheelLaw::frozen;
    if (duration > 0) sc.duration = duration;

    auto sil = wmm::sim::make_backend("fixed", sc);
    const std::vector<RawOutputs> a = collect(sc, *sil, "SIL");
    std::vector<RawOutputs> b;
    std::string report;
    {
      wmm::core::Config cfg = wmm::sim::core_config(sc);
      if (perturb) cfg.initial.links[0] = wmm::core::Length::from_raw(cfg.initial.links[0].raw() + 1);
      wmm::pil::PilBackend pil(cfg, opt);
      b = collect(sc, pil, "PIL");
      report = pil.report();
    }
    std::printf("%s\n", report.c_str());
    if (!out_dir.empty()) {
      write_raw(out_dir + "/sil.raw.csv", a);
      write_raw(out_dir + "/pil.raw.csv", b);
    }
    if (a.size() != b.size() || a.empty()) {
      std::fprintf(stderr, "tick counts differ or are zero: SIL %zu, PIL %zu\n", a.size(), b.size());
      return 1;
    }
    std::size_t bad = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k] == b[k]) continue;
      if (++bad <= 5) {
        std::fprintf(stderr, "tick %zu differs: theta_dot %d/%d %d/%d %d/%d, omega_rw %d/%d, flags %u/%u\n", k,
                     a[k].theta_dot[0], b[k].theta_dot[0], a[k].theta_dot[1], b[k].theta_dot[1], a[k].theta_dot[2],
                     b[k].theta_dot[2], a[k].omega_rw, b[k].omega_rw, a[k].flags, b[k].flags);
      }
    }
    std::printf("%s, wheel law %s, %zu ticks: %s (%zu differing)\n", sc.name.c_str(), wmm::sim::to_string(sc.wheel_law),
                a.size(), bad == 0 ? "SIL and PIL identical" : "SIL and PIL DIFFER", bad);
    return bad == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmm-pil-compare: %s\n", e.what());
    return 2;
  }
}
