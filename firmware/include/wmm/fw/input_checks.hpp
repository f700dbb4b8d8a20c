#pragma once
// Range checks of what a tick reads, against the operating envelope the core's formats are
// sized for (wmm/core/envelope.hpp): outside it the law's guarantees, and the formats, no
// longer hold, so the supervisor stops instead of driving on numbers it cannot trust.
#include <array>
#include <cstdint>

#include "wmm/core/envelope.hpp"
#include "wmm/core/interface.hpp"
#include "wmm/hal/roles.hpp"

namespace wmm::fw {

// θ* = (3π/4, −π/2, π/4) (control-law.md section 1).
inline constexpr std::array<core::Angle, 3> kHome{core::Angle::from(2.356194490192345),
                                                  core::Angle::from(-1.5707963267948966),
                                                  core::Angle::from(0.7853981633974483)};
namespace detail {
constexpr bool within(std::int64_t v, std::int32_t bound) { return v <= bound && v >= -std::int64_t{bound}; }
}  // namespace detail

// e1..e3 inside the seam sensor's range; 0 ≤ v_R ≤ v_max (a seam is welded forwards); |ω_R| ≤ ω_max.
constexpr bool seam_in_envelope(const hal::SeamSample& s) {
  namespace env = core::envelope;
  return detail::within(s.e1.raw(), env::kSeamError.raw()) && detail::within(s.e2.raw(), env::kSeamError.raw()) &&
         detail::within(s.e3.raw(), env::kHeadingError.raw()) && s.v_R.raw() >= 0 &&
         s.v_R.raw() <= env::kReferenceSpeed.raw() && detail::within(s.omega_R.raw(), env::kReferenceTurnRate.raw());
}

// Every joint within reach of home; reach ≤ envelope::kJointOffset keeps |sin θ2| ≥ 0.95, far
// from singularity (wire::validate(BoardLimits) refuses more).
constexpr bool arm_in_envelope(const std::array<core::Angle, 3>& theta, core::Angle reach = core::envelope::kJointOffset) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!detail::within(std::int64_t{theta[i].raw()} - kHome[i].raw(), reach.raw())) return false;
  }
  return true;
}

// L̂i, â1 = 1/r̂, â2 = b̂/r̂ inside their physical bounds (envelope.hpp): an estimate outside them
// has run away (or started wrong), and the law's set-points built on it cannot be trusted.
constexpr bool estimates_in_envelope(const core::Estimates& e) {
  namespace env = core::envelope;
  for (const core::Length& l : e.links) {
    if (l < env::kLinkMin || l > env::kLinkMax) return false;
  }
  return e.a1 >= env::kA1Min && e.a1 <= env::kA1Max && e.a2 >= env::kA2Min && e.a2 <= env::kA2Max;
}

// A servo further than limit from its set-point is not following (stuck, or at its rate limit);
// the default 0.02 rad moves the torch by about 4 mm at the paper arm's reach.
constexpr bool servos_following(const std::array<core::Angle, 3>& target, const std::array<core::Angle, 3>& theta,
                                core::Angle limit) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!detail::within(std::int64_t{target[i].raw()} - theta[i].raw(), limit.raw())) return false;
  }
  return true;
}

}  // namespace wmm::fw
