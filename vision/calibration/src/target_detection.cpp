#include "esm/target_detection.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "esm/grey_image.hpp"

namespace esm {

void validate(const TargetDetectionOptions& options) {
  if (options.min_tags < 1) throw std::invalid_argument("target detection: min_tags must be >= 1");
  validate(options.apriltag);
}

TargetDetector::TargetDetector(CalibrationTarget target, const TargetDetectionOptions& options)
    : target_(std::move(target)), options_(options), apriltag_([&] {
        validate(options);
        AprilTagOptions apriltag = options.apriltag;
        if (const auto* grid = std::get_if<AprilGrid>(&target_)) apriltag.family = grid->family;
        return apriltag;
      }()) {
  validate(target_);
}

TargetView TargetDetector::detect(const cv::Mat& image, const std::string& name) {
  TargetView view;
  view.name = name;
  view.image_size = image.size();
  if (image.empty()) {
    view.problem = "empty or unreadable image";
    return view;
  }
  // AprilTag 3.3 crashes on 2 x 2 images and asserts a side < 32768 (docs/dependencies.md); the
  // image messages stop at 16384 px a side, and no target fits in fewer than 16.
  if (image.cols < 16 || image.rows < 16 || image.cols > 16384 || image.rows > 16384) {
    view.problem = "image of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                   " pixels: outside 16-16384 on a side";
    return view;
  }
  GreyImage grey = to_grey8(image);
  if (grey.grey.empty()) {
    view.problem = grey.problem;
    return view;
  }
  if (std::holds_alternative<Chessboard>(target_)) return detect_chessboard(grey.grey, std::move(view));
  return detect_aprilgrid(grey.grey, std::move(view));
}

namespace {

double grey_at(const cv::Mat& grey, const cv::Point2f& p) {
  cv::Mat patch;
  cv::getRectSubPix(grey, cv::Size(3, 3), p, patch, CV_32F);
  return cv::mean(patch)[0];
}

// The detectors may report the corners starting from either end of the board. The target frame
// (calibration_target.hpp) starts at the corner whose outward diagonal square is black (square (0, 0)),
// its neighbour along the first row being white: from the far end, the two colours swap. This fixes
// boards whose opposite corner squares differ (one odd and one even number of squares: 9 x 6 inner
// corners, 10 x 7 squares); any other board looks the same turned half-way round, and stays ambiguous.
bool is_turned_half_way(const cv::Mat& grey, const std::vector<cv::Point2f>& corners, int cols) {
  const cv::Point2f p0 = corners[0], along = corners[1] - p0, down = corners[static_cast<std::size_t>(cols)] - p0;
  const cv::Point2f diagonal = p0 - 0.5f * along - 0.5f * down;
  const cv::Point2f neighbour = p0 + 0.5f * along - 0.5f * down;
  const cv::Rect inside(2, 2, grey.cols - 4, grey.rows - 4);
  if (!inside.contains(diagonal) || !inside.contains(neighbour)) return false;
  return grey_at(grey, diagonal) > grey_at(grey, neighbour);
}

}  // namespace

TargetView TargetDetector::detect_chessboard(const cv::Mat& grey, TargetView view) const {
  const Chessboard& board = std::get<Chessboard>(target_);
  const cv::Size pattern(board.cols, board.rows);
  std::vector<cv::Point2f> corners;
  bool found = false;
  if (options_.chessboard == ChessboardDetector::sector_based) {
    found = cv::findChessboardCornersSB(grey, pattern, corners,
                                        cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  } else {
    // OpenCV 4.6's samples/cpp/calibration.cpp, flags and refinement alike.
    found = cv::findChessboardCorners(
        grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (found) {
      cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001));
    }
  }
  if (!found) {
    view.problem = "no " + std::to_string(board.cols) + "x" + std::to_string(board.rows) + " chessboard found";
    return view;
  }
  if (is_turned_half_way(grey, corners, board.cols)) std::reverse(corners.begin(), corners.end());
  view.object_points = chessboard_corners(board);
  view.image_points = corners;
  return view;
}

namespace {

// Whether the tag's white border (one cell wide around the black square) lies inside the image with
// a pixel to spare: a quad cut by the image's edge has wrong corners, off by up to a pixel on rendered
// images. The border is extrapolated from the corners, 10/8 of the way out from the centre for
// tag36h11 (an approximation under perspective, good to a fraction of a cell).
bool white_border_inside(const TagDetection& d, cv::Size size) {
  for (const Eigen::Vector2d& corner : d.corners_px) {
    const Eigen::Vector2d outer = d.centre_px + 1.25 * (corner - d.centre_px);
    if (outer.x() < 1.0 || outer.y() < 1.0 || outer.x() > size.width - 2.0 || outer.y() > size.height - 2.0) {
      return false;
    }
  }
  return true;
}

}  // namespace

TargetView TargetDetector::detect_aprilgrid(const cv::Mat& grey, TargetView view) {
  const AprilGrid& grid = std::get<AprilGrid>(target_);
  std::map<int, const GridTag*> by_id;
  for (const GridTag& t : grid.tags) by_id[t.id] = &t;
  const std::vector<TagDetection> detections = apriltag_.detect(grey);
  std::map<int, int> count;
  for (const TagDetection& d : detections) ++count[d.id];
  for (const auto& [id, n] : count) {
    if (!by_id.count(id)) {
      view.notes.push_back("tag id " + std::to_string(id) + " is not in the grid: ignored");
    } else if (n > 1) {
      view.notes.push_back("tag id " + std::to_string(id) + " seen " + std::to_string(n) + " times: all dropped");
    }
  }
  int cut = 0;
  for (const TagDetection& d : detections) {
    const auto it = by_id.find(d.id);
    if (it == by_id.end() || count[d.id] != 1) continue;
    if (!white_border_inside(d, grey.size())) {
      ++cut;
      continue;
    }
    const std::array<Eigen::Vector3d, 4> object = grid_tag_corners(*it->second);
    for (int k = 0; k < 4; ++k) {
      view.object_points.emplace_back(static_cast<float>(object[k].x()), static_cast<float>(object[k].y()), 0.0f);
      view.image_points.emplace_back(static_cast<float>(d.corners_px[k].x()), static_cast<float>(d.corners_px[k].y()));
    }
    view.tag_ids.push_back(d.id);
  }
  if (cut > 0) {
    view.notes.push_back(std::to_string(cut) + " tag" + (cut == 1 ? "" : "s") +
                         " touching the image's edge dropped (their corners would be clipped)");
  }
  if (static_cast<int>(view.tag_ids.size()) < options_.min_tags) {
    view.problem = std::to_string(view.tag_ids.size()) + " grid tag" + (view.tag_ids.size() == 1 ? "" : "s") +
                   " found, " + std::to_string(options_.min_tags) + " needed";
  }
  return view;
}

std::optional<TargetPose> estimate_target_pose(const TargetView& view, const CameraCalibration& camera) {
  if (!view.usable() || view.object_points.size() < 4) return std::nullopt;
  const PinholeCamera& c = camera.pinhole;
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(view.object_points, view.image_points, K, camera.distortion, rvec, tvec, false,
                    cv::SOLVEPNP_ITERATIVE)) {
    return std::nullopt;
  }
  cv::solvePnPRefineLM(view.object_points, view.image_points, K, camera.distortion, rvec, tvec);
  std::vector<cv::Point2f> reprojected;
  cv::projectPoints(view.object_points, rvec, tvec, K, camera.distortion, reprojected);
  double squared = 0.0;
  for (std::size_t i = 0; i < reprojected.size(); ++i) {
    const cv::Point2f e = reprojected[i] - view.image_points[i];
    squared += e.dot(e);
  }
  TargetPose pose;
  Vector6d v;
  v << tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2), rvec.at<double>(0), rvec.at<double>(1),
      rvec.at<double>(2);
  pose.T_camera_target = pose_from_vector(v);
  pose.rms_px = std::sqrt(squared / static_cast<double>(reprojected.size()));
  if (!std::isfinite(pose.rms_px) || !(pose.T_camera_target.translation().z() > 0.0)) return std::nullopt;
  return pose;
}

cv::Mat draw_target_view(const cv::Mat& image, const TargetView& view) {
  cv::Mat out;
  const GreyImage grey = to_grey8(image);
  if (grey.grey.empty()) return out;
  cv::cvtColor(grey.grey, out, cv::COLOR_GRAY2BGR);
  constexpr int shift = 4;
  constexpr double scale = 1 << shift;
  for (std::size_t i = 0; i < view.image_points.size(); ++i) {
    const cv::Point2f& p = view.image_points[i];
    const cv::Point at(cvRound(p.x * scale), cvRound(p.y * scale));
    cv::circle(out, at, 3 << shift, i == 0 ? cv::Scalar(255, 0, 0) : cv::Scalar(0, 200, 0), 1, cv::LINE_AA, shift);
  }
  const std::string caption = view.usable()
                                  ? view.name + ": " + std::to_string(view.image_points.size()) + " points"
                                  : view.name + ": " + view.problem;
  cv::putText(out, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              view.usable() ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  return out;
}

}  // namespace esm
