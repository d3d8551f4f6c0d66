#pragma once
// esm-handeye collect --log: hand-eye samples from an LCM log of the running system, its JOINT_STATE
// (the arm's flange pose) and IMAGE (the camera) channels. Both are stamped with the logger's receive
// time, one clock, which HandEyeCollector needs; a sample is taken where the arm stood still.

#include <string>
#include <vector>

#include "esm/calibration_target.hpp"
#include "esm/camera_calibration.hpp"
#include "esm/hand_eye_collector.hpp"

namespace esm {

struct LogCollection {
  std::vector<HandEyeSample> samples;
  long flange_poses = 0, images = 0;
  long refused_joint_states = 0, refused_images = 0;  // did not decode, or failed their checks
  long no_target = 0;                                 // images without a usable target pose
  long arm_moving = 0, same_place = 0, no_flange_pose = 0;
  std::string log_end;  // how the log ended (complete, truncated or damaged, and where)
};

// Throws std::runtime_error when the log cannot be read.
LogCollection collect_from_log(const std::string& path, const std::string& joint_state_channel,
                               const std::string& image_channel, const CameraCalibration& camera,
                               const CalibrationTarget& target, const HandEyeCollectorOptions& options);

}  // namespace esm
