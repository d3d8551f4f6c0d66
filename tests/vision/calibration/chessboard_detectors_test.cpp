// The two chessboard detectors against a known truth: views of a 9 x 6 board ray-cast with a camera like
// the one of OpenCV's sample photos (strong barrel distortion), their corners against cv::projectPoints,
// then calibrated. On the real photos the detectors' focal lengths differ by 0.9 %; this says which of
// them lands nearer the truth on images whose truth is known.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <opencv2/calib3d.hpp>

#include "calibration_test_support.hpp"
#include "esm/camera_calibrator.hpp"

namespace esm {
namespace {

CameraCalibration photo_camera() {
  CameraCalibration camera;
  camera.pinhole = {534.0, 534.0, 342.0, 234.0, 640, 480};
  camera.distortion = {-0.29, 0.10, 0.0, 0.0, 0.0};
  return camera;
}

// k x k samples per pixel, each white or black as the board square its ray meets (grey 230 / 25, the
// paper around the board 200), averaged, plus noise.
cv::Mat raycast_board(const Chessboard& board, const CameraCalibration& camera, const Eigen::Isometry3d& T_board_camera,
                      double noise, std::mt19937& rng) {
  const PinholeCamera& c = camera.pinhole;
  const int k = 3;
  std::vector<cv::Point2d> samples;
  samples.reserve(static_cast<std::size_t>(c.width) * c.height * k * k);
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      for (int j = 0; j < k; ++j) {
        for (int i = 0; i < k; ++i) samples.emplace_back(u + (i + 0.5) / k - 0.5, v + (j + 0.5) / k - 0.5);
      }
    }
  }
  std::vector<cv::Point2d> rays;
  cv::undistortPoints(samples, rays, cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1), camera.distortion,
                      cv::noArray(), cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-10));
  cv::Mat image(c.height, c.width, CV_64F, cv::Scalar(0));
  const Eigen::Vector3d origin = T_board_camera.translation();
  const double s = board.square;
  std::normal_distribution<double> grain(0.0, noise);
  for (std::size_t n = 0; n < rays.size(); ++n) {
    const Eigen::Vector3d e = T_board_camera.linear() * Eigen::Vector3d(rays[n].x, rays[n].y, 1.0);
    const double t = -origin.z() / e.z();
    double level = 200.0;
    if (t > 0.0) {
      const Eigen::Vector3d q = origin + t * e;
      const int i = static_cast<int>(std::floor(q.x() / s)) + 1, j = static_cast<int>(std::floor(q.y() / s)) + 1;
      if (i >= 0 && i <= board.cols && j >= 0 && j <= board.rows) level = (i + j) % 2 == 0 ? 25.0 : 230.0;
    }
    const std::size_t pixel = n / (k * k);
    image.at<double>(static_cast<int>(pixel / c.width), static_cast<int>(pixel % c.width)) += level / (k * k);
  }
  for (auto it = image.begin<double>(); it != image.end<double>(); ++it) *it += grain(rng);
  cv::Mat out;
  image.convertTo(out, CV_8U);
  return out;
}

// Measured: classic corners 0.080 px RMS from the truth, fx 0.036 % and fy 0.016 % off; sector based
// 0.126 px, 0.077 % and 0.127 %.
TEST(ChessboardDetectors, OnRayCastViewsBothFindTheFocalLengthWithinAThirdOfAPercent) {
  const Chessboard board{9, 6, 0.025};
  const CameraCalibration truth = photo_camera();
  std::mt19937 rng(13);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const Eigen::Vector3d centre(4 * board.square, 2.5 * board.square, 0.0);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 14; ++i) {
    const double pan = 0.1 + 0.08 * (i % 3), corner = (i % 4) * std::numbers::pi / 2 + std::numbers::pi / 4;
    poses.push_back(test::view_pose(centre, uniform(0.35, 0.5), uniform(15.0, 40.0) * std::numbers::pi / 180.0,
                                    uniform(0.0, 2 * std::numbers::pi), uniform(-0.3, 0.3), pan * std::cos(corner),
                                    pan * std::sin(corner)));
  }
  std::vector<cv::Mat> images;
  for (const Eigen::Isometry3d& T : poses) images.push_back(raycast_board(board, truth, T, 1.0, rng));
  for (ChessboardDetector kind : {ChessboardDetector::classic, ChessboardDetector::sector_based}) {
    TargetDetectionOptions options;
    options.chessboard = kind;
    TargetDetector detector(board, options);
    std::vector<TargetView> views;
    double squared = 0.0;
    std::size_t corners = 0;
    for (std::size_t v = 0; v < images.size(); ++v) {
      views.push_back(detector.detect(images[v], "view " + std::to_string(v)));
      if (!views.back().usable()) continue;
      const Vector6d pose = pose_to_vector(poses[v].inverse());
      std::vector<cv::Point2f> truth_px;
      const PinholeCamera& c = truth.pinhole;
      cv::projectPoints(views.back().object_points, cv::Vec3d(pose(3), pose(4), pose(5)),
                        cv::Vec3d(pose(0), pose(1), pose(2)), cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1),
                        truth.distortion, truth_px);
      for (std::size_t i = 0; i < truth_px.size(); ++i) {
        const cv::Point2f e = views.back().image_points[i] - truth_px[i];
        squared += e.dot(e);
        ++corners;
      }
    }
    const CameraCalibrationResult r = calibrate_camera(views);
    const double fx_error = 100.0 * std::abs(r.camera.pinhole.fx - truth.pinhole.fx) / truth.pinhole.fx;
    const double fy_error = 100.0 * std::abs(r.camera.pinhole.fy - truth.pinhole.fy) / truth.pinhole.fy;
    std::printf("%-12s %zu views, corners against the truth RMS %.3f px; calibration RMS %.3f px, fx %.3f (%.3f %%), "
                "fy %.3f (%.3f %%), k1 %.4f\n",
                kind == ChessboardDetector::classic ? "classic" : "sector based", r.view_names.size(),
                std::sqrt(squared / corners), r.rms_px, r.camera.pinhole.fx, fx_error, r.camera.pinhole.fy, fy_error,
                r.camera.distortion[0]);
    EXPECT_GE(r.view_names.size(), 12u);
    EXPECT_LT(std::sqrt(squared / corners), 0.3);
    EXPECT_LT(fx_error, 0.3);
    EXPECT_LT(fy_error, 0.3);
  }
}

}  // namespace
}  // namespace esm
