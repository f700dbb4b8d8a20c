// wmm-replay: flight-recorder logs (docs/telemetry.md). Re-runs the fixed-point core on a log's
// inputs from its configuration and checks every output word; what-if runs with other gains,
// γ's, wheel law or initial estimates; decoding to CSV; a summary of the log; two logs compared.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "wmm/core/paper_config.hpp"
#include "wmm/replay/diff.hpp"
#include "wmm/replay/log_io.hpp"
#include "wmm/replay/replay.hpp"
#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/cli.hpp"
#include "wmm/sim/quantize.hpp"

#ifndef WMM_REPLAY_PLOT_SCRIPT
#define WMM_REPLAY_PLOT_SCRIPT "tools/replay-plot"
#endif
#ifndef WMM_REPLAY_DIFF_PLOT_SCRIPT
#define WMM_REPLAY_DIFF_PLOT_SCRIPT "tools/replay-diff-plot"
#endif

using namespace wmm;
using namespace wmm::replay;
namespace sim = wmm::sim;

namespace {

// Reads the log; prints its problems; returns 3 (and prints why) when nothing can be used.
int load(const std::string& path, LogContents& c, bool quiet_issues = false) {
  c = read_log(path);
  if (!quiet_issues) {
    std::size_t shown = 0;
    for (const auto& i : c.issues) {
      if (shown++ < 10) std::cerr << "wmm-replay: " << path << ": " << i.message << "\n";
    }
    if (c.issues.size() > 10) std::cerr << "wmm-replay: " << path << ": ... " << c.issues.size() - 10 << " more problems\n";
  }
  if (c.refused) {
    std::cerr << "wmm-replay: error: " << path << ": " << c.refusal << "\n";
    return 3;
  }
  if (c.segments.empty()) {
    std::cerr << "wmm-replay: error: " << path << ": no log header in " << c.bytes << " bytes (not a flight-recorder log?)\n";
    return 3;
  }
  return 0;
}

void print_header_line(const std::string& path, const LogContents& c) {
  const auto& h = c.segments.front().header;
  std::cout << "log: " << path << ": " << c.records.size() << " records, " << c.segments.size() << " segment(s), build \""
            << build_of(h) << "\", " << source_name(h.source) << ", wheel law " << law_name(h.config.wheel_law) << ", T "
            << sim::to_double(h.config.period) << " s\n";
}

struct ReplayArgs {
  std::string log, trace, plot, ticks_report, wheel_law;
  std::vector<std::string> settings;
  bool continue_gaps = false;
  int max_lines = 5;
};

void write_trace(const std::string& path, const LogContents& c, const ReplayResult& base, const ReplayResult* whatif) {
  sim::stream_file_atomically(path, [&](std::ostream& o) {
    const char* second = whatif != nullptr ? "whatif" : "replay";
    o << "tick,t";
    for (const char* f : kFieldNames) o << ',' << f << "_log," << f << '_' << second << ',' << f << "_diff";
    o << ",match\n";
    o.precision(17);
    const ReplayResult& r = whatif != nullptr ? *whatif : base;
    for (std::size_t k = 0; k < r.ticks.size(); ++k) {
      const TickResult& t = r.ticks[k];
      const wire::LogRecord& rec = c.records[t.record];
      const FieldWords logged = fields_of(rec);
      o << rec.tick << ',' << rec.tick * period_of(c, t.record);
      for (std::size_t i = 0; i < kFields; ++i) {
        const double a = field_value(i, logged[i]), b = field_value(i, t.replayed[i]);
        o << ',' << a << ',' << b << ',' << (b - a);
      }
      const bool match = k < base.ticks.size() && base.ticks[k].mismatch_mask == 0u;
      o << ',' << (match ? 1 : 0) << '\n';
    }
  });
}

// Usage errors found before any work: an empty string when the options make sense together.
std::string check_usage(const ReplayArgs& a) {
  if (!a.plot.empty() && a.trace.empty()) return "--plot needs --trace (the plot is drawn from the trace)";
  core::Config probe = core::paper_config();
  for (const auto& s : a.settings) {
    try {
      apply_setting(probe, s);
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  return {};
}

int replay_command(const ReplayArgs& a) {
  LogContents c;
  if (const int rc = load(a.log, c); rc != 0) return rc;
  print_header_line(a.log, c);
  for (const auto& g : c.gaps) std::cout << "gap: " << describe(g) << "\n";

  ReplayOptions opt;
  opt.continue_across_gaps = a.continue_gaps;
  const ReplayResult base = run_replay(c, opt);
  int rc = 0;
  const std::size_t n = base.ticks.size();
  if (!base.config_error.empty()) std::cout << "replay: " << base.config_error << " (the log's controller ran flagged kFlagConfigInvalid)\n";
  if (a.continue_gaps && base.gaps_crossed > 0) {
    std::cout << "replay: continued across " << base.gaps_crossed << " gap(s), first " << base.gap_text
              << ": the core's state after a gap is not the logged one, mismatches there are expected\n";
  }
  if (!a.ticks_report.empty()) {
    sim::stream_file_atomically(a.ticks_report, [&](std::ostream& o) {
      o << "tick";
      for (const char* f : kFieldNames) o << ',' << f;
      o << '\n';
      for (const auto& t : base.ticks) {
        o << c.records[t.record].tick;
        for (std::size_t i = 0; i < kFields; ++i) o << ',' << (((t.mismatch_mask >> i) & 1u) != 0u ? "differs" : "match");
        o << '\n';
      }
    });
  }
  if (base.first_mismatch) {
    const TickResult& t = base.ticks[*base.first_mismatch];
    const wire::LogRecord& r = c.records[t.record];
    const FieldWords logged = fields_of(r);
    std::cout << "replay: MISMATCH: first diverging tick " << r.tick << " (record at byte offset " << c.record_offsets[t.record]
              << "), fields: " << field_list(t.mismatch_mask) << "\n";
    for (std::size_t i = 0; i < kFields; ++i) {
      if (((t.mismatch_mask >> i) & 1u) == 0u) continue;
      std::cout << "  " << kFieldNames[i] << ": log " << logged[i] << ", replay " << t.replayed[i] << "\n";
    }
    int lines = 0;
    for (std::size_t k = *base.first_mismatch + 1; k < n && lines < a.max_lines; ++k) {
      if (base.ticks[k].mismatch_mask == 0u) continue;
      std::cout << "  tick " << c.records[base.ticks[k].record].tick << ": " << field_list(base.ticks[k].mismatch_mask) << "\n";
      ++lines;
    }
    std::cout << "replay: " << base.mismatched_ticks << " of " << n << " ticks differ; per field:";
    for (std::size_t i = 0; i < kFields; ++i) {
      if (base.field_mismatches[i] != 0u) std::cout << ' ' << kFieldNames[i] << ' ' << base.field_mismatches[i];
    }
    std::cout << "\n";
    rc = 1;
  } else if (base.stopped_at_gap) {
    std::cout << "replay: " << n << " ticks before the gap match bit for bit (" << kFields << " fields each); stopped at the gap: "
              << base.gap_text << "; no match is claimed across a gap (--continue-across-gaps to go on)\n";
    rc = 2;
  } else if (n == 0) {
    std::cout << "replay: no tick where the core ran: nothing to compare\n";
    rc = 2;
  } else {
    std::cout << "replay: " << n << " ticks, " << kFields << " fields each: outputs match the log bit for bit\n";
  }

  const bool what_if = !a.settings.empty() || !a.wheel_law.empty();
  ReplayResult alt;
  if (what_if) {
    ReplayOptions w = opt;
    w.continue_across_gaps = true;
    std::string desc;
    for (const auto& s : a.settings) desc += (desc.empty() ? "" : " ") + s;
    if (!a.wheel_law.empty()) desc += (desc.empty() ? "" : " ") + std::string("wheel_law=") + a.wheel_law;
    // The settings were checked against the paper configuration before any work (check_usage);
    // against this log's configuration once more, so that a value out of range for it stops here.
    core::Config probe = c.segments.front().header.config;
    for (const auto& s : a.settings) apply_setting(probe, s);
    w.modify = [&a](core::Config& cfg) {
      for (const auto& s : a.settings) apply_setting(cfg, s);
      if (a.wheel_law == "paper") cfg.wheel_law = core::WheelLaw::paper;
      if (a.wheel_law == "pe") cfg.wheel_law = core::WheelLaw::pe;
      if (a.wheel_law == "frozen") cfg.wheel_law = core::WheelLaw::frozen;
    };
    alt = run_replay(c, w);
    if (!alt.config_error.empty()) std::cout << "what-if: " << alt.config_error << "\n";
    if (alt.first_mismatch) {
      const TickResult& t = alt.ticks[*alt.first_mismatch];
      std::cout << "what-if (" << desc << "): differs from the log from tick " << c.records[t.record].tick << " in "
                << alt.mismatched_ticks << " of " << alt.ticks.size() << " ticks; largest |difference|:";
      for (std::size_t i = 0; i < kFields - 2; ++i) {
        double m = 0;
        for (const auto& tt : alt.ticks) {
          const double d = std::fabs(field_value(i, tt.replayed[i]) - field_value(i, fields_of(c.records[tt.record])[i]));
          if (d > m) m = d;
        }
        if (m > 0) std::cout << ' ' << kFieldNames[i] << ' ' << m;
      }
      std::cout << "\n";
    } else {
      std::cout << "what-if (" << desc << "): identical to the log\n";
    }
  }
  if (!a.trace.empty()) {
    write_trace(a.trace, c, base, what_if ? &alt : nullptr);
    std::cout << "trace: " << a.trace << "\n";
  }
  if (!a.plot.empty()) {
    const std::string cmd = "/usr/bin/python3 '" + std::string(WMM_REPLAY_PLOT_SCRIPT) + "' '" + a.trace + "' --out '" + a.plot + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plot failed: " + cmd);
    std::cout << "plot: " << a.plot << "\n";
  }
  return rc;
}

int decode_command(const std::string& path, const std::string& csv) {
  LogContents c;
  if (const int rc = load(path, c); rc != 0) return rc;
  sim::stream_file_atomically(csv, [&](std::ostream& o) {
    o.precision(17);
    o << "t,e1,e2,e3,e4,e5,e6,L1_hat,L2_hat,L3_hat,r_hat,b_hat,theta1,theta2,theta3,theta1_dot_cmd,theta2_dot_cmd,"
         "theta3_dot_cmd,v_P_cmd,omega_P_cmd,omega_rw_cmd,omega_lw_cmd,tick,v_R,omega_R,wheel_count_r,wheel_count_l,valid,"
         "state,core_flags,saturations,fw_flags,core_stepped\n";
    auto q = [](std::int32_t raw, int f) { return std::ldexp(static_cast<double>(raw), -f); };
    for (std::size_t k = 0; k < c.records.size(); ++k) {
      const wire::LogRecord& r = c.records[k];
      const double a1 = q(r.a1, 24), a2 = q(r.a2, 24);
      o << r.tick * period_of(c, k) << ',' << q(r.e1, 33) << ',' << q(r.e2, 33) << ',' << q(r.e3, 28) << ',' << q(r.e4, 29)
        << ',' << q(r.e5, 29) << ',' << q(r.e6, 28) << ',' << q(r.links[0], 29) << ',' << q(r.links[1], 29) << ','
        << q(r.links[2], 29) << ',' << (a1 != 0 ? 1 / a1 : 0.0) << ',' << (a1 != 0 ? a2 / a1 : 0.0) << ',' << q(r.theta[0], 28)
        << ',' << q(r.theta[1], 28) << ',' << q(r.theta[2], 28) << ',' << q(r.theta_dot[0], 26) << ',' << q(r.theta_dot[1], 26)
        << ',' << q(r.theta_dot[2], 26) << ',' << q(r.v_P, 28) << ',' << q(r.omega_P, 26) << ',' << q(r.omega_rw, 24) << ','
        << q(r.omega_lw, 24) << ',' << r.tick << ',' << q(r.v_R, 28) << ',' << q(r.omega_R, 26) << ',' << r.wheel_counts[0]
        << ',' << r.wheel_counts[1] << ',' << int(r.valid) << ',' << int(r.state) << ',' << r.core_flags << ','
        << r.saturations << ',' << r.fw_flags << ',' << ((r.log_flags & wire::kLogCoreStepped) != 0 ? 1 : 0) << '\n';
    }
  });
  std::cout << "decode: " << c.records.size() << " records → " << csv << "\n";
  return c.frame_errors != 0 || !c.gaps.empty() ? 2 : 0;
}

int summary_command(const std::string& path) {
  LogContents c;
  if (const int rc = load(path, c, true); rc != 0) return rc;
  print_header_line(path, c);
  const double T = period_of(c, 0);
  std::cout << "bytes: " << c.bytes << "\n";
  std::cout << "ticks: " << c.records.size();
  if (!c.records.empty()) std::cout << " (tick " << c.records.front().tick << " to " << c.records.back().tick << ")";
  std::cout << "\nduration: " << (c.records.empty() ? 0.0 : (c.records.back().tick - c.records.front().tick) * T)
            << " s (first to last tick)\n";
  std::size_t stepped = 0;
  for (const auto& r : c.records) stepped += (r.log_flags & wire::kLogCoreStepped) != 0 ? 1 : 0;
  std::cout << "core ticks: " << stepped << "\n";
  std::cout << "segments: " << c.segments.size() << "\n";
  for (std::size_t s = 0; s < c.segments.size(); ++s) {
    const auto& h = c.segments[s].header;
    std::cout << "  segment " << s << ": " << c.segments[s].records << " records, build \"" << build_of(h) << "\", wheel law "
              << law_name(h.config.wheel_law) << ", k1 " << sim::to_double(h.config.k14[0]) << "\n";
  }
  std::uint32_t missing = 0;
  for (const auto& g : c.gaps) missing += g.frames;
  std::cout << "gaps: " << c.gaps.size() << " (" << missing << " frames missing)\n";
  for (const auto& g : c.gaps) std::cout << "  " << describe(g) << "\n";
  std::cout << "crc errors: " << c.crc_errors << "\nframe errors: " << c.frame_errors << "\n";
  std::map<std::string, int> kinds;
  for (const auto& i : c.issues) ++kinds[issue_name(i.kind)];
  for (const auto& [k, n] : kinds) std::cout << "  " << k << ": " << n << "\n";
  for (std::size_t i = 0; i < c.issues.size() && i < 10; ++i) std::cout << "  " << c.issues[i].message << "\n";
  std::cout << "other frames: " << c.other_frames << "\n";
  // Supervisor events: state changes and the first tick of each firmware/core event flag.
  std::cout << "supervisor events:\n";
  std::uint8_t last_state = 0xFF;
  std::uint32_t last_fw = 0, saturated = 0, invalid = 0;
  int events = 0;
  for (const auto& r : c.records) {
    if (r.state != last_state) {
      if (events++ < 50) {
        std::cout << "  tick " << r.tick << ": state " << (last_state == 0xFF ? "(start)" : wire::state_name(last_state)) << " -> "
                  << wire::state_name(r.state) << "\n";
      }
      last_state = r.state;
    }
    const std::uint32_t rising = r.fw_flags & ~last_fw & (wire::kFwOverrun | wire::kFwSensorInvalid | wire::kFwLinkError);
    if (rising != 0u && events++ < 50) {
      std::cout << "  tick " << r.tick << ":";
      if ((rising & wire::kFwOverrun) != 0u) std::cout << " overrun";
      if ((rising & wire::kFwSensorInvalid) != 0u) std::cout << " sensor invalid";
      if ((rising & wire::kFwLinkError) != 0u) std::cout << " link error";
      std::cout << "\n";
    }
    last_fw = r.fw_flags;
    saturated += (r.core_flags & core::kFlagSaturated) != 0u ? 1 : 0;
    invalid += (r.fw_flags & wire::kFwSensorInvalid) != 0u ? 1 : 0;
  }
  std::cout << "saturated ticks: " << saturated << "\nsensor-invalid ticks: " << invalid << "\n";
  return 0;
}

struct DiffArgs {
  std::string a, b, plot, json;
};

// '…' for /bin/sh, quotes inside closed and reopened.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string check_diff_usage(const DiffArgs& d) {
  if (!d.plot.empty()) {
    const std::string ext = std::filesystem::path(d.plot).extension().string();
    if (ext != ".png" && ext != ".svg") return "--plot " + d.plot + ": the file name must end in .png or .svg";
  }
  return {};
}

// Exit status: 0 compared (whether or not they differ), 3 a log missing or unreadable (as for
// the other subcommands), 1 a failed output.
int diff_command(const DiffArgs& d) {
  LogContents ca, cb;
  for (const auto* p : {&d.a, &d.b}) {
    std::error_code ec;
    if (!std::filesystem::exists(*p, ec)) {
      std::cerr << "wmm-replay: error: " << *p << ": no such file\n";
      return 3;
    }
  }
  try {
    if (load(d.a, ca) != 0) return 3;
    if (load(d.b, cb) != 0) return 3;
    std::cout << diff_text(d.a, ca, d.b, cb);
    if (!d.json.empty()) {
      sim::write_file_atomically(d.json, diff_json(d.a, ca, d.b, cb));
      std::cout << "json: " << d.json << "\n";
    }
    if (!d.plot.empty()) {
      // The two logs' seam errors as CSV in a private folder, plotted by tools/replay-diff-plot.
      std::string tmpl = (std::filesystem::temp_directory_path() / "wmm-replay-diff.XXXXXX").string();
      if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot make a temporary folder for the plot");
      const std::filesystem::path dir(tmpl);
      struct Cleanup {
        std::filesystem::path dir;
        ~Cleanup() {
          std::error_code ec;
          std::filesystem::remove_all(dir, ec);
        }
      } cleanup{dir};
      write_seam_errors_csv((dir / "a.csv").string(), ca);
      write_seam_errors_csv((dir / "b.csv").string(), cb);
      const std::string cmd = "/usr/bin/python3 " + shell_quote(WMM_REPLAY_DIFF_PLOT_SCRIPT) + " " +
                              shell_quote((dir / "a.csv").string()) + " " + shell_quote((dir / "b.csv").string()) +
                              " --labels " + shell_quote(d.a) + " " + shell_quote(d.b) + " --out " + shell_quote(d.plot);
      std::cout.flush();  // the comparison before the script's own line
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plot failed: " + cmd);
      std::cout << "plot: " << d.plot << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "wmm-replay: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // `wmm-replay LOG ...` is `wmm-replay replay LOG ...`.
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] != "replay" && args[0] != "decode" && args[0] != "summary" && args[0] != "diff" &&
      args[0] != "-h" &&
      args[0] != "--help") {
    args.insert(args.begin(), "replay");
  }
  CLI::App app{"wmm-replay: flight-recorder logs (docs/telemetry.md): replay bit for bit, what-if, decode, summary, diff.\n"
               "  wmm-replay LOG [options]          same as wmm-replay replay LOG"};
  app.require_subcommand(1);
  ReplayArgs ra;
  auto* rep = app.add_subcommand("replay", "re-run the core on the log's inputs from its configuration and compare every "
                                           "output word; exit 0 match, 1 mismatch, 2 gap or nothing compared, 3 unreadable log");
  rep->add_option("log", ra.log, "log file (wmm-sim --log, or a capture of the board's USART1)")->required();
  rep->add_flag("--continue-across-gaps", ra.continue_gaps, "go on replaying after a gap (no match is claimed across it otherwise)");
  rep->add_option("--set", ra.settings, std::string("what-if change, repeatable: ") + kSettingHelp);
  rep->add_option("--wheel-law", ra.wheel_law, "what-if wheel law")->check(CLI::IsMember({"paper", "pe", "frozen"}));
  rep->add_option("--trace", ra.trace, "CSV of log and replay (or what-if) side by side, with differences");
  rep->add_option("--plot", ra.plot, "PNG of the differences (needs --trace; /usr/bin/python3 + matplotlib)");
  rep->add_option("--ticks-report", ra.ticks_report, "CSV: per tick and field, match or differs");
  rep->add_option("--max-lines", ra.max_lines, "further diverging ticks to list (default 5)");
  std::string dlog, dcsv;
  auto* dec = app.add_subcommand("decode", "log → CSV with the trace columns of docs/control-law.md §7 that apply, then the log's own");
  dec->add_option("log", dlog, "log file")->required();
  dec->add_option("--csv", dcsv, "output CSV")->required();
  std::string slog;
  auto* sum = app.add_subcommand("summary", "ticks, duration, gaps (exact missing ranges), CRC and frame errors, supervisor events");
  sum->add_option("log", slog, "log file")->required();
  DiffArgs da;
  auto* dif = app.add_subcommand("diff", "compare two logs: the core Config keys that differ (robot-file names, docs/robot.md), "
                                         "then ticks, duration, settling, seam errors, final estimates, supervisor states "
                                         "of each side by side (A, B, B-A)");
  dif->add_option("log_a", da.a, "first log (A)")->required();
  dif->add_option("log_b", da.b, "second log (B)")->required();
  dif->add_option("--plot", da.plot, "PNG or SVG of both logs' e1, e2, e3 against t (/usr/bin/python3 + matplotlib)");
  dif->add_option("--json", da.json, "the same comparison as JSON (schema wmm-replay-diff/1)");
  dif->footer("Settling time and seam errors as wmm-sim's summary defines them (docs/telemetry.md). Exit status: 0 compared "
              "(whether or not the logs differ), 1 a log missing or unreadable or a failed output, " +
              std::to_string(sim::kUsageError) + " usage error.\n");
  std::vector<const char*> av{argv[0]};
  for (auto& s : args) av.push_back(s.c_str());
  app.footer("Exit status of replay: 0 every output matches, 1 mismatch, 2 stopped at a gap or nothing compared, "
             "3 unreadable log or a failed command; of diff: 0 compared (whether or not the logs differ), 1 a log missing or "
             "unreadable or a failed output; of every command: " + std::to_string(sim::kUsageError) +
             " usage error (unknown option, missing or bad value, options that do not go together), before any work.\n");
  if (const int rc = sim::parse_command_line(app, static_cast<int>(av.size()), av.data()); rc >= 0) return rc;
  if (*rep) {
    if (const std::string why = check_usage(ra); !why.empty()) {
      std::cerr << "wmm-replay: usage error: " << why << "\nRun with --help for more information.\n";
      return sim::kUsageError;
    }
  }
  if (*dif) {
    if (const std::string why = check_diff_usage(da); !why.empty()) {
      std::cerr << "wmm-replay: usage error: " << why << "\nRun with --help for more information.\n";
      return sim::kUsageError;
    }
    return diff_command(da);
  }
  try {
    if (*dec) return decode_command(dlog, dcsv);
    if (*sum) return summary_command(slog);
    return replay_command(ra);
  } catch (const std::exception& e) {
    std::cerr << "wmm-replay: error: " << e.what() << "\n";
    return 3;
  }
}
