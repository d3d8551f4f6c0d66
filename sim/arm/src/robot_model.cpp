#include "esm/robot_model.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "esm/data_files.hpp"
#include "esm/yaml_file.hpp"

namespace esm {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

std::vector<double> numbers(const cv::FileNode& node, const std::string& key, std::size_t count) {
  std::vector<double> values;
  require(node.isSeq(), key + ": expected a list of " + std::to_string(count) + " numbers");
  for (const cv::FileNode& item : node) {
    require(item.isReal() || item.isInt(), key + ": every entry must be a number");
    values.push_back(static_cast<double>(item));
  }
  require(values.size() == count, key + ": expected " + std::to_string(count) + " numbers, got " + std::to_string(values.size()));
  for (double v : values) require(std::isfinite(v), key + ": every entry must be finite");
  return values;
}

JointVector joints(const cv::FileNode& node, const std::string& key) {
  const std::vector<double> v = numbers(node, key, kArmJoints);
  return Eigen::Map<const JointVector>(v.data());
}

Eigen::Isometry3d pose(const cv::FileNode& node, const std::string& key) {
  const std::vector<double> v = numbers(node, key, 6);
  return pose_from_vector(Eigen::Map<const Vector6d>(v.data()));
}

void read_number(const cv::FileNode& root, const char* key, double& value) {
  const cv::FileNode node = root[key];
  if (node.empty()) return;
  require(node.isReal() || node.isInt(), std::string(key) + ": expected a number");
  value = static_cast<double>(node);
}

}  // namespace

void validate(const RobotModel& r) {
  for (int i = 0; i < kArmJoints; ++i) {
    const std::string joint = " of joint " + std::to_string(i);
    require(r.joint_min(i) < r.joint_max(i), "joint_min must be below joint_max" + joint);
    require(r.velocity_limit(i) > 0.0 && std::isfinite(r.velocity_limit(i)), "velocity_limit must be positive" + joint);
    require(r.acceleration_limit(i) > 0.0 && std::isfinite(r.acceleration_limit(i)),
            "acceleration_limit must be positive" + joint);
    require(r.start_joints(i) >= r.joint_min(i) && r.start_joints(i) <= r.joint_max(i),
            "start_joints must lie within the joint limits" + joint);
  }
  require(r.limit_margin > 0.0 && r.limit_margin < 1.0, "limit_margin must be in (0, 1) rad");
  require(r.singularity_slow > 1.0 && r.singularity_stop > r.singularity_slow,
          "need 1 < singularity_slow < singularity_stop");
  require(r.damping >= 0.0 && r.damping < 1.0, "damping must be in [0, 1)");
}

RobotModel load_robot(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs = open_yaml_file(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("robot file '" + path + "': " + e.what());
  }
  RobotModel r;
  const cv::FileNode root = fs.root();
  require(root.isMap(), "robot file '" + path + "': expected a map of keys");
  try {
    if (!root["name"].empty()) r.name = static_cast<std::string>(root["name"]);
    if (!root["dh_a"].empty() || !root["dh_alpha"].empty() || !root["dh_d"].empty()) {
      const JointVector a = joints(root["dh_a"], "dh_a"), alpha = joints(root["dh_alpha"], "dh_alpha"),
                        d = joints(root["dh_d"], "dh_d");
      for (int i = 0; i < kArmJoints; ++i) r.dh[static_cast<std::size_t>(i)] = DhRow{a(i), alpha(i), d(i)};
    }
    r.T_world_base = pose(root["T_world_base"], "T_world_base");
    r.eMc = pose(root["eMc"], "eMc");
    if (!root["joint_min"].empty()) r.joint_min = joints(root["joint_min"], "joint_min");
    if (!root["joint_max"].empty()) r.joint_max = joints(root["joint_max"], "joint_max");
    if (!root["velocity_limit"].empty()) r.velocity_limit = joints(root["velocity_limit"], "velocity_limit");
    if (!root["acceleration_limit"].empty()) r.acceleration_limit = joints(root["acceleration_limit"], "acceleration_limit");
    if (!root["start_joints"].empty()) r.start_joints = joints(root["start_joints"], "start_joints");
    read_number(root, "limit_margin", r.limit_margin);
    read_number(root, "singularity_slow", r.singularity_slow);
    read_number(root, "singularity_stop", r.singularity_stop);
    read_number(root, "damping", r.damping);
    validate(r);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("robot file '" + path + "': " + e.what());
  } catch (const cv::Exception& e) {  // a node of the wrong kind (found by fuzz_robot_file)
    throw std::invalid_argument("robot file '" + path + "': not a robot file: " + e.what());
  }
  return r;
}

std::string default_robot_path(const std::string& name) { return data_file("robots/" + name + ".yaml").string(); }

}  // namespace esm
