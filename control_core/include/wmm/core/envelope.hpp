#pragma once
// The operating envelope the formats of formats.hpp and types.hpp are sized for, with the paper's
// gains (k = 1.4, 1.5, 1.7, 1.6, 65, 1.25; γ, γP of control-law.md §6; T = 10 ms). Inside it no
// intermediate saturates (tests/core/envelope_test.cpp drives the core through it: random and
// corner cases). Largest values seen there (corners) against their format: ω_rw 114 of
// 128 rad/s (the tightest), θ̇_d 8.9 of 32 rad/s, v_Pd 1.8 of 8 m/s, ω_Pd 4.0 of 32 rad/s.
#include "wmm/core/types.hpp"

namespace wmm::core::envelope {

// Seam error and reference.
inline constexpr SeamError kSeamError = SeamError::from(0.03);  // |e1|, |e2| (seam sensor range)
inline constexpr Angle kHeadingError = Angle::from(0.5);        // |e3|
inline constexpr Speed kReferenceSpeed = Speed::from(0.05);     // |v_R|
inline constexpr Rate kReferenceTurnRate = Rate::from(0.5);     // |ω_R|
// Arm near home: |θi − θ*i| ≤ 0.3 rad (so |sin θ2| ≥ 0.95); the configuration error e4, e5
// drives ω_Pd through k5, so the full tick needs the arm near home.
inline constexpr Angle kJointOffset = Angle::from(0.3);
// Geometry alone (x̂_E, ŷ_E, e4..e6, the θ̇_d solve) holds for joints anywhere with
// |sin θ2| ≥ 0.05 (the default singularity-guard threshold).
inline constexpr Unit kSinTheta2Geometry = Unit::from(0.05);
// Estimates: L̂i in [0.15, 0.26] m, r̂ in [20, 40] mm (â1 in [25, 50] 1/m), â2 = b̂/r̂ in [2, 6].
inline constexpr Length kLinkMin = Length::from(0.15);
inline constexpr Length kLinkMax = Length::from(0.26);
inline constexpr InvLength kA1Min = InvLength::from(25.0);
inline constexpr InvLength kA1Max = InvLength::from(50.0);
inline constexpr Ratio kA2Min = Ratio::from(2.0);
inline constexpr Ratio kA2Max = Ratio::from(6.0);
// pe identifier: while v_R, ω_R stay constant, the seam error changes by at most this per tick
// (z = Δe/T must fit ±32 m/s with T = 10 ms; the physical change is ~1e-4 m per tick).
inline constexpr SeamError kSeamStepPerTick = SeamError::from(0.002);
inline constexpr Angle kHeadingStepPerTick = Angle::from(0.02);

}  // namespace wmm::core::envelope
