// A control step allocates nothing once its state is made (allocations counted at malloc).
#include <gtest/gtest.h>

#include <memory>

#include "allocation_counter.hpp"
#include "esm/visual_servo.hpp"
#include "servo_fixture.hpp"

namespace esm {
namespace {

TEST(Allocation, ControlStepsAllocateNothingForAnyLaw) {
  for (Eigen::Index n : {4, 6, 64, 1024}) {
    Eigen::Matrix3Xd points = Eigen::Matrix3Xd::Random(3, n) * 0.2;
    points.row(2).array() += 1.0;
    const PointFeatures desired = project_points(points);
    const PointFeatures current = project_points(testing::pose(0.02, -0.01, 0.05, 0.05, 0.02, 0.4).inverse() * points);
    const PointFeatures conundrum = project_points(testing::pose(0, 0, 0, 0, 0, M_PI).inverse() * points);
    for (const Law<6>& law : laws<6>()) {
      ServoConfig config;
      config.law = &law;
      config.gain.adaptive = true;
      ServoState state(n);
      const long before = testing::allocation_count();
      for (int step = 0; step < 3; ++step) {
        ASSERT_TRUE(commands_motion(servo_step(config, current, desired, state).status)) << law.info.name;
      }
      servo_step(config, conundrum, desired, state);
      EXPECT_EQ(testing::allocation_count() - before, 0) << law.info.name << " with " << n << " points";
    }
  }
}

TEST(Allocation, TheCounterSeesEigenAndOperatorNew) {
  long before = testing::allocation_count();
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_GT(testing::allocation_count() - before, 0);
  before = testing::allocation_count();
  auto boxed = std::make_unique<double>(1.0);
  EXPECT_GT(testing::allocation_count() - before, 0);
  EXPECT_EQ(*boxed + v.sum(), 1.0);
}

}  // namespace
}  // namespace esm
