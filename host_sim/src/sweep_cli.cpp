// `wmm-sim sweep`, `sweep-merge` (sweep_merge.cpp) and `sweep-info` (docs/sweeps.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/sweep.hpp"
#include "wmm/sim/sweep_cli.hpp"
#include "wmm/sim/sweep_merge.hpp"

namespace fs = std::filesystem;

namespace wmm::sim {
namespace {

struct State {
  std::string sweep_file, out_dir, shard = "0/1", merge_out, info_file;
  std::vector<std::string> merge_in;
  unsigned jobs = 0;
  bool quiet = false;
  CLI::App* sweep = nullptr;
  CLI::App* merge = nullptr;
  CLI::App* info = nullptr;
};

void parse_shard(const std::string& s, std::uint64_t& i, std::uint64_t& n) {
  const auto slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    i = std::stoull(s.substr(0, slash), &a);
    n = std::stoull(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1 || n < 1 || i >= n) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard must be i/n with 0 <= i < n (is \"" + s + "\")");
  }
}

int sweep_command(const State& a) {
  const SweepSpec spec = load_sweep(a.sweep_file);
  SweepOptions opt;
  parse_shard(a.shard, opt.shard, opt.shards);
  opt.jobs = a.jobs;
  const unsigned jobs = a.jobs ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(STDERR_FILENO) != 0;
  int last_tenth = -1;
  if (!a.quiet) {
    opt.on_progress = [&](std::uint64_t done, std::uint64_t total) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const int tenth = total ? static_cast<int>(10 * done / total) : 10;
      if (!tty && tenth == last_tenth) return;
      last_tenth = tenth;
      std::fprintf(stderr, tty ? "\rwmm-sim sweep: %llu/%llu runs, %.1f runs/s   " : "wmm-sim sweep: %llu/%llu runs, %.1f runs/s\n",
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), s > 0 ? static_cast<double>(done) / s : 0.0);
      if (tty && done == total) std::fputc('\n', stderr);
    };
  }
  const std::vector<SweepRow> rows = run_sweep(spec, opt);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string csv = sweep_csv_header(spec);
  std::uint64_t converged = 0, failed = 0;
  for (const SweepRow& r : rows) {
    csv += sweep_csv_row(r);
    converged += r.converged;
    failed += !r.error.empty();
  }
  nlohmann::ordered_json meta;
  meta["schema"] = "wmm-sweep-result/1";
  meta["sweep"] = a.sweep_file;
  meta["scenario"] = spec.base.name;
  meta["runs_total"] = spec.runs();
  meta["shard"] = {opt.shard, opt.shards};
  // How each variable is drawn, so that plots tell a grid from a sample (tools/sweep-plot).
  for (const SweepVariable& v : spec.variables) meta["variables"][v.name] = to_string(v.kind);
  meta["runs"] = rows.size();
  meta["converged"] = converged;
  meta["failed"] = failed;
  meta["converged_below_m"] = spec.converged_below;
  meta["steady_window_s"] = spec.steady_window;
  meta["jobs"] = jobs;
  meta["seconds"] = secs;
  meta["runs_per_second"] = secs > 0 ? static_cast<double>(rows.size()) / secs : 0.0;
  fs::create_directories(a.out_dir);
  write_file_atomically(fs::path(a.out_dir) / "runs.csv", csv);
  write_file_atomically(fs::path(a.out_dir) / "sweep.json", meta.dump(2) + "\n");
  const std::string part = opt.shards == 1 ? std::string()
                                            : "shard " + std::to_string(opt.shard) + "/" + std::to_string(opt.shards) + ": ";
  std::printf("sweep %s: %s%zu of %llu runs on %u threads in %.1f s, %.1f runs/s; converged %llu (%.1f %%), failed %llu\n",
              spec.base.name.c_str(), part.c_str(), rows.size(), static_cast<unsigned long long>(spec.runs()), jobs, secs,
              secs > 0 ? static_cast<double>(rows.size()) / secs : 0.0, static_cast<unsigned long long>(converged),
              rows.empty() ? 0.0 : 100.0 * static_cast<double>(converged) / static_cast<double>(rows.size()), static_cast<unsigned long long>(failed));
  return 0;
}

int merge_command(const State& a) {
  const MergeResult r = merge_sweep_shards(a.merge_in, a.merge_out);
  std::printf("merged %llu shards: %llu runs, converged %llu\n", static_cast<unsigned long long>(r.shards),
              static_cast<unsigned long long>(r.runs), static_cast<unsigned long long>(r.converged));
  return 0;
}

// What a job runner needs before it splits a sweep: the file is valid, how many runs, which scenario.
int info_command(const State& a) {
  const SweepSpec spec = load_sweep(a.info_file);
  nlohmann::ordered_json info;
  info["schema"] = "wmm-sweep-info/1";
  info["sweep"] = a.info_file;
  info["scenario"] = spec.base.file;
  info["runs"] = spec.runs();
  std::printf("%s\n", info.dump(2).c_str());
  return 0;
}

}  // namespace

std::function<int()> add_sweep_commands(CLI::App& app) {
  auto st = std::make_shared<State>();
  st->sweep = app.add_subcommand("sweep", "run a scenario many times (wmm-sweep/1 file); writes DIR/runs.csv and DIR/sweep.json");
  st->sweep->add_option("sweep", st->sweep_file, "sweep file (JSON, schema wmm-sweep/1)")->required();
  st->sweep->add_option("--out,-o", st->out_dir, "output folder (created if missing)")->required();
  st->sweep->add_option("--jobs,-j", st->jobs, "threads (default: all cores)");
  st->sweep->add_option("--shard", st->shard, "run only shard i of n (runs with index % n == i), e.g. 0/4");
  st->sweep->add_flag("--quiet,-q", st->quiet, "no progress on stderr");
  st->merge = app.add_subcommand("sweep-merge", "join the output folders of a sweep's shards into one");
  st->merge->add_option("shards", st->merge_in, "shard output folders")->required();
  st->merge->add_option("--out,-o", st->merge_out, "merged output folder")->required();
  st->info = app.add_subcommand("sweep-info", "check a sweep file; print its run count and scenario file (JSON)");
  st->info->add_option("sweep", st->info_file, "sweep file (JSON, schema wmm-sweep/1)")->required();
  return [st]() -> int {
    if (*st->sweep) return sweep_command(*st);
    if (*st->merge) return merge_command(*st);
    if (*st->info) return info_command(*st);
    return -1;
  };
}

}  // namespace wmm::sim
