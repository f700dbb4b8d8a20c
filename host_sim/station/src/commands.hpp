#pragma once
// wmm-station's commands (docs/station.md). Each returns the process exit status: 0 done,
// 1 failed (the message says why on stderr).
#include <string>

namespace wmm::station {

struct Options {
  std::string port;
  double timeout_s = 3.0;   // every wait for the board
  double seconds = 0;       // record/weld/monitor: 0 = until Ctrl-C (weld: until it leaves tracking)
  bool append = false;      // record/weld: add to an existing log (a new segment)
  bool board_checks = true;  // upload: false sends what only the board would refuse (tests its refusal)
};

int cmd_status(const Options& o);
int cmd_upload(const Options& o, const std::string& file);
int cmd_start(const Options& o);
int cmd_stop(const Options& o);
int cmd_clear(const Options& o);
int cmd_record(const Options& o, const std::string& log);
int cmd_weld(const Options& o, const std::string& file, const std::string& log);
int cmd_monitor(const Options& o);

}  // namespace wmm::station
