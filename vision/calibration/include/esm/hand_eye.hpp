#pragma once
// Hand-eye calibration of a camera on a robot's flange (eye-in-hand): eMc = T_flange_camera, from
// pairs of poses taken with the arm standing still at N places around a fixed target.
//
//                 T_base_flange (robot: forward kinematics)
//        base  ----------------------------->  flange
//          |                                     |
//          | T_base_target                       | eMc = T_flange_camera   (the unknown X)
//          | (fixed: the target does not move)   v
//        target <-----------------------------  camera
//                 T_camera_target (vision: the target's pose in the image)
//
//   T_base_target = T_base_flange_i * eMc * T_camera_target_i   for every sample i.
//   A point p_c in the camera frame is p_f = eMc * p_c in the flange frame.
//
// Between samples i and j the flange moves by A = T_base_flange_i^-1 T_base_flange_j and the camera
// by B = T_camera_target_i T_camera_target_j^-1, and A X = X B with X = eMc. cv::calibrateHandEye
// solves that with five methods; each is reported with two residuals:
//  - AX = XB consistency over all pairs i < j: E = (A X)^-1 (X B), its rotation angle (deg) and
//    translation (mm), RMS over the pairs;
//  - the spread of T_base_target over the samples (it should be one pose): RMS distance (mm) and
//    angle (deg) of each sample's T_base_target from their mean.
// Rotation about a single axis leaves the translation of X along that axis undetermined: the
// solver says so (rotation_spread below) instead of returning a silently wrong answer.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace esm {

struct HandEyeSample {
  Eigen::Isometry3d T_base_flange = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_camera_target = Eigen::Isometry3d::Identity();
};

enum class HandEyeMethod { tsai, park, horaud, andreff, daniilidis };
inline constexpr HandEyeMethod kHandEyeMethods[] = {HandEyeMethod::tsai, HandEyeMethod::park, HandEyeMethod::horaud,
                                                    HandEyeMethod::andreff, HandEyeMethod::daniilidis};
std::string_view describe(HandEyeMethod method);

struct HandEyeResiduals {
  double pair_rotation_deg = 0.0;     // AX = XB, RMS over pairs
  double pair_translation_mm = 0.0;
  double target_rotation_deg = 0.0;   // spread of T_base_target, RMS over samples
  double target_translation_mm = 0.0;
};

// The residuals of a candidate eMc on these samples (definitions above).
HandEyeResiduals hand_eye_residuals(const std::vector<HandEyeSample>& samples, const Eigen::Isometry3d& T_flange_camera);

struct HandEyeSolution {
  HandEyeMethod method = HandEyeMethod::tsai;
  Eigen::Isometry3d T_flange_camera = Eigen::Isometry3d::Identity();
  HandEyeResiduals residuals;
};

struct HandEyeOptions {
  // Below this RMS rotation (deg) about the second-best-covered axis, eMc is poorly determined.
  double min_rotation_spread_deg = 5.0;
};

struct HandEyeReport {
  std::vector<HandEyeSolution> solutions;  // one per method, kHandEyeMethods' order
  std::size_t best = 0;                    // the smallest target_translation_mm
  // How much the flange rotated between samples: the RMS rotation (deg) about the best- and the
  // second-best-covered axes (square roots of the two largest eigenvalues of the mean r r^T over
  // all pairs, r the rotation vector of A). Two axes must be covered.
  double rotation_spread_deg[2] = {0.0, 0.0};
  // The best method's uncertainty, by the jackknife: solved again with each sample left out, the
  // spread of those answers scaled by (n - 1) / n. One standard deviation of eMc's translation along
  // each flange axis (mm) and of its rotation (deg); 0 with fewer than 4 samples.
  Eigen::Vector3d translation_stddev_mm = Eigen::Vector3d::Zero();
  double rotation_stddev_deg = 0.0;
  std::vector<std::string> warnings;

  const HandEyeSolution& best_solution() const { return solutions[best]; }
};

// Throws std::invalid_argument: fewer than 3 samples (the message says 3 are needed), a pose that is
// not a rigid transform (non-finite, or a rotation that is not orthonormal), or no method solving.
// A method that fails on degenerate samples gets NaN, infinite residuals and a warning.
HandEyeReport solve_hand_eye(const std::vector<HandEyeSample>& samples, const HandEyeOptions& options = {});

}  // namespace esm
