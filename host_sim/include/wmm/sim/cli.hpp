#pragma once
// Hooks into the wmm-sim command line, for backends compiled into the executable (see
// backends.hpp). A hook is called with the `run` sub-command and the --controller value
// before parsing; it may add options and set `controller` from a flag, e.g.
//
//   const bool hooked = (wmm::sim::register_run_options([](CLI::App& run, std::string& controller) {
//     run.add_flag_callback("--pil", [&controller] { controller = "pil"; }, "run the firmware under QEMU");
//   }), true);
//
// Values the hook captures stay alive until the run ends (they may live in static storage).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace wmm::sim {

// The exit status of every host program for a usage error (unknown option, missing value,
// bad value): EX_USAGE of sysexits.h, apart from each program's own result codes.
inline constexpr int kUsageError = 64;

// Parses the command line. Returns -1 when the program should go on; otherwise the status to exit
// with after CLI11 printed the help (0) or the usage error (kUsageError).
inline int parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kUsageError;
  }
  return -1;
}

using RunOptionsHook = std::function<void(CLI::App& run, std::string& controller)>;

void register_run_options(RunOptionsHook hook);

// Implemented in the wmm-sim program: runs every registered hook.
void apply_run_option_hooks(CLI::App& run, std::string& controller);

}  // namespace wmm::sim
