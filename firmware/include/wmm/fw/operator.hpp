#pragma once
// Operator requests for the supervisor, from wire::OperatorCommand frames (and, on the board, a
// config frame, which means "weld with this": a start). One object per image; the main loop
// feeds it commands, copies its requests into each tick's TickStatus, then tells it the state
// the tick ended in:
//   - start is latched until the supervisor enters tracking, and dropped by a stop or when the
//     tick ends in safe_stop or fault: after a safe stop, tracking needs a clear and a new start;
//   - stop and clear are one-shot: they apply to the next tick only.
#include "wmm/fw/supervisor.hpp"
#include "wmm/wire/messages.hpp"

namespace wmm::fw {

class OperatorRequests {
 public:
  void on_command(wire::OperatorCode c) {
    switch (c) {
      case wire::OperatorCode::start: start_ = true; break;
      case wire::OperatorCode::stop:
        stop_ = true;
        start_ = false;
        break;
      case wire::OperatorCode::clear: clear_ = true; break;
      case wire::OperatorCode::none: break;
    }
  }
  void on_start() { on_command(wire::OperatorCode::start); }

  // The requests for the coming tick.
  void apply(TickStatus& s) const {
    s.start_request = start_;
    s.stop_request = stop_;
    s.clear_request = clear_;
  }
  // After the tick: what was consumed.
  void after_tick(State now) {
    stop_ = false;
    clear_ = false;
    if (now == State::tracking || now == State::safe_stop || now == State::fault) start_ = false;
  }

  [[nodiscard]] bool start_pending() const { return start_; }

 private:
  bool start_ = false, stop_ = false, clear_ = false;
};

}  // namespace wmm::fw
