#pragma once
// Fixed-point formats of the control tick's intermediates (boundary formats: types.hpp).
// Range ±2^(31-F) in the unit, resolution 2^-F. Each range covers the operating envelope
// (envelope.hpp) with margin; leaving it saturates, and every saturation is counted.
#include "wmm/core/types.hpp"

namespace wmm::core {

// Joint-space geometry.
using Trig = fx::Fixed<30, u::One>;                   // ±2, 9.3e-10: sin, cos (the SinCos format)

// Control-law products.
using CurvatureError = fx::Fixed<24, u::RadianPerMetre>;  // ±128 rad/m, 6e-8: k5·e5

// Adaptation gains folded with the period at construction.
using LinkStepGain = fx::Fixed<28, u::Second>;        // ±8 s, 3.7e-9: T/γi
using SeamRate = fx::Fixed<31, u::MetreRadianPerSecond>;  // ±1 m·rad/s, 4.7e-10: Ωi·(e1·cos βi − e2·sin βi)
using WheelStepGain = fx::Fixed<20, u::Second>;       // ±2048 s, 9.5e-7: T·γP1 (46.4 in the paper)
using TurnStepGain = fx::Fixed<28, u::Second>;        // ±8 s, 3.7e-9: T·γP2 (0.124 in the paper)
using SpeedProduct = fx::Fixed<30, u::SquareMetrePerSecond>;  // ±2 m²/s, 9.3e-10: e4·v_Pd
using MixedError = fx::Fixed<28, u::One>;             // ±8, 3.7e-9: e6 − e4·D̂ (as printed)
using MixedRate = fx::Fixed<24, u::One>;              // ±128, 6e-8: ω_Pd·(e6 − e4·D̂)

// pe identifier (control-law.md §4b). Rows 1, 2 of z, W, ε are m/s, row 3 rad/s (or m/s once scaled by
// D̂); one format serves all rows, so they share the type.
using PeRate = fx::Fixed<28, u::One>;                 // ±8, 3.7e-9: z, z_f, W, W_f, ε
using PeParam = fx::Fixed<29, u::One>;                // ±4, 1.9e-9: θ̂ = (ρ̂, κ̂), their bounds
using PeInvParam = fx::Fixed<30, u::One>;             // ±2, 9.3e-10: 1/ρ̂ = â1/a1(0), 1/κ̂
using InvPeriod = fx::Fixed<20, u::PerSecond>;        // ±2048 1/s, 9.5e-7: 1/T (T ≥ 1/1024 s)
using FilterGain = fx::Fixed<31, u::One>;             // ±1, 4.7e-10: α, 1 − α, λT
using StepGain = fx::Fixed<31, u::One>;               // ±1, 4.7e-10: T/τ and (T/τ)/mantissa(m²)
using Mantissa = fx::Fixed<30, u::One>;               // [1, 2): m² = mantissa·2^exponent
using NormalisedGradient = fx::Fixed<24, u::One>;     // ±128, 6e-8: (W_fᵀSε)_j / m² ·mantissa

}  // namespace wmm::core
