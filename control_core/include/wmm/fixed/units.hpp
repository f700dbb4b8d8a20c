#pragma once
// Unit tags for Fixed<F, Unit>. They carry no data; they only keep quantities apart.
namespace wmm::fx::unit {

struct One {};              // dimensionless (sin, cos, ratios, 1/γ)
struct Metre {};            // positions, lengths, seam errors
struct Radian {};           // angles
struct Second {};           // periods, time constants
struct PerSecond {};        // gains k1..k4, rates λ
struct PerMetre {};         // a1 = 1/r
struct MetrePerSecond {};   // linear speeds
struct RadianPerSecond {};  // joint, platform and wheel rates
struct RadianPerSquareMetre {};  // k5
struct RadianPerMetre {};   // k5·e5
struct SquareMetrePerSecond {};  // e4·v_Pd
struct MetreRadianPerSecond {};  // Ωi·e, the link law's seam drive

}  // namespace wmm::fx::unit
