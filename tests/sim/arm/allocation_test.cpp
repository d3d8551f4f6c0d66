// A tick of the arm (kinematics, damped inverse, limits) allocates nothing (counted at malloc).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "esm/arm_motion.hpp"

namespace esm {
namespace {

TEST(ArmAllocation, ArmTicksAllocateNothingAlsoNearLimitsAndSingularities) {
  RobotModel robot = load_robot(default_robot_path());
  robot.joint_max(5) = 0.3;
  JointVector start = robot.start_joints;
  start(4) = -0.3;  // close to the wrist singularity, so the probe runs too
  ArmMotion arm(robot, start);
  const Twist xi = (Twist() << 0.05, 0.02, -0.03, 0.1, 0.2, 0.8).finished();
  const long before = testing::allocation_count();
  for (int i = 0; i < 2000; ++i) arm.step(i < 1500 ? xi : Twist::Zero(), 1e-3);
  EXPECT_EQ(testing::allocation_count() - before, 0);
  EXPECT_NE(arm.last_tick().condition_number, 1.0);
}

}  // namespace
}  // namespace esm
