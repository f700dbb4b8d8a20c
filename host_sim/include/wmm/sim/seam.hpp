#pragma once
// Seam geometry (control-law.md §7): lines and arcs joined tangentially, evaluated exactly at
// an arc length, and the moving reference point on it.
#include <vector>

#include "wmm/sim/scenario.hpp"

namespace wmm::sim {

struct SeamPoint {
  double x = 0, y = 0, heading = 0;  // heading continuous (not wrapped)
  double curvature = 0;              // of the segment containing s (at a junction, the next one)
  bool beyond_end = false;           // s is at or past the seam end
};

class Seam {
 public:
  Seam(const Pose2& start, std::vector<Segment> segments);

  // Point at arc length s (clamped to [0, length]).
  [[nodiscard]] SeamPoint at(double s) const;
  [[nodiscard]] double length() const { return starts_.back(); }

 private:
  std::vector<Segment> segments_;
  std::vector<Pose2> poses_;   // pose at the start of each segment (and one past the last)
  std::vector<double> starts_; // arc length at the start of each segment (and the total)
};

// The seam a scenario describes: it starts at the initial torch pose plus the offset.
[[nodiscard]] Seam seam_of(const Scenario& sc);

// What the controller is told at t_k: the reference pose and its velocity.
struct Reference {
  double x = 0, y = 0, heading = 0;
  double v = 0, omega = 0;
};

// Reference at t = k·T: s = v_R·t; v_R = ω_R = 0 once the seam end is reached.
[[nodiscard]] Reference reference_at(const Seam& seam, double speed, double t);

}  // namespace wmm::sim
