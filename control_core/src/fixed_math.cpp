// Integer kernels behind wmm/fixed/math.hpp. Every shift and width is chosen so that no
// intermediate can overflow its type; the comments give the fixed-point format (Qn = n
// fraction bits) and the bound that makes it fit.
#include "wmm/fixed/math.hpp"

namespace wmm::fx::detail {

namespace {

constexpr std::int64_t kPiQ31 = 6746518852;    // π·2^31
constexpr std::int64_t kPi2Q31 = 3373259426;   // π/2·2^31

constexpr std::uint64_t mul_u32_full(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t{a} * std::uint64_t{b};
}

constexpr std::uint32_t magnitude(std::int32_t v) {
  return v < 0 ? 0u - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v);
}

}  // namespace

std::int32_t recip_round_raw(std::int32_t a, int k, Saturation& sat) {
  if (a == 0) {
    sat.note();
    return INT32_MAX;
  }
  const bool negative = a < 0;
  const std::uint32_t mag = magnitude(a);
  const int s = __builtin_clz(mag);
  // 2^k/mag = 2^(k+s)/m with m = mag·2^s in [2^31, 2^32): above 2^(k+s-32).
  const std::uint64_t limit = negative ? std::uint64_t{1} << 31 : std::uint64_t{INT32_MAX};
  if (k + s >= 63) {
    sat.note();
    return negative ? INT32_MIN : INT32_MAX;
  }
  const std::uint64_t y = recip_q64(mag << s);  // ≈ 2^64/m, never above
  const int shift = 64 - k - s;                       // >= 2
  std::uint64_t q = shift >= 64 ? 0u : y >> shift;     // floor(2^k/mag) or one below
  std::uint64_t rem = (std::uint64_t{1} << k) - q * mag;
  while (rem >= mag) {  // at most twice (recip_q64 is at most 2 below)
    ++q;
    rem -= mag;
  }
  if (2u * rem >= mag) ++q;
  if (q > limit) {
    sat.note();
    return negative ? INT32_MIN : INT32_MAX;
  }
  return negative ? static_cast<std::int32_t>(-static_cast<std::int64_t>(q)) : static_cast<std::int32_t>(q);
}

std::int32_t atan2_q28(std::int32_t y, std::int32_t x) {
  const std::uint32_t ay = magnitude(y), ax = magnitude(x);
  if ((ay | ax) == 0u) return 0;
  // First octant: t = min/max in [0, 1], via the reciprocal of the normalised max.
  const bool swap = ay > ax;
  const std::uint32_t mx = swap ? ay : ax, mn = swap ? ax : ay;
  const int s = __builtin_clz(mx);
  const std::uint32_t m = mx << s, n = mn << s;
  const std::uint64_t v = recip_q64(m) - (std::uint64_t{1} << 32);  // <= 2^32, n·v < 2^64
  const std::uint64_t t = n + ((std::uint64_t{n} * v) >> 32);            // Q32, <= 2^32
  // Nearest of 257 knots k/256 and a cubic Taylor step: |δ| <= 2^-9, remainder < 3e-12.
  const auto knot = static_cast<std::uint32_t>((t + (1u << 23)) >> 24);
  const auto delta = static_cast<std::int32_t>(static_cast<std::int64_t>(t) - (std::int64_t{knot} << 24));  // Q32
  std::int32_t h = kAtanD3Q30[knot];
  h = kAtanD2Q30[knot] + static_cast<std::int32_t>((static_cast<std::int64_t>(delta) * h) >> 32);
  h = kAtanD1Q30[knot] + static_cast<std::int32_t>((static_cast<std::int64_t>(delta) * h) >> 32);
  std::int64_t a = kAtanQ31[knot] + ((static_cast<std::int64_t>(delta) * h + (std::int64_t{1} << 30)) >> 31);  // Q31
  if (swap) a = kPi2Q31 - a;
  if (x < 0) a = kPiQ31 - a;
  if (y < 0) a = -a;
  return static_cast<std::int32_t>((a + 4) >> 3);  // Q28; ±π·2^31 rounds into (−π, π]
}

std::uint64_t isqrt_round(std::uint64_t n) {
  if (n == 0u) return 0u;
  // Normalise to nn in [2^62, 2^64) by an even shift; its root is the root of n times 2^(z/2).
  const int z = __builtin_clzll(n) & ~1;
  const std::uint64_t nn = n << z;
  const auto x = static_cast<std::uint32_t>(nn >> 32);  // nn/2^64 in [1/4, 1), Q32
  // y ≈ 1/sqrt(x): table seed (error < 2^-8), two Newton steps y ← y(3 - x·y²)/2, Q30.
  const std::uint32_t y0 = kRsqrtSeedQ15[(x >> 24) - 64u];  // <= 65281, so y0² < 2^32
  const auto xy0 = static_cast<std::uint32_t>(mul_u32_full(x, y0 * y0) >> 32);        // x·y0², Q30
  const auto y1 = static_cast<std::uint32_t>(mul_u32_full(y0, (3u << 30) - xy0) >> 16);  // Q30
  const auto xy1 = static_cast<std::uint32_t>(mul_u32_full(x, y1) >> 32);             // x·y1, Q30
  const auto xy1y1 = static_cast<std::uint32_t>(mul_u32_full(xy1, y1) >> 30);         // x·y1², Q30
  const auto y2 = static_cast<std::uint32_t>(mul_u32_full(y1, (3u << 30) - xy1y1) >> 31);  // Q30
  // Root of nn ≈ x·y·2^32, then one Newton step on the root itself with the exact residual
  // (nn - r² is small, so the wrapping uint64 difference is exact): r += (nn - r²)·y/2^33.
  std::uint64_t r = mul_u32_full(x, y2) >> 30;
  const auto residual = static_cast<std::int64_t>(nn - r * r);
  r = static_cast<std::uint64_t>(static_cast<std::int64_t>(r) + (((residual >> 8) * std::int64_t{y2}) >> 55));
  r >>= z / 2;
  // r is now floor(sqrt(n)) or next to it; settle it exactly (r <= 2^32 - 1 keeps r² in range).
  if (r > 0xFFFFFFFFu) r = 0xFFFFFFFFu;
  while (r * r > n) --r;
  while (r < 0xFFFFFFFFu && (r + 1) * (r + 1) <= n) ++r;
  // n - r² <= 2r; n is nearer r+1 exactly when n - r² > r.
  return n - r * r > r ? r + 1 : r;
}

std::int32_t wrap_raw(std::int64_t a, int f, std::int64_t pi_f) {
  // Turns n = round(a / (2π·2^f)) (possibly one off), then a - n·2π exactly in Q59, where
  // the true remainder fits an int64 so wrapping uint64 arithmetic gives it exactly.
  const bool negative = a < 0;
  const std::uint64_t mag = negative ? 0u - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
  const std::uint64_t turns = mul_u64_full(mag, kInv2PiQ64).hi;  // |a|/2π, f fraction bits
  const std::uint64_t n_mag = f == 0 ? turns : (turns + (std::uint64_t{1} << (f - 1))) >> f;
  const std::uint64_t n = negative ? 0u - n_mag : n_mag;
  const int s = 59 - f;
  auto rem = static_cast<std::int64_t>((static_cast<std::uint64_t>(a) << s) -
                                       n * static_cast<std::uint64_t>(kTwoPiQ59));
  while (rem > kPiQ59) rem -= kTwoPiQ59;
  while (rem <= -kPiQ59) rem += kTwoPiQ59;
  auto r = static_cast<std::int32_t>((rem + (std::int64_t{1} << (s - 1))) >> s);
  if (r <= -pi_f) r = static_cast<std::int32_t>(pi_f);  // −π and π are one angle; keep π
  return r;
}

}  // namespace wmm::fx::detail
