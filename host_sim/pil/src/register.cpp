// Compiled into wmm-sim: `run --pil [--firmware ELF] [--qemu PATH]` selects the firmware under
// QEMU as the controller.
#include <cstdio>
#include <memory>

#include "wmm/pil/backend.hpp"
#include "wmm/pil/sitl_backend.hpp"
#include "wmm/sim/backends.hpp"
#include "wmm/sim/cli.hpp"

namespace {

wmm::pil::Options& options() {
  static wmm::pil::Options o = [] {
    wmm::pil::Options x;
    x.firmware = wmm::pil::default_firmware();
    return x;
  }();
  return o;
}

// The PIL backend with its figures handed to wmm-sim, which prints them when the run is over.
class ReportingBackend final : public wmm::sim::ControllerBackend {
 public:
  explicit ReportingBackend(const wmm::sim::Scenario& sc) : pil_(sc, options()) {}
  [[nodiscard]] std::string name() const override { return "pil"; }
  wmm::sim::TickOutput step(const wmm::sim::TickInput& in) override { return pil_.step(in); }
  [[nodiscard]] std::string build_id() const override { return pil_.session().build_id(); }
  [[nodiscard]] bool has_supervisor() const override { return pil_.has_supervisor(); }
  [[nodiscard]] std::string log_refusal() const override { return pil_.log_refusal(); }
  [[nodiscard]] std::string run_report() const override { return pil_.report(); }
  std::vector<wmm::sim::FirmwareEvent> take_events() override { return pil_.take_events(); }

 private:
  wmm::pil::PilBackend pil_;
};

const bool registered = [] {
  wmm::sim::register_backend("sitl", "the firmware's lockstep node (supervisor, link checks) in-process, for fault runs",
                             [](const wmm::sim::Scenario& sc) { return std::make_unique<wmm::pil::SitlBackend>(sc); });
  wmm::sim::register_backend("pil", "the firmware image under QEMU (processor in the loop)",
                             [](const wmm::sim::Scenario& sc) { return std::make_unique<ReportingBackend>(sc); });
  wmm::sim::register_run_options([](CLI::App& run, std::string& controller) {
    run.add_flag_callback("--pil", [&controller] { controller = "pil"; }, "run the firmware under QEMU (same as -c pil)");
    run.add_option("--firmware", options().firmware, "firmware image for --pil (default " + options().firmware + ")");
    run.add_option("--qemu", options().qemu, "QEMU for --pil (default qemu-system-arm)");
    run.add_option_function<std::string>(
           "--pil-transport",
           [](const std::string& t) {
             options().transport = t == "usart" ? wmm::pil::Transport::usart : wmm::pil::Transport::semihost;
           },
           "PIL link: semihost (default, fast) or usart (USART1 as on the board)")
        ->check(CLI::IsMember({"semihost", "usart"}));
  });
  return true;
}();

}  // namespace

namespace wmm::pil {
void register_with_wmm_sim() { (void)registered; }
}  // namespace wmm::pil
