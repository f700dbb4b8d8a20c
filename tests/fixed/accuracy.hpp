#pragma once
// Shared helpers of the accuracy tests: a deterministic PRNG and a worst-error tracker that
// remembers the input where the worst error occurred (printed on failure and at the end).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

namespace wmm::fx::test {

// splitmix64: fixed seed, so every run checks the same points.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
  }
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(next())); }
  // Random magnitude too: an int32 shifted right by 0..31 bits, random sign.
  std::int32_t i32_any_scale() {
    const auto shift = static_cast<int>(next() % 32u);
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(next())) >> shift;
  }

 private:
  std::uint64_t s_;
};

struct Worst {
  double error = 0.0;
  std::int64_t at1 = 0, at2 = 0;  // raw input(s) of the worst point
  std::uint64_t points = 0;
  void add(double e, std::int64_t in1, std::int64_t in2 = 0) {
    ++points;
    if (e > error || std::isnan(e)) {
      error = std::isnan(e) ? std::numeric_limits<double>::infinity() : e;
      at1 = in1;
      at2 = in2;
    }
  }
  // Prints the figure the header comments quote, then checks it.
  void report_and_check(const char* name, double limit) const {
    std::printf("[ worst    ] %s: %.3e over %llu points (at raw %lld, %lld)\n", name, error,
                static_cast<unsigned long long>(points), static_cast<long long>(at1),
                static_cast<long long>(at2));
    ::testing::Test::RecordProperty(name, std::to_string(error));
    EXPECT_LE(error, limit) << name << " worst at raw input " << at1 << ", " << at2;
  }
};

}  // namespace wmm::fx::test
