#pragma once
// A robot file (sim/robots/*.yaml, read with cv::FileStorage): the arm's DH table, where its base
// stands in the world, where the camera sits on its flange, and its limits. Validated once on load:
// a bad value throws std::invalid_argument naming the key.

#include <string>

#include <Eigen/Geometry>

#include "esm/arm_kinematics.hpp"

namespace esm {

struct RobotModel {
  std::string name = "ur5e";
  DhTable dh = ur5e_dh();
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d eMc = Eigen::Isometry3d::Identity();  // T_flange_camera
  JointVector joint_min = JointVector::Constant(-2.0 * M_PI);  // rad
  JointVector joint_max = JointVector::Constant(2.0 * M_PI);   // rad
  JointVector velocity_limit = JointVector::Constant(M_PI);    // rad/s
  JointVector acceleration_limit = JointVector::Constant(4.0);  // rad/s^2
  double limit_margin = 0.1;        // rad: inside it a joint moving towards its limit slows down
  double singularity_slow = 17.0;   // condition number of J from which motion towards a singularity slows
  double singularity_stop = 30.0;   // condition number at which it stops
  double damping = 0.05;            // lambda of the damped least-squares inverse, at the stop threshold
  JointVector start_joints = (JointVector() << 0.0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0.0).finished();
};

// Throws std::invalid_argument naming the first bad field.
void validate(const RobotModel& robot);

// Reads and validates a robot file; keys not in the file keep RobotModel's defaults except
// T_world_base and eMc, which every robot file must give. Throws std::invalid_argument.
RobotModel load_robot(const std::string& path);

// The robot file shipped as share/esmservo/robots/<name>.yaml beside the binaries.
std::string default_robot_path(const std::string& name = "ur5e");

}  // namespace esm
