// `wmm-sim sweep` and `wmm-sim sweep-merge` (docs/sweeps.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "wmm/sim/atomic_file.hpp"
#include "wmm/sim/sweep.hpp"
#include "wmm/sim/sweep_cli.hpp"

namespace fs = std::filesystem;

namespace wmm::sim {
namespace {

struct State {
  std::string sweep_file, out_dir, shard = "0/1", merge_out;
  std::vector<std::string> merge_in;
  unsigned jobs = 0;
  bool quiet = false;
  CLI::App* sweep = nullptr;
  CLI::App* merge = nullptr;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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
  std::printf("sweep %s: %zu runs (shard %llu/%llu of %llu) on %u threads in %.1f s, %.1f runs/s; converged %llu (%.1f %%), failed %llu\n",
              spec.base.name.c_str(), rows.size(), static_cast<unsigned long long>(opt.shard),
              static_cast<unsigned long long>(opt.shards), static_cast<unsigned long long>(spec.runs()), jobs, secs,
              secs > 0 ? static_cast<double>(rows.size()) / secs : 0.0, static_cast<unsigned long long>(converged),
              rows.empty() ? 0.0 : 100.0 * static_cast<double>(converged) / static_cast<double>(rows.size()), static_cast<unsigned long long>(failed));
  return 0;
}

// Joins shard folders into one: same sweep, same header, every run exactly once.
int merge_command(const State& a) {
  std::string header;
  std::map<std::uint64_t, std::string> rows;
  nlohmann::ordered_json first;
  std::set<std::uint64_t> shards_seen;
  double seconds = 0;
  for (const std::string& dir : a.merge_in) {
    const auto meta = nlohmann::ordered_json::parse(read_text(fs::path(dir) / "sweep.json"));
    if (first.is_null()) {
      first = meta;
    } else if (meta["sweep"] != first["sweep"] || meta["runs_total"] != first["runs_total"] ||
               meta["shard"][1] != first["shard"][1]) {
      throw std::runtime_error(dir + ": not a shard of the same sweep as " + a.merge_in.front());
    }
    if (!shards_seen.insert(meta["shard"][0].get<std::uint64_t>()).second) {
      throw std::runtime_error(dir + ": shard " + meta["shard"][0].dump() + " given twice");
    }
    seconds += meta["seconds"].get<double>();
    std::istringstream csv(read_text(fs::path(dir) / "runs.csv"));
    std::string line;
    std::getline(csv, line);
    if (header.empty()) header = line;
    if (line != header) throw std::runtime_error(dir + "/runs.csv: header differs from the first shard's");
    while (std::getline(csv, line)) {
      if (line.empty()) continue;
      const std::uint64_t run = std::stoull(line.substr(0, line.find(',')));
      if (!rows.emplace(run, line).second) throw std::runtime_error(dir + "/runs.csv: run " + std::to_string(run) + " twice");
    }
  }
  const std::uint64_t total = first["runs_total"].get<std::uint64_t>();
  if (rows.size() != total) {
    throw std::runtime_error("shards hold " + std::to_string(rows.size()) + " of the sweep's " + std::to_string(total) +
                             " runs (missing shards?)");
  }
  std::string out = header + "\n";
  std::uint64_t converged = 0;
  for (const auto& [run, line] : rows) out += line + "\n";
  {
    std::istringstream h(header);
    std::string col;
    std::size_t idx = 0, conv_idx = 0;
    while (std::getline(h, col, ',')) {
      if (col == "converged") conv_idx = idx;
      ++idx;
    }
    for (const auto& [run, line] : rows) {
      std::istringstream l(line);
      for (std::size_t i = 0; i <= conv_idx && std::getline(l, col, ','); ++i) {
      }
      converged += col == "1";
    }
  }
  nlohmann::ordered_json meta = first;
  meta["shard"] = {0, 1};
  meta["runs"] = rows.size();
  meta["converged"] = converged;
  meta["seconds"] = seconds;
  meta["runs_per_second"] = seconds > 0 ? static_cast<double>(rows.size()) / seconds : 0.0;
  meta["merged_from"] = a.merge_in;
  fs::create_directories(a.merge_out);
  write_file_atomically(fs::path(a.merge_out) / "runs.csv", out);
  write_file_atomically(fs::path(a.merge_out) / "sweep.json", meta.dump(2) + "\n");
  std::printf("merged %zu shards: %zu runs, converged %llu\n", a.merge_in.size(), rows.size(),
              static_cast<unsigned long long>(converged));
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
  return [st]() -> int {
    if (*st->sweep) return sweep_command(*st);
    if (*st->merge) return merge_command(*st);
    return -1;
  };
}

}  // namespace wmm::sim
