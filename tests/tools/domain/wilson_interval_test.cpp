#include "esm/wilson_interval.hpp"

#include <gtest/gtest.h>

namespace esm {
namespace {

// Reference values: Newcombe (1998), Table I, and the closed form at k = 0, where the upper bound is
// z^2 / (n + z^2).
TEST(WilsonInterval, MatchesPublishedValuesOnKnownCounts) {
  const Proportion half = wilson_interval(5, 10);
  EXPECT_DOUBLE_EQ(half.rate, 0.5);
  EXPECT_NEAR(half.low, 0.2366, 5e-5);
  EXPECT_NEAR(half.high, 0.7634, 5e-5);

  const Proportion some = wilson_interval(81, 263);
  EXPECT_NEAR(some.low, 0.2553, 5e-5);
  EXPECT_NEAR(some.high, 0.3662, 5e-5);

  const Proportion none = wilson_interval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, kZ95 * kZ95 / (10 + kZ95 * kZ95), 1e-12);

  const Proportion all = wilson_interval(1000, 1000);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 1000 / (1000 + kZ95 * kZ95), 1e-12);
}

TEST(WilsonInterval, NoTrialsMeansNoInformation) {
  const Proportion p = wilson_interval(0, 0);
  EXPECT_EQ(p.low, 0.0);
  EXPECT_EQ(p.high, 1.0);
}

}  // namespace
}  // namespace esm
