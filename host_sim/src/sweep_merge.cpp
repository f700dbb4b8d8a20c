#include "wmm/sim/sweep_merge.hpp"

#include <sys/resource.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "wmm/sim/atomic_file.hpp"

namespace fs = std::filesystem;

namespace wmm::sim {
namespace {

using json = nlohmann::ordered_json;

struct Shard {
  std::string dir;
  json meta;
  std::uint64_t index = 0;
  std::unique_ptr<std::ifstream> csv;
  std::uint64_t rows = 0;  // rows read so far
};

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

json read_meta(const std::string& dir) {
  const fs::path p = fs::path(dir) / "sweep.json";
  std::ifstream in(p, std::ios::binary);
  if (!in) fail(p.string() + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  json meta;
  try {
    meta = json::parse(text.str());
  } catch (const json::exception& e) {
    fail(p.string() + ": invalid JSON: " + e.what());
  }
  const bool ok = meta.is_object() && meta.value("schema", "") == "wmm-sweep-result/1" && meta.contains("sweep") &&
                  meta["runs_total"].is_number_unsigned() && meta["runs"].is_number_unsigned() &&
                  meta["shard"].is_array() && meta["shard"].size() == 2 && meta["shard"][0].is_number_unsigned() &&
                  meta["shard"][1].is_number_unsigned() && meta["shard"][0] < meta["shard"][1];
  if (!ok) fail(p.string() + ": not a wmm-sweep-result/1 file of a sweep shard");
  return meta;
}

// Runs k of the sweep with k % n == i.
std::uint64_t runs_in_shard(std::uint64_t i, std::uint64_t n, std::uint64_t total) {
  return total > i ? (total - 1 - i) / n + 1 : 0;
}

// "2/4 (50 runs: 2, 6, 10, ..., 198)"
std::string name_runs(std::uint64_t i, std::uint64_t n, std::uint64_t total) {
  const std::uint64_t c = runs_in_shard(i, n, total);
  std::string s = std::to_string(i) + "/" + std::to_string(n) + " (" + std::to_string(c) + (c == 1 ? " run" : " runs");
  if (c == 0) return s + ")";
  s += ": ";
  for (std::uint64_t j = 0; j < c && j < 3; ++j) s += (j ? ", " : "") + std::to_string(i + j * n);
  if (c > 4) s += ", ...";
  if (c > 3) s += ", " + std::to_string(i + (c - 1) * n);
  return s + ")";
}

// One file per shard stays open while merging: raise the soft limit if it is too low.
void ensure_open_files(std::size_t shards) {
  const rlim_t need = shards + 32;
  rlimit lim{};
  if (getrlimit(RLIMIT_NOFILE, &lim) != 0 || lim.rlim_cur >= need) return;
  if (lim.rlim_max != RLIM_INFINITY && lim.rlim_max < need) {
    fail(std::to_string(shards) + " shards need " + std::to_string(need) + " open files; the limit is " +
         std::to_string(lim.rlim_max) + " (ulimit -Hn)");
  }
  lim.rlim_cur = need;
  if (setrlimit(RLIMIT_NOFILE, &lim) != 0) fail("cannot raise the open-file limit to " + std::to_string(need));
}

std::size_t column(const std::string& header, const std::string& name) {
  std::size_t idx = 0, from = 0;
  while (true) {
    const std::size_t comma = header.find(',', from);
    if (header.compare(from, comma == std::string::npos ? std::string::npos : comma - from, name) == 0) return idx;
    if (comma == std::string::npos) fail("runs.csv header has no \"" + name + "\" column");
    from = comma + 1;
    ++idx;
  }
}

// The field at column `idx` of a CSV line (no quoting: runs.csv never quotes).
std::string_view field(const std::string& line, std::size_t idx) {
  std::size_t from = 0;
  for (std::size_t i = 0; i < idx; ++i) {
    from = line.find(',', from);
    if (from == std::string::npos) return {};
    ++from;
  }
  const std::size_t to = line.find(',', from);
  return std::string_view(line).substr(from, to == std::string::npos ? std::string::npos : to - from);
}

bool next_row(std::ifstream& in, std::string& line) {
  while (std::getline(in, line)) {
    if (!line.empty()) return true;
  }
  return false;
}

std::uint64_t run_number(const std::string& line, const std::string& where) {
  std::uint64_t run = 0;
  const auto r = std::from_chars(line.data(), line.data() + line.size(), run);
  if (r.ec != std::errc() || r.ptr == line.data() + line.size() || *r.ptr != ',') {
    fail(where + ": a row that does not start with a run number");
  }
  return run;
}

}  // namespace

MergeResult merge_sweep_shards(const std::vector<std::string>& dirs, const std::string& out) {
  // 1. The shards' sweep.json: one sweep, each shard once, none missing. Nothing read beyond them yet.
  std::vector<Shard> shards;
  std::vector<std::string> unfinished;  // folders without a sweep.json
  std::map<std::uint64_t, std::size_t> by_index;
  for (const std::string& dir : dirs) {
    if (!fs::exists(fs::path(dir) / "sweep.json")) {
      unfinished.push_back(dir);
      continue;
    }
    Shard s;
    s.dir = dir;
    s.meta = read_meta(dir);
    s.index = s.meta["shard"][0].get<std::uint64_t>();
    if (!shards.empty()) {
      const json& first = shards.front().meta;
      if (s.meta["sweep"] != first["sweep"] || s.meta["runs_total"] != first["runs_total"] ||
          s.meta["shard"][1] != first["shard"][1]) {
        fail(dir + ": not a shard of the same sweep as " + shards.front().dir);
      }
    }
    if (const auto [it, fresh] = by_index.emplace(s.index, shards.size()); !fresh) {
      fail(dir + ": shard " + std::to_string(s.index) + " given twice (also " + shards[it->second].dir + ")");
    }
    shards.push_back(std::move(s));
  }
  if (shards.empty()) fail("none of the " + std::to_string(dirs.size()) + " folders has a sweep.json (no finished shard)");
  const std::uint64_t n = shards.front().meta["shard"][1].get<std::uint64_t>();
  const std::uint64_t total = shards.front().meta["runs_total"].get<std::uint64_t>();
  std::uint64_t held = 0;
  for (const Shard& s : shards) held += runs_in_shard(s.index, n, total);
  if (held != total) {
    std::string msg = "shards hold " + std::to_string(held) + " of the sweep's " + std::to_string(total) +
                      " runs; missing shards: ";
    std::size_t listed = 0, missing = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      if (by_index.count(i) != 0) continue;
      ++missing;
      if (listed < 10) msg += (listed++ ? "; " : "") + name_runs(i, n, total);
    }
    if (missing > listed) msg += "; and " + std::to_string(missing - listed) + " more";
    if (!unfinished.empty()) {
      msg += ". No sweep.json (shard not finished) in:";
      for (const std::string& d : unfinished) msg += " " + d;
    }
    fail(msg);
  }

  // 2. Stream the rows: run k is the next row of shard k % n, in run order.
  ensure_open_files(shards.size());
  std::vector<Shard*> order(n, nullptr);
  for (Shard& s : shards) order[s.index] = &s;
  std::string header;
  for (Shard* s : order) {
    const fs::path p = fs::path(s->dir) / "runs.csv";
    s->csv = std::make_unique<std::ifstream>(p, std::ios::binary);
    if (!*s->csv) fail(p.string() + ": cannot open");
    std::string h;
    std::getline(*s->csv, h);
    if (header.empty()) header = h;
    if (h != header) fail(p.string() + ": header differs from " + order.front()->dir + "/runs.csv's");
  }
  const std::size_t conv = column(header, "converged");
  MergeResult result;
  result.shards = shards.size();
  fs::create_directories(out);
  stream_file_atomically(fs::path(out) / "runs.csv", [&](std::ostream& o) {
    o << header << '\n';
    std::string line;
    for (std::uint64_t k = 0; k < total; ++k) {
      Shard& s = *order[k % n];
      const std::string where = s.dir + "/runs.csv";
      if (!next_row(*s.csv, line)) {
        fail(where + ": ends after " + std::to_string(s.rows) + " rows; run " + std::to_string(k) + " missing");
      }
      const std::uint64_t run = run_number(line, where);
      if (run != k) {
        fail(where + ": run " + std::to_string(run) +
             (run + n == k ? " twice" : " where run " + std::to_string(k) + " belongs (rows out of order or missing)"));
      }
      ++s.rows;
      result.converged += field(line, conv) == "1";
      o << line << '\n';
    }
    for (const Shard* s : order) {
      if (next_row(*s->csv, line)) {
        fail(s->dir + "/runs.csv: run " + std::to_string(run_number(line, s->dir + "/runs.csv")) +
             " beyond the shard's " + std::to_string(s->rows) + " runs");
      }
      if (s->meta["runs"].get<std::uint64_t>() != s->rows) {
        fail(s->dir + "/sweep.json: says " + s->meta["runs"].dump() + " runs, runs.csv has " + std::to_string(s->rows));
      }
    }
  });
  result.runs = total;

  double seconds = 0;
  std::uint64_t failed = 0;
  json merged_from = json::array();
  for (const std::string& d : dirs) merged_from.push_back(d);
  for (const Shard& s : shards) {
    seconds += s.meta.value("seconds", 0.0);
    failed += s.meta.value("failed", std::uint64_t{0});
  }
  json meta = shards.front().meta;
  meta["shard"] = {0, 1};
  meta["runs"] = total;
  meta["converged"] = result.converged;
  meta["failed"] = failed;
  meta["seconds"] = seconds;
  meta["runs_per_second"] = seconds > 0 ? static_cast<double>(total) / seconds : 0.0;
  meta["merged_from"] = merged_from;
  write_file_atomically(fs::path(out) / "sweep.json", meta.dump(2) + "\n");
  return result;
}

}  // namespace wmm::sim
