// The shipped robot file loads, puts the camera where the scene expects it, and bad files are refused
// with the key named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "esm/robot_model.hpp"

namespace esm {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << "%YAML:1.0\n---\n" << text;
  return path.string();
}

TEST(RobotModel, TheShippedUr5eFilePutsTheCameraAtTheDesiredPoseAtHome) {
  const RobotModel robot = load_robot(default_robot_path());
  EXPECT_EQ(robot.name, "ur5e");
  EXPECT_NEAR(robot.velocity_limit(3), M_PI, 1e-12);
  const ArmKinematics arm(robot.dh);
  const Eigen::Isometry3d T_world_camera = robot.T_world_base * arm.forward(robot.start_joints) * robot.eMc;
  const Vector6d pose = pose_to_vector(T_world_camera);
  EXPECT_LT((pose - (Vector6d() << 0, 0, -1, 0, 0, 0).finished()).norm(), 1e-9) << pose.transpose();
}

TEST(RobotModel, AFileWithoutTheHandEyeTransformIsRefusedByName) {
  const std::string path = write_file("esm_robot_no_emc.yaml", "T_world_base: [0, 0, 0, 0, 0, 0]\n");
  try {
    load_robot(path);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eMc"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, LimitsThatContradictThemselvesAreRefused) {
  const std::string path = write_file("esm_robot_bad_limits.yaml",
                                      "T_world_base: [0, 0, 0, 0, 0, 0]\neMc: [0, 0, 0, 0, 0, 0]\n"
                                      "joint_min: [0, 0, 0, 0, 0, 1]\njoint_max: [1, 1, 1, 1, 1, 0.5]\n"
                                      "start_joints: [0.5, 0.5, 0.5, 0.5, 0.5, 0.7]\n");
  EXPECT_THROW(load_robot(path), std::invalid_argument);
  const std::string short_list = write_file("esm_robot_short.yaml",
                                            "T_world_base: [0, 0, 0]\neMc: [0, 0, 0, 0, 0, 0]\n");
  EXPECT_THROW(load_robot(short_list), std::invalid_argument);
}

}  // namespace
}  // namespace esm
