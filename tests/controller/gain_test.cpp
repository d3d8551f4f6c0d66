#include "esm/gain.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace esm {
namespace {

TEST(Gain, ConstantGainIgnoresTheDirection) {
  Gain gain;
  gain.constant = 0.7;
  EXPECT_EQ(gain_value(gain, Vector6d::Constant(100.0)), 0.7);
}

TEST(Gain, AdaptiveGainGoesFromItsValueAtZeroToItsValueAtInfinity) {
  const Gain gain{0.5, true, 4.0, 0.4, 30.0};
  EXPECT_DOUBLE_EQ(gain_value(gain, Vector6d::Zero()), 4.0);
  EXPECT_NEAR(gain_value(gain, Vector6d::Constant(1e3)), 0.4, 1e-12);
  const double h = 1e-7;
  const Vector6d dx = (Vector6d() << 0, 0, -h, 0, 0, 0).finished();  // x is the infinity norm
  EXPECT_NEAR((gain_value(gain, dx) - 4.0) / h, -30.0, 1e-4);
}

TEST(Gain, SaturationFactorObeysTheTighterLimit) {
  const Saturation limits{0.1, 0.5};
  const Twist twist = (Twist() << 0.3, 0.4, 0, 0, 0, 2.0).finished();  // |v| = 0.5, |w| = 2
  EXPECT_DOUBLE_EQ(saturation_factor(limits, twist), 0.2);
  EXPECT_DOUBLE_EQ(saturation_factor(limits, twist * 0.01), 1.0);
  const Twist turning = (Twist() << 0.05, 0, 0, 0, 0, 2.0).finished();  // only |w| is over its limit
  EXPECT_DOUBLE_EQ(saturation_factor(limits, turning), 0.25);
}

}  // namespace
}  // namespace esm
