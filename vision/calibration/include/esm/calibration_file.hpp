#pragma once
// The calibration file the rest of esmservo reads (load_camera_calibration, a scene's
// `camera: { calibration: FILE }`, --camera): OpenCV's calibration sample's keys camera_matrix,
// distortion_coefficients, image_width and image_height, plus what says how far to trust them:
//   rms_reprojection_error (px), per_view_reprojection_errors (px, with view_names), the standard
//   deviations camera_matrix_std_deviations [fx, fy, cx, cy] (px) and distortion_std_deviations,
//   distortion_model, flags (cv::CALIB_*), rejected_views and warnings.

#include <functional>
#include <string>

#include "esm/camera_calibrator.hpp"

namespace esm {

// Writes a temporary file beside path, reads it back with load_camera_calibration, and only then
// renames it onto path: a failed write never leaves a wrong or half-written file. Throws
// std::runtime_error naming the file.
void write_calibration_file(const std::string& path, const CameraCalibrationResult& result);

// Writes text to path by the same temporary-file-and-rename route, after check(temporary path)
// returned without throwing. Throws std::runtime_error naming the file.
void write_file_atomically(const std::string& path, const std::string& text,
                           const std::function<void(const std::string&)>& check);

}  // namespace esm
