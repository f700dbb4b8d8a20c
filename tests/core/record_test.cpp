// The replay file's words: Config and Inputs survive encode/decode; bad words are refused.
#include <gtest/gtest.h>

#include "support.hpp"
#include "wmm/core/record.hpp"

namespace wmm::core::test {
namespace {

TEST(Record, ConfigRoundTrips) {
  Config c = paper_config(WheelLaw::pe);
  c.robustness.singularity_guard = true;
  c.robustness.limit_wheel_rates = true;
  c.robustness.wheel_rate_max = WheelRate::from(42.0);
  c.pe.tau = TimeConstant::from(0.75);
  Config d;
  ASSERT_TRUE(record::decode(record::encode(c), d));
  EXPECT_EQ(record::encode(d), record::encode(c));
  EXPECT_EQ(d.wheel_law, WheelLaw::pe);
  EXPECT_TRUE(d.robustness.singularity_guard);
  EXPECT_FALSE(d.robustness.project_links);
  EXPECT_EQ(d.robustness.wheel_rate_max, WheelRate::from(42.0));
  EXPECT_EQ(d.initial.a1, c.initial.a1);
}

TEST(Record, BadConfigWordsAreRefused) {
  record::ConfigWords w = record::encode(paper_config());
  w[12] = 3;  // wheel law
  Config d;
  EXPECT_FALSE(record::decode(w, d));
  w = record::encode(paper_config());
  w[18] = 16;  // unknown robustness bit
  EXPECT_FALSE(record::decode(w, d));
}

TEST(Record, InputsRoundTripAndBytesAreLittleEndian) {
  const Inputs in = inputs({2.3, -1.5, 0.7}, 0.001, -0.002, 0.1, 0.0075, 0.05);
  const Inputs out = record::decode(record::encode(in));
  EXPECT_EQ(out.theta, in.theta);
  EXPECT_EQ(out.e2, in.e2);
  EXPECT_EQ(out.omega_R, in.omega_R);
  unsigned char b[4];
  record::put_word(b, -2);
  EXPECT_EQ(b[0], 0xFE);
  EXPECT_EQ(b[3], 0xFF);
  EXPECT_EQ(record::word_at(b), -2);
  const unsigned char magic[4] = {'W', 'M', 'R', '1'};
  EXPECT_EQ(static_cast<std::uint32_t>(record::word_at(magic)), record::kMagic);
}

}  // namespace
}  // namespace wmm::core::test
