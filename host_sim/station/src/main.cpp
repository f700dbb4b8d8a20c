// wmm-station: the operator station for the board over its USART1 link (docs/station.md):
// status, upload, start, stop, clear, record, weld, monitor.
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace wmm::station;
  CLI::App app{"wmm-station: configure, start, stop, watch and record the board over its serial link (docs/station.md).\n"
               "Exit status: 0 done, 1 failed (the message says why), 2 usage error."};
  Options o;
  app.add_option("--port", o.port, "serial device (921,600 baud 8N1) or pseudo-terminal (tools/qemu-board)")->required();
  app.add_option("--timeout", o.timeout_s, "seconds to wait for the board at each step (default 3)")
      ->check(CLI::PositiveNumber);
  app.require_subcommand(1);
  app.add_subcommand("status", "the board's Hello (if seen), state and latest Status");
  std::string upload_file, weld_file, log;
  auto* upload = app.add_subcommand("upload", "send a robot (wmm-robot/1) or scenario file's controller settings");
  upload->add_option("file", upload_file, "wmm-robot/1 or wmm-scenario file")->required();
  bool unchecked = false;
  upload->add_flag("--skip-board-checks", unchecked,
                   "send without the checks of what the board refuses (to see the board's own refusal)");
  app.add_subcommand("start", "start tracking (from armed)");
  app.add_subcommand("stop", "stop tracking (safe_stop: wheels braked, servos holding, torch off)");
  app.add_subcommand("clear", "leave safe_stop");
  auto* record = app.add_subcommand("record", "write the board's stream to a flight-recorder log, with a live status line");
  record->add_option("log", log, "log file")->required();
  record->add_option("--seconds", o.seconds, "stop after this long (default: Ctrl-C)")->check(CLI::PositiveNumber);
  record->add_flag("--append", o.append, "add to an existing log");
  auto* weld = app.add_subcommand("weld", "upload, start, record until --seconds, Ctrl-C or the board leaving tracking, stop");
  weld->add_option("file", weld_file, "wmm-robot/1 or wmm-scenario file")->required();
  weld->add_option("--log", log, "log file")->required();
  weld->add_option("--seconds", o.seconds, "weld this long (default: until Ctrl-C or the board stops)")
      ->check(CLI::PositiveNumber);
  weld->add_flag("--append", o.append, "add to an existing log (a new segment)");
  auto* monitor = app.add_subcommand("monitor", "the live status line, nothing recorded");
  monitor->add_option("--seconds", o.seconds, "stop after this long (default: Ctrl-C)")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  o.board_checks = !unchecked;
  const std::string cmd = app.get_subcommands().front()->get_name();
  if (cmd == "status") return cmd_status(o);
  if (cmd == "upload") return cmd_upload(o, upload_file);
  if (cmd == "start") return cmd_start(o);
  if (cmd == "stop") return cmd_stop(o);
  if (cmd == "clear") return cmd_clear(o);
  if (cmd == "record") return cmd_record(o, log);
  if (cmd == "weld") return cmd_weld(o, weld_file, log);
  return cmd_monitor(o);
}
