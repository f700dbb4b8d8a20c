// Bit-identity vectors for wmm/fixed, one source for the host (tests/fixed) and the ARM image
// (tests/target/fixed.cmake): integer PRNG inputs, raw results folded into a hash per function,
// a few samples printed. No floating point; the output must match byte for byte.
#include <cstddef>
#include <cstdint>

#include "text_out.hpp"
#include "wmm/fixed/math.hpp"

#if defined(__arm__)
#include "semihosting.hpp"
namespace {
void write_out(const char* s, std::size_t n) { wmm::rt::semihost_write(s, n); }
}  // namespace
#else
#include <cstdio>
namespace {
void write_out(const char* s, std::size_t n) { std::fwrite(s, 1, n, stdout); }
}  // namespace
#endif

namespace {

using namespace wmm::fx;

using Out = wmm::rt::TextOut<write_out, 256>;  // line-buffered, identical on both sides

struct Rng {  // splitmix64
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
  }
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(next())); }
  std::int32_t any_scale() { return i32() >> static_cast<int>(next() % 32u); }
  std::int64_t i64_any_scale() { return static_cast<std::int64_t>(next()) >> static_cast<int>(next() % 64u); }
};

// FNV-1a over the raw result words, plus the first few results printed.
class Digest {
 public:
  Digest(Out& out, const char* name) : out_(out), name_(name) {}
  void add(std::int64_t input, std::int64_t result) {
    auto u = static_cast<std::uint64_t>(result);
    for (int i = 0; i < 8; ++i) {
      hash_ = (hash_ ^ ((u >> (8 * i)) & 0xFFu)) * 0x100000001B3u;
    }
    if (count_ < 3) out_.text(name_).text(" sample ").number(input).text(" -> ").number(result).line();
    ++count_;
  }
  ~Digest() { out_.text(name_).text(" n=").number(count_).text(" hash=").hex(hash_).line(); }

 private:
  Out& out_;
  const char* name_;
  std::uint64_t hash_ = 0xCBF29CE484222325u;
  std::int64_t count_ = 0;
};

constexpr int kPoints = 12000;

}  // namespace

int main() {
  Out out;
  Rng rng{0x1DE17171u};
  {
    Digest ds(out, "sincos_q28");
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t a = i < 8 ? (i & 1 ? INT32_MIN : INT32_MAX) >> i : rng.i32();
      const SinCos r = sincos(Fixed<28, unit::Radian>::from_raw(a));
      ds.add(a, (std::int64_t{r.sin.raw()} << 32) | static_cast<std::uint32_t>(r.cos.raw()));
    }
  }
  {
    Digest ds(out, "sincos_q16");
    for (int i = 0; i < kPoints / 4; ++i) {
      const std::int32_t a = rng.i32();
      const SinCos r = sincos(Fixed<16, unit::Radian>::from_raw(a));
      ds.add(a, (std::int64_t{r.sin.raw()} << 32) | static_cast<std::uint32_t>(r.cos.raw()));
    }
  }
  {
    Digest ds(out, "sincos_wide_q28");
    for (int i = 0; i < kPoints / 4; ++i) {
      const std::int64_t a = (i % 2 == 0) ? std::int64_t{rng.i32()} + rng.i32() + rng.i32() : rng.i64_any_scale();
      const SinCos r = sincos(Wide<28>::from_raw(a));
      ds.add(a, (std::int64_t{r.sin.raw()} << 32) | static_cast<std::uint32_t>(r.cos.raw()));
    }
  }
  {
    Digest d(out, "atan2");
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t y = (i % 3 == 0) ? rng.any_scale() : rng.i32(), x = (i % 5 == 0) ? rng.any_scale() : rng.i32();
      d.add((std::int64_t{y} << 32) | static_cast<std::uint32_t>(x),
            atan2(Fixed<29, unit::Metre>::from_raw(y), Fixed<29, unit::Metre>::from_raw(x)).raw());
    }
  }
  {
    Digest d(out, "sqrt_q30");
    Saturation sat;
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t x = (i % 2 == 0) ? rng.any_scale() : rng.i32();
      d.add(x, sqrt(Fixed<30>::from_raw(x), sat).raw());
    }
    d.add(-1, sat.count());
  }
  {
    Digest d(out, "reciprocal_q29_q24");
    Saturation sat;
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t x = (i % 2 == 0) ? rng.any_scale() : rng.i32();
      d.add(x, recip_round<Fixed<24, unit::PerMetre>>(Fixed<29, unit::Metre>::from_raw(x), sat).raw());
    }
    d.add(-1, sat.count());
  }
  {
    Digest d(out, "wrap_angle_q28");
    for (int i = 0; i < kPoints; ++i) {
      const std::int64_t a = (i % 2 == 0) ? std::int64_t{rng.i32()} + rng.i32() + rng.i32() : rng.i64_any_scale();
      d.add(a, wrap_angle(Wide<28>::from_raw(a)).raw());
    }
  }
  {
    Digest d(out, "fixed_ops");
    Saturation sat;
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t a = rng.any_scale(), b = rng.any_scale();
      const auto fa = Fixed<24>::from_raw(a);
      const auto fb = Fixed<26>::from_raw(b);
      d.add(a, mul_round<Fixed<20>>(fa, fb, sat).raw());
      d.add(b, div<Fixed<24>>(fa, fb, sat).raw());
      d.add(a, narrow<Fixed<28>>(Wide<60>::from_raw(rng.i64_any_scale()), sat).raw());
      d.add(a, convert<Fixed<30>>(fa, sat).raw());
      d.add(b, (fa * fb + Wide<50>::from_raw(rng.i64_any_scale())).template align<40>().raw());
    }
    d.add(-1, sat.count());
  }
  {
    Digest d(out, "mul_high_round");  // SMMULR / SMMLAR on the M4, C elsewhere
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t a = i < 4 ? (i & 1 ? INT32_MIN : INT32_MAX) : rng.any_scale();
      const std::int32_t b = i < 4 ? (i & 2 ? INT32_MIN : INT32_MAX) : rng.any_scale(), c = rng.i32();
      d.add(a, mul_high_round<Fixed<22>>(Fixed<24>::from_raw(a), Fixed<30>::from_raw(b)).raw());
      d.add(b, detail::mla_q31_high_round(c, a, b));
    }
  }
  {
    Digest d(out, "mul_round");  // SMMULR below the pre-scaling bound on the M4, narrow elsewhere
    for (int i = 0; i < kPoints; ++i) {
      const std::int32_t a = rng.any_scale(), b = rng.any_scale();
      Saturation sat;
      d.add(a, mul_round<Fixed<29>>(Fixed<29>::from_raw(a), Fixed<30>::from_raw(b), sat).raw());
      d.add(b, mul_round<Fixed<31>>(Fixed<33>::from_raw(a), Fixed<26>::from_raw(b), sat).raw());
      d.add(a ^ b, static_cast<std::int32_t>(sat.count()));
    }
  }
  out.text("end of vectors").line();
  return 0;
}
