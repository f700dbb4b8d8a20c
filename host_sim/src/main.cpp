// wmm-sim: runs a scenario with a controller backend against the plant (ideal, or with the
// wmm-scenario/2 models) and writes trace.csv and summary.json into the output folder (whole
// files or nothing); `sweep`, `sweep-merge` and `sweep-info` live in sweep_cli.cpp.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/backends.hpp"
#include "wmm/sim/cli.hpp"
#include "wmm/sim/input_record.hpp"
#include "wmm_build_rev.h"
#include "wmm/replay/log_io.hpp"
#include "wmm/sim/core_config.hpp"
#include "wmm/sim/progress.hpp"
#include "wmm/sim/runner.hpp"
#include "wmm/sim/scenario.hpp"
#include "wmm/sim/sweep_cli.hpp"

namespace fs = std::filesystem;
using namespace wmm::sim;

namespace {

struct RunArgs {
  std::string scenario, out_dir, controller = default_backend(), record_inputs, wheel_law, log, faults;
  int substeps = 10;
  bool quiet = false;
};

int run_command(const RunArgs& a) {
  Scenario sc = load_scenario(a.scenario);
  if (a.wheel_law == "paper") sc.wheel_law = WheelLaw::paper;
  if (a.wheel_law == "pe") sc.wheel_law = WheelLaw::pe;
  if (a.wheel_law == "frozen") sc.wheel_law = WheelLaw::frozen;
  if (!a.faults.empty()) {
    for (Fault& f : load_faults(a.faults, sc)) sc.faults.push_back(f);
  }
  auto backend = make_backend(a.controller, sc);
  if (a.substeps < 1) throw std::invalid_argument("--substeps must be >= 1");
  if (const std::string why = backend->log_refusal(); !a.log.empty() && !why.empty()) {
    throw std::invalid_argument("--log: " + why);
  }

  fs::create_directories(a.out_dir);
  // Every output under NAME.part until the run has succeeded (wmm/sim/atomic_file.hpp).
  PendingFile trace(fs::path(a.out_dir) / "trace.csv");
  PendingFile summary(fs::path(a.out_dir) / "summary.json");
  std::optional<PendingFile> record;
  std::optional<InputRecorder> recorder;
  if (!a.record_inputs.empty()) {
    record.emplace(a.record_inputs);
    recorder.emplace(record->temp_path().string(), sc);
  }

  std::optional<PendingFile> log_file;
  std::optional<wmm::replay::LogWriter> log_writer;
  if (!a.log.empty()) {
    log_file.emplace(a.log);
    wmm::wire::LogHeader h;
    h.config = core_config(sc);
    h.source = a.controller == "pil" ? wmm::wire::LogSource::pil_host : wmm::wire::LogSource::host_sim;
    // PIL: the firmware's identity; in-process backends: this program's.
    const std::string id = a.controller == "pil" ? backend->build_id() : std::string("wmm-sim ") + WMM_BUILD_REV;
    for (std::size_t i = 0; i < id.size() && i < h.build_id.size(); ++i) h.build_id[i] = id[i];
    log_writer.emplace(log_file->temp_path().string(), h);
  }

  TraceWriter writer(trace.temp_path().string());
  RunOptions opt;
  opt.substeps = a.substeps;
  opt.on_row = [&writer](const TraceRow& r) { writer.write(r); };
  if (recorder || log_writer) {
    opt.on_tick = [&](const TickInput& in, const TickOutput& out) {
      if (recorder) recorder->write(in);
      if (log_writer && out.answered) {  // a tick the firmware did not run has no record (a gap)
        if (!out.raw) throw std::logic_error("--log: backend " + a.controller + " gave no fixed-point words (log_refusal() should have said so)");
        const RawOutputs& r = *out.raw;
        wmm::core::Outputs o;
        for (std::size_t i = 0; i < 3; ++i) {
          o.theta_dot[i] = wmm::core::Rate::from_raw(r.theta_dot[i]);
          o.used.links[i] = wmm::core::Length::from_raw(r.links[i]);
        }
        o.v_P = wmm::core::Speed::from_raw(r.v_P);
        o.omega_P = wmm::core::Rate::from_raw(r.omega_P);
        o.omega_rw = wmm::core::WheelRate::from_raw(r.omega_rw);
        o.omega_lw = wmm::core::WheelRate::from_raw(r.omega_lw);
        o.e4 = wmm::core::Length::from_raw(r.e4);
        o.e5 = wmm::core::Length::from_raw(r.e5);
        o.e6 = wmm::core::Angle::from_raw(r.e6);
        o.used.a1 = wmm::core::InvLength::from_raw(r.a1);
        o.used.a2 = wmm::core::Ratio::from_raw(r.a2);
        o.flags = r.flags;
        o.saturations = r.saturations;
        // The firmware's own record where the backend has it (sitl); else built here: the ideal
        // plant has no encoders, counts 0, declared current (as the PIL sensor frames).
        if (const auto own = backend->log_record()) {
          log_writer->write(*own);
        } else {
          log_writer->write(wmm::wire::make_log_record(in.tick, quantize_inputs(in), {0, 0}, wmm::wire::kValidAll, o,
                                                       true, out.fw_state, out.fw_flags));
        }
      }
    };
  }
  if (!a.quiet) opt.on_progress = progress_on_stderr("wmm-sim: " + sc.name);
  const Summary s = run(sc, *backend, opt);
  writer.close();
  if (recorder) recorder->close();
  if (log_writer) log_writer->close();
  summary.write(summary_json(s));

  trace.commit();
  summary.commit();
  if (record) record->commit();
  if (log_file) log_file->commit();
  std::cout << summary_table(s);
  if (!a.quiet) {
    if (const std::string r = backend->run_report(); !r.empty()) std::cerr << r << "\n";
    std::cerr << "wmm-sim: wrote " << trace.path().string() << " and " << summary.path().string();
    if (record) std::cerr << ", inputs " << record->path().string();
    if (log_file) std::cerr << ", log " << log_file->path().string() << " (replay: wmm-replay " << log_file->path().string() << ")";
    std::cerr << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmm-sim: welding mobile manipulator simulator (ideal plant of docs/control-law.md §5; sensor and actuator models with wmm-scenario/2)"};
  app.require_subcommand(1);

  RunArgs a;
  std::string controllers;
  for (const auto& b : backends()) controllers += "\n  " + b.name + ": " + b.description;
  auto* run_cmd = app.add_subcommand("run", "run a wmm-scenario/1 or /2 file; writes DIR/trace.csv and DIR/summary.json");
  run_cmd->add_option("scenario", a.scenario, "scenario file (JSON, schema wmm-scenario/1 or /2)")->required();
  run_cmd->add_option("--out,-o", a.out_dir, "output folder (created if missing)")->required();
  run_cmd->add_option("--controller,-c", a.controller, "controller backend (default " + default_backend() + "):" + controllers);
  run_cmd->add_option("--faults", a.faults,
                      "also inject the faults of this wmm-faults/1 file (docs/faults.md); needs -c sitl for most kinds")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--substeps", a.substeps, "RK4 sub-steps per control tick (default 10)")->check(CLI::PositiveNumber);
  run_cmd->add_option("--wheel-law", a.wheel_law, "override the scenario's adaptation.wheel_law")
      ->check(CLI::IsMember({"paper", "pe", "frozen"}));
  run_cmd->add_option("--record-inputs", a.record_inputs,
                      "also write the quantised controller inputs of every tick to this binary file (the core replay format, wmm/core/record.hpp)");
  run_cmd->add_option("--log", a.log,
                      "also write a flight-recorder log (docs/telemetry.md) of every tick; replay it with wmm-replay");
  run_cmd->add_flag("--quiet,-q", a.quiet, "no progress or file messages on stderr (the summary table still goes to stdout)");
  apply_run_option_hooks(*run_cmd, a.controller);

  auto* check_cmd = app.add_subcommand("check", "validate scenario files and exit");
  std::vector<std::string> to_check;
  check_cmd->add_option("scenarios", to_check, "scenario files")->required();

  const auto sweep = add_sweep_commands(app);

  app.footer("Exit status: 0 done; 1 bad input (scenario, sweep or fault file; the message names the file and the "
             "JSON pointer) or a failed run; " + std::to_string(kUsageError) + " usage error (unknown option, missing or bad value).\n");
  if (const int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  try {
    if (const int rc = sweep(); rc >= 0) return rc;
    if (*check_cmd) {
      // Every file is checked and reported; the status says whether any failed.
      std::size_t bad = 0;
      for (const auto& f : to_check) {
        try {
          const Scenario sc = load_scenario(f);
          std::cout << f << ": ok (" << sc.name << ", " << sc.ticks() << " ticks)\n";
        } catch (const std::exception& e) {
          std::cerr << "wmm-sim: error: " << e.what() << "\n";
          ++bad;
        }
      }
      if (bad != 0) std::cerr << "wmm-sim: " << bad << " of " << to_check.size() << " files failed the check\n";
      return bad == 0 ? 0 : 1;
    }
    return run_command(a);
  } catch (const std::exception& e) {
    std::cerr << "wmm-sim: error: " << e.what() << "\n";
    return 1;
  }
}
