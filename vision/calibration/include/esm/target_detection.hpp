#pragma once
// Finding a calibration target in an image: the target's points (target frame, calibration_target.hpp)
// matched with their pixels (camera.hpp: pixel centres at integer coordinates, as OpenCV's).
//
// A chessboard is found whole or not at all. An AprilGrid counts when enough of its tags are seen:
// each tag contributes its four corners, so partial views and occlusions still help.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "esm/apriltag_detector.hpp"
#include "esm/calibration_target.hpp"

namespace esm {

// On OpenCV's 13 sample photos the two give focal lengths 0.9 % apart; on ray-cast views with a known
// camera classic's corners were nearer the truth (0.08 px RMS against 0.13 px; docs/calibration.md).
// Classic is the default: that, and it reproduces OpenCV's calibration sample exactly.
enum class ChessboardDetector {
  classic,       // cv::findChessboardCorners + cv::cornerSubPix, as OpenCV's calibration sample does
  sector_based,  // cv::findChessboardCornersSB (EXHAUSTIVE | ACCURACY): lower RMS on the real photos
};

struct TargetDetectionOptions {
  ChessboardDetector chessboard = ChessboardDetector::classic;
  int min_tags = 2;  // AprilGrid tags a view needs to count
  AprilTagOptions apriltag;
};

// Throws std::invalid_argument naming the first bad option.
void validate(const TargetDetectionOptions& options);

struct TargetView {
  std::string name;
  cv::Size image_size;
  std::vector<cv::Point3f> object_points;  // target frame, metres
  std::vector<cv::Point2f> image_points;   // pixels
  std::vector<int> tag_ids;                // AprilGrid: the ids seen, sorted; empty for a chessboard
  std::string problem;                     // why the view does not count; empty when it does
  std::vector<std::string> notes;          // what was dropped on the way (unknown ids...)

  bool usable() const { return problem.empty(); }
};

// Not thread-safe (one AprilTag detector inside): one per thread.
class TargetDetector {
 public:
  // Throws std::invalid_argument on a bad target or bad options.
  TargetDetector(CalibrationTarget target, const TargetDetectionOptions& options = {});

  // Any image to_grey8 takes; an unreadable or empty one gives a view with its problem set.
  TargetView detect(const cv::Mat& image, const std::string& name);

  const CalibrationTarget& target() const { return target_; }

 private:
  TargetView detect_chessboard(const cv::Mat& grey, TargetView view) const;
  TargetView detect_aprilgrid(const cv::Mat& grey, TargetView view);

  CalibrationTarget target_;
  TargetDetectionOptions options_;
  AprilTagDetector apriltag_;
};

// The target's pose in the camera from one view (cv::solvePnP over all its points, distortion
// included, refined by Levenberg-Marquardt), with the RMS reprojection error in pixels.
struct TargetPose {
  Eigen::Isometry3d T_camera_target = Eigen::Isometry3d::Identity();
  double rms_px = 0.0;
};
std::optional<TargetPose> estimate_target_pose(const TargetView& view, const CameraCalibration& camera);

// The corners drawn on a colour copy of the image (green: found; the view's problem written in red).
cv::Mat draw_target_view(const cv::Mat& image, const TargetView& view);

}  // namespace esm
