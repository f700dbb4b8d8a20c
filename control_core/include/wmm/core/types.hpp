#pragma once
// Fixed-point formats of every quantity the control tick sees at its boundary.
// Range is ±2^(31-F) in the unit; resolution 2^-F. Internal intermediates may use others.
#include "wmm/fixed/fixed.hpp"

namespace wmm::core {

namespace u = fx::unit;

using Angle = fx::Fixed<28, u::Radian>;              // ±8 rad, 3.7e-9 rad: joints, e3, e6
using SeamError = fx::Fixed<33, u::Metre>;           // ±0.25 m, 1.2e-10 m: e1, e2
using Length = fx::Fixed<29, u::Metre>;              // ±4 m, 1.9e-9 m: L̂, x̂_E, ŷ_E, D̂, e4, e5
using Speed = fx::Fixed<28, u::MetrePerSecond>;      // ±8 m/s, 3.7e-9 m/s: v_R, v_Pd, u, w
using Rate = fx::Fixed<26, u::RadianPerSecond>;      // ±32 rad/s, 1.5e-8: ω_R, ω_Pd, θ̇_d
using WheelRate = fx::Fixed<24, u::RadianPerSecond>; // ±128 rad/s, 6e-8: ω_rw, ω_lw
using InvLength = fx::Fixed<24, u::PerMetre>;        // ±128 1/m, 6e-8: â1 = 1/r
using Ratio = fx::Fixed<24, u::One>;                 // ±128, 6e-8: â2 = b/r
using Unit = fx::Fixed<30, u::One>;                  // ±2, 9.3e-10: sin, cos, normalised terms
using Period = fx::Fixed<30, u::Second>;             // ±2 s, 9.3e-10 s: T
using TimeConstant = fx::Fixed<24, u::Second>;       // ±128 s: τ of the pe law
using Gain = fx::Fixed<24, u::PerSecond>;            // ±128 1/s: k1..k4, λ
using AngleGain = fx::Fixed<24, u::RadianPerSecond>; // ±128 rad/s: k6
using CurvatureGain = fx::Fixed<20, u::RadianPerSquareMetre>;  // ±2048 rad/m²: k5
using Gamma = fx::Fixed<28, u::One>;                 // ±8: γ1..γ3 of the link-length law
using GammaP = fx::Fixed<16, u::One>;                // ±32768, 1.5e-5: γP1, γP2
using Bound = fx::Fixed<28, u::One>;                 // ±8: lo, hi of the pe projection

}  // namespace wmm::core
