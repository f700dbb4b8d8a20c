#pragma once
// Progress of a long run on stderr, for RunOptions::on_progress: percent, ticks/s and the time
// left. Quick runs stay silent; a run still going after half a second reports. On a terminal one
// line is rewritten; otherwise a line every 10 %.
#include <cstdint>
#include <functional>
#include <string>

namespace wmm::sim {

[[nodiscard]] std::function<void(std::uint32_t tick, std::uint32_t ticks)> progress_on_stderr(std::string label);

}  // namespace wmm::sim
