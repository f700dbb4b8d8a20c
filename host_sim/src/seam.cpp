#include "wmm/sim/seam.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wmm::sim {
namespace {

// Pose after travelling `d` along segment `seg` from `p` (exact for lines and arcs).
Pose2 advance(const Pose2& p, const Segment& seg, double d) {
  if (seg.kind == Segment::Kind::line) {
    return {p.x + d * std::cos(p.heading), p.y + d * std::sin(p.heading), p.heading};
  }
  const double side = seg.angle > 0 ? 1.0 : -1.0;  // left turn: centre on the left
  const double dphi = side * d / seg.radius;
  const double h = p.heading + dphi;
  // Chord form, r·(sin(h) − sin(h0)) etc., with the turn sign folded into the radius.
  const double rs = side * seg.radius;
  return {p.x + rs * (std::sin(h) - std::sin(p.heading)), p.y - rs * (std::cos(h) - std::cos(p.heading)), h};
}

double curvature(const Segment& seg) {
  return seg.kind == Segment::Kind::line ? 0.0 : (seg.angle > 0 ? 1.0 : -1.0) / seg.radius;
}

}  // namespace

Seam::Seam(const Pose2& start, std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw std::invalid_argument("a seam needs at least one segment");
  poses_.push_back(start);
  starts_.push_back(0.0);
  for (const Segment& seg : segments_) {
    poses_.push_back(advance(poses_.back(), seg, seg.length));
    starts_.push_back(starts_.back() + seg.length);
  }
}

SeamPoint Seam::at(double s) const {
  if (s >= length()) {
    const Pose2& end = poses_.back();
    return {end.x, end.y, end.heading, 0.0, true};
  }
  s = std::max(s, 0.0);
  // The segment i with starts_[i] <= s < starts_[i+1]: a junction belongs to the next one.
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), s);
  const auto i = static_cast<std::size_t>(it - starts_.begin()) - 1;
  const Pose2 p = advance(poses_[i], segments_[i], s - starts_[i]);
  return {p.x, p.y, p.heading, curvature(segments_[i]), false};
}

Seam seam_of(const Scenario& sc) {
  const Pose2 start{sc.torch0.x + sc.seam_offset.x, sc.torch0.y + sc.seam_offset.y,
                    sc.torch0.heading + sc.seam_offset.heading};
  return Seam(start, sc.segments);
}

Reference reference_at(const Seam& seam, double speed, double t) {
  const SeamPoint p = seam.at(speed * t);
  if (p.beyond_end || speed == 0) return {p.x, p.y, p.heading, 0.0, 0.0};
  return {p.x, p.y, p.heading, speed, speed * p.curvature};
}

}  // namespace wmm::sim
