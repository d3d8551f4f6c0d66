#pragma once
// The files of hand-eye calibration.
//
// Samples (CSV): '#' lines are comments; one header line, then one sample per line, 12 numbers:
//   base_flange_tx,base_flange_ty,base_flange_tz,base_flange_rx,base_flange_ry,base_flange_rz,
//   camera_target_tx,camera_target_ty,camera_target_tz,camera_target_rx,camera_target_ry,camera_target_rz
// each pose as se3.hpp's 6-vector: translation (m), then rotation vector (rad). T_base_flange from the
// robot, T_camera_target from the vision (hand_eye.hpp's diagram).
//
// Robot file (YAML, cv::FileStorage): eMc = T_flange_camera as `eMc: [tx, ty, tz, rx, ry, rz]`
// (m, rad). Rewriting it replaces only that key, keeping every other key, comment and line as it was.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "esm/hand_eye.hpp"

namespace esm {

std::string format_hand_eye_samples(const std::vector<HandEyeSample>& samples);
// Throws std::invalid_argument naming the line and the problem.
std::vector<HandEyeSample> parse_hand_eye_samples(const std::string& text);
std::vector<HandEyeSample> load_hand_eye_samples(const std::string& path);
// Atomically (calibration_file.hpp); throws std::runtime_error.
void write_hand_eye_samples(const std::string& path, const std::vector<HandEyeSample>& samples);

// The robot file's text with eMc set (replaced where it was, appended otherwise). Throws
// std::invalid_argument when the text's eMc entry cannot be delimited.
std::string with_eMc(const std::string& robot_file_text, const Eigen::Isometry3d& T_flange_camera);

// Reads in_path (none: an empty file), sets eMc, checks that the result parses, holds the same keys
// and reads eMc back, then writes out_path atomically. Throws std::runtime_error otherwise.
void write_robot_file(const std::string& in_path, const std::string& out_path, const Eigen::Isometry3d& T_flange_camera);

// eMc from a robot file; throws std::runtime_error naming the file and the problem.
Eigen::Isometry3d load_eMc(const std::string& path);

}  // namespace esm
