#pragma once
// Overrun detection for the fixed-tick scheduler: a tick that starts late (beyond a tolerance
// of its slot) or runs longer than its budget is an overrun; `fault_after` overruns in a row
// are a fault the supervisor acts on. Times are counter values (wrap-safe unsigned maths).
#include <cstdint>

namespace wmm::fw {

struct TickTiming {
  std::uint32_t period = 0;          // counts per tick; 0 = lockstep (no slots, no lateness)
  std::uint32_t late_tolerance = 0;  // counts a start may trail its slot
  std::uint32_t budget = 0;          // counts a tick may take; 0 = no limit
  std::uint16_t fault_after = 3;     // consecutive overrun ticks that make a fault
};

class TickMonitor {
 public:
  explicit TickMonitor(const TickTiming& t = {}) : t_(t) {}

  // A new period (a config with another control period): the next tick starts a new phase and
  // a new run of consecutive overruns; counts, worst duration and a latched fault stay.
  void set_timing(const TickTiming& t) {
    t_ = t;
    phased_ = false;
    run_ = 0;
  }
  [[nodiscard]] const TickTiming& timing() const { return t_; }

  void tick_started(std::uint32_t now) {
    start_ = now;
    overrun_this_tick_ = false;
    if (t_.period == 0u) return;
    if (!phased_) {
      phased_ = true;
      slot_ = now;
      return;
    }
    slot_ += t_.period;
    const std::uint32_t lateness = now - slot_;
    // A start before its slot (lateness "negative", top bit set) is early, never late.
    if (lateness < 0x8000'0000u && lateness > t_.late_tolerance) {
      ++late_;
      overrun_this_tick_ = true;
      const std::uint32_t skipped = lateness / t_.period;
      missed_ += skipped;
      slot_ += skipped * t_.period;  // re-phase onto the slot this start belongs to
    }
  }

  void tick_finished(std::uint32_t now) {
    const std::uint32_t d = now - start_;
    if (d > worst_) worst_ = d;
    if (t_.budget != 0u && d > t_.budget) {
      ++long_;
      overrun_this_tick_ = true;
    }
    if (overrun_this_tick_) {
      ++overruns_;
      if (run_ < UINT16_MAX) ++run_;
    } else {
      run_ = 0;
    }
    if (run_ >= t_.fault_after && t_.fault_after != 0u) fault_ = true;
  }

  [[nodiscard]] bool fault() const { return fault_; }
  [[nodiscard]] bool overrun_last_tick() const { return overrun_this_tick_; }
  [[nodiscard]] std::uint32_t late() const { return late_; }
  [[nodiscard]] std::uint32_t long_ticks() const { return long_; }
  [[nodiscard]] std::uint32_t overruns() const { return overruns_; }
  [[nodiscard]] std::uint32_t missed_slots() const { return missed_; }
  [[nodiscard]] std::uint32_t worst_duration() const { return worst_; }

 private:
  TickTiming t_;
  bool phased_ = false;
  bool overrun_this_tick_ = false;
  bool fault_ = false;
  std::uint32_t slot_ = 0, start_ = 0;
  std::uint32_t late_ = 0, long_ = 0, overruns_ = 0, missed_ = 0, worst_ = 0;
  std::uint16_t run_ = 0;
};

}  // namespace wmm::fw
