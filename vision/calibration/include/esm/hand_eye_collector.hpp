#pragma once
// Collecting hand-eye samples from a running (or logged) system: the flange pose from the arm's
// JOINT_STATE (joint_state_t: flange_position[3] in metres and flange_orientation[4], a unit
// quaternion w, x, y, z, together T_base_flange) and the target's pose from the vision.
//
// A sample is taken only when the arm stands still, so that the image and the flange pose belong to
// the same place whatever their latencies: every flange pose received in the last settle_s must agree
// within the tolerances, and the arm must have moved on since the last sample. Times are the
// receiver's own monotonic clock (seconds): senders' clocks are never compared.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "esm/hand_eye.hpp"

namespace esm {

// T_base_flange from joint_state_t's fields. nullopt, with the reason in problem, when a value is not
// finite or the quaternion's norm is not within 1e-3 of 1 (a hostile or corrupt message).
std::optional<Eigen::Isometry3d> flange_pose_from_joint_state(const double (&flange_position)[3],
                                                              const double (&flange_orientation_wxyz)[4],
                                                              std::string* problem = nullptr);

struct HandEyeCollectorOptions {
  double settle_s = 0.5;             // the arm must have been still this long
  double still_translation_m = 2e-4; // flange poses in the settle window agree within this
  double still_rotation_deg = 0.05;
  double max_flange_age_s = 0.1;     // the newest flange pose must be this recent at the image
  double min_motion_translation_m = 0.01;  // since the last sample, one of these must be exceeded
  double min_motion_rotation_deg = 2.0;
};

// Throws std::invalid_argument naming the first bad option.
void validate(const HandEyeCollectorOptions& options);

enum class CollectStatus {
  recorded,        // a new sample
  arm_moving,      // flange poses in the settle window disagree, or too few seconds of them
  no_flange_pose,  // none yet, or the newest is older than max_flange_age_s
  same_place,      // the arm has not moved since the last sample
};
std::string_view describe(CollectStatus status);

class HandEyeCollector {
 public:
  explicit HandEyeCollector(const HandEyeCollectorOptions& options = {});

  // A flange pose received at time_s (monotonic, s). Older poses than the settle window are dropped.
  void add_flange_pose(double time_s, const Eigen::Isometry3d& T_base_flange);
  // A target pose from an image received at time_s: records a sample when the arm stands still.
  CollectStatus add_target_pose(double time_s, const Eigen::Isometry3d& T_camera_target);

  const std::vector<HandEyeSample>& samples() const { return samples_; }

 private:
  struct Stamped {
    double time_s;
    Eigen::Isometry3d T;
  };
  HandEyeCollectorOptions options_;
  std::deque<Stamped> flange_;
  std::vector<HandEyeSample> samples_;
};

}  // namespace esm
