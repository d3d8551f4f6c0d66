// Collecting hand-eye samples from decoded JOINT_STATE values and target poses: a sample only when
// the arm stands still, one per place, and corrupt flange poses refused.

#include <gtest/gtest.h>

#include "esm/hand_eye_collector.hpp"
#include "esm/se3.hpp"

namespace esm {
namespace {

Eigen::Isometry3d at(double x, double rz = 0.0) {
  Vector6d v;
  v << x, 0.1, 0.5, 0.0, 0.0, rz;
  return pose_from_vector(v);
}

TEST(HandEyeCollector, FlangePoseFollowsJointStateFields) {
  const double position[3] = {0.4, -0.1, 0.6};
  const double half = 0.5 * 1.2;  // 1.2 rad about z
  const double orientation[4] = {std::cos(half), 0.0, 0.0, std::sin(half)};  // w, x, y, z
  const auto T = flange_pose_from_joint_state(position, orientation);
  ASSERT_TRUE(T.has_value());
  EXPECT_TRUE(T->translation().isApprox(Eigen::Vector3d(0.4, -0.1, 0.6)));
  EXPECT_NEAR(pose_to_vector(*T)(5), 1.2, 1e-12);
}

TEST(HandEyeCollector, CorruptFlangePosesAreRefusedWithTheReason) {
  const double position[3] = {0.4, -0.1, 0.6};
  const double not_unit[4] = {1.0, 0.1, 0.0, 0.0};
  std::string problem;
  EXPECT_FALSE(flange_pose_from_joint_state(position, not_unit, &problem).has_value());
  EXPECT_EQ(problem, "flange_orientation is not a unit quaternion");
  const double nan_position[3] = {NAN, 0.0, 0.0};
  const double unit[4] = {1.0, 0.0, 0.0, 0.0};
  EXPECT_FALSE(flange_pose_from_joint_state(nan_position, unit, &problem).has_value());
  EXPECT_EQ(problem, "flange_position is not finite");
}

TEST(HandEyeCollector, RecordsOnlyWhenTheArmHasStoodStillLongEnough) {
  HandEyeCollector collector;  // settle 0.5 s
  // Moving: every 10 ms the flange moves 1 mm.
  for (int k = 0; k <= 100; ++k) collector.add_flange_pose(0.01 * k, at(0.001 * k));
  EXPECT_EQ(collector.add_target_pose(1.0, Eigen::Isometry3d::Identity()), CollectStatus::arm_moving);
  // Stopped at 1.0 s: still moving within the window until 1.5 s.
  for (int k = 1; k <= 40; ++k) collector.add_flange_pose(1.0 + 0.01 * k, at(0.1));
  EXPECT_EQ(collector.add_target_pose(1.4, Eigen::Isometry3d::Identity()), CollectStatus::arm_moving);
  for (int k = 41; k <= 70; ++k) collector.add_flange_pose(1.0 + 0.01 * k, at(0.1));
  EXPECT_EQ(collector.add_target_pose(1.7, Eigen::Isometry3d::Identity()), CollectStatus::recorded);
  ASSERT_EQ(collector.samples().size(), 1u);
  EXPECT_TRUE(collector.samples()[0].T_base_flange.isApprox(at(0.1)));
}

TEST(HandEyeCollector, OneSamplePerPlaceAndNoneWithoutARecentFlangePose) {
  HandEyeCollector collector;
  for (int k = 0; k <= 60; ++k) collector.add_flange_pose(0.01 * k, at(0.2));
  EXPECT_EQ(collector.add_target_pose(0.6, Eigen::Isometry3d::Identity()), CollectStatus::recorded);
  EXPECT_EQ(collector.add_target_pose(0.6, Eigen::Isometry3d::Identity()), CollectStatus::same_place);
  // The flange poses stop coming: the image is 0.3 s newer than the last one.
  EXPECT_EQ(collector.add_target_pose(0.9, Eigen::Isometry3d::Identity()), CollectStatus::no_flange_pose);
  // Moved by 5 deg and settled: a second sample.
  for (int k = 100; k <= 160; ++k) collector.add_flange_pose(0.01 * k, at(0.2, 0.0873));
  EXPECT_EQ(collector.add_target_pose(1.6, Eigen::Isometry3d::Identity()), CollectStatus::recorded);
  EXPECT_EQ(collector.samples().size(), 2u);
}

TEST(HandEyeCollector, BadOptionsAreRefused) {
  HandEyeCollectorOptions options;
  options.settle_s = 0.0;
  EXPECT_THROW(HandEyeCollector{options}, std::invalid_argument);
}

}  // namespace
}  // namespace esm
