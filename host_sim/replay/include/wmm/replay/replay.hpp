#pragma once
// Re-runs the fixed-point core on a log's inputs from the log's configuration and compares every
// logged output word; optionally a second run with a changed configuration ("what-if").
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wmm/replay/log_io.hpp"

namespace wmm::replay {

// The compared output fields, in this order.
constexpr std::size_t kFields = 17;
extern const std::array<const char*, kFields> kFieldNames;
using FieldWords = std::array<std::int64_t, kFields>;

FieldWords fields_of(const wire::LogRecord& r);   // the logged outputs
FieldWords fields_of(const core::Outputs& o);     // the replayed outputs
// SI value of field i (raw word scaled by its format; flags and counts as they are).
double field_value(std::size_t i, std::int64_t raw);

struct TickResult {
  std::size_t record = 0;          // index into LogContents::records
  FieldWords replayed{};
  std::uint32_t mismatch_mask = 0;  // bit i: field i differs from the log
};

struct ReplayOptions {
  bool continue_across_gaps = false;
  // Changes to the logged Config for a what-if run (applied to each segment's config).
  std::function<void(core::Config&)> modify;
};

struct ReplayResult {
  std::vector<TickResult> ticks;     // every compared (core-stepped) record
  std::size_t mismatched_ticks = 0;
  std::array<std::size_t, kFields> field_mismatches{};
  std::optional<std::size_t> first_mismatch;  // index into ticks
  bool stopped_at_gap = false;                 // a gap ended the comparison
  std::size_t gaps_crossed = 0;
  std::string gap_text;                        // the gap that stopped it / the first crossed
  std::string config_error;                    // a segment's (modified) config the core refuses
};

ReplayResult run_replay(const LogContents& log, const ReplayOptions& opt);

// "missing seq 12..14 (3 frames lost), ticks 11..13, before byte offset 1234"; a gap in the ticks
// without a lost frame (the firmware did not run them): "no record for ticks 300..301 (no frame
// lost: the firmware did not run them), before byte offset 1234".
std::string describe(const LogGap& g);
// Names of the fields set in mask, comma separated.
std::string field_list(std::uint32_t mask);

// Applies one NAME=VALUE what-if setting (k1..k6, gamma1..3, gammaP1, gammaP2, L1..L3, r, b,
// tau, v_n, lambda, lo, hi, T); throws std::invalid_argument naming the problem.
void apply_setting(core::Config& c, const std::string& setting);
extern const char* const kSettingHelp;

}  // namespace wmm::replay
