#pragma once
// `wmm-sim sweep-merge`: joins the output folders of a sweep's shards into one (docs/sweeps.md).
// Streams: the rows go from the shards' runs.csv to the merged one a line at a time, so memory does
// not grow with the number of runs.
#include <cstdint>
#include <string>
#include <vector>

namespace wmm::sim {

struct MergeResult {
  std::uint64_t shards = 0, runs = 0, converged = 0;
};

// Checks that the folders hold every shard of one sweep exactly once, each shard's runs.csv holding
// exactly its runs in order, then writes out/runs.csv and out/sweep.json (each as NAME.part, then
// renamed). Throws std::runtime_error naming the folder and the problem; on missing shards the
// message names them and the runs they hold, and nothing is written.
[[nodiscard]] MergeResult merge_sweep_shards(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace wmm::sim
