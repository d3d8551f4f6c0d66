// OpenCV's own 13 chessboard photos (9 x 6 inner corners, 25 mm squares), calibrated by esmservo and
// by a re-run of OpenCV 4.6's samples/cpp/calibration.cpp algorithm with its default flags:
// findChessboardCorners(ADAPTIVE_THRESH | FAST_CHECK | NORMALIZE_IMAGE) on the colour image,
// cornerSubPix(11 x 11, 30 iterations or 1e-4), calibrateCameraRO with no released point and
// CALIB_FIX_K3 | CALIB_USE_LU, 8 distortion coefficients of which k1, k2, p1, p2 are estimated.
// Skipped when the photos are absent (they live outside the repository).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "esm/camera_calibrator.hpp"
#include "esm/target_detection.hpp"

namespace esm {
namespace {

const std::filesystem::path kPhotos = ESM_SHARED_DATA_DIR;

std::vector<std::string> photos() {
  std::vector<std::string> paths;
  if (!std::filesystem::is_directory(kPhotos)) return paths;
  for (const auto& entry : std::filesystem::directory_iterator(kPhotos)) {
    if (entry.path().extension() == ".jpg") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

struct SampleResult {
  cv::Mat K, D;
  double rms = 0.0;
  int views = 0;
};

// OpenCV 4.6's sample, step by step (its runCalibration and main loop), flags at their defaults.
SampleResult opencv_sample(const std::vector<std::string>& paths) {
  const cv::Size board(9, 6);
  const float square = 0.025f;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Size size;
  for (const std::string& path : paths) {
    const cv::Mat view = cv::imread(path, cv::IMREAD_COLOR);
    size = view.size();
    std::vector<cv::Point2f> pointbuf;
    cv::Mat grey;
    cv::cvtColor(view, grey, cv::COLOR_BGR2GRAY);
    if (!cv::findChessboardCorners(view, board, pointbuf,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      continue;
    }
    cv::cornerSubPix(grey, pointbuf, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001));
    image_points.push_back(pointbuf);
  }
  std::vector<cv::Point3f> corners;
  for (int i = 0; i < board.height; ++i) {
    for (int j = 0; j < board.width; ++j) corners.emplace_back(j * square, i * square, 0.0f);
  }
  std::vector<std::vector<cv::Point3f>> object_points(image_points.size(), corners);
  SampleResult r;
  r.K = cv::Mat::eye(3, 3, CV_64F);
  r.D = cv::Mat::zeros(8, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<cv::Point3f> new_object_points;
  r.rms = cv::calibrateCameraRO(object_points, image_points, size, -1, r.K, r.D, rvecs, tvecs, new_object_points,
                                cv::CALIB_FIX_K3 | cv::CALIB_USE_LU);
  r.views = static_cast<int>(image_points.size());
  return r;
}

CameraCalibrationResult esmservo(const std::vector<std::string>& paths, ChessboardDetector chessboard) {
  TargetDetectionOptions options;
  options.chessboard = chessboard;
  TargetDetector detector(Chessboard{9, 6, 0.025}, options);
  std::vector<TargetView> views;
  for (const std::string& path : paths) views.push_back(detector.detect(cv::imread(path, cv::IMREAD_UNCHANGED), path));
  return calibrate_camera(views);
}

void print(const char* what, double fx, double fy, double cx, double cy, const double* d, double rms, int views) {
  std::printf("%-34s %2d views  fx %.3f fy %.3f cx %.3f cy %.3f  k1 %.5f k2 %.5f p1 %.5f p2 %.5f  RMS %.4f px\n", what,
              views, fx, fy, cx, cy, d[0], d[1], d[2], d[3], rms);
}

TEST(RealChessboard, SameAlgorithmAsOpenCvsSampleGivesTheSampleResult) {
  const std::vector<std::string> paths = photos();
  if (paths.empty()) GTEST_SKIP() << "OpenCV's chessboard photos are not at " << kPhotos << ": skipped";
  const SampleResult sample = opencv_sample(paths);
  const CameraCalibrationResult ours = esmservo(paths, ChessboardDetector::classic);
  std::printf("  esmservo's one sigma: fx %.3f fy %.3f cx %.3f cy %.3f px\n", ours.intrinsics_stddev[0],
              ours.intrinsics_stddev[1], ours.intrinsics_stddev[2], ours.intrinsics_stddev[3]);
  print("OpenCV 4.6 sample's algorithm", sample.K.at<double>(0, 0), sample.K.at<double>(1, 1), sample.K.at<double>(0, 2),
        sample.K.at<double>(1, 2), sample.D.ptr<double>(), sample.rms, sample.views);
  const PinholeCamera& c = ours.camera.pinhole;
  print("esm calibrate --detector classic", c.fx, c.fy, c.cx, c.cy, ours.camera.distortion.data(), ours.rms_px,
        static_cast<int>(ours.view_names.size()));
  ASSERT_EQ(sample.views, 13);
  ASSERT_EQ(ours.view_names.size(), 13u);
  // The same points and model; only the solver's termination (and LU against SVD) differ.
  EXPECT_NEAR(c.fx, sample.K.at<double>(0, 0), 0.01);
  EXPECT_NEAR(c.fy, sample.K.at<double>(1, 1), 0.01);
  EXPECT_NEAR(c.cx, sample.K.at<double>(0, 2), 0.01);
  EXPECT_NEAR(c.cy, sample.K.at<double>(1, 2), 0.01);
  EXPECT_NEAR(ours.camera.distortion[0], sample.D.at<double>(0), 1e-4);
  EXPECT_NEAR(ours.rms_px, sample.rms, 1e-4);
}

// findChessboardCornersSB finds other corners on the same photos: a lower RMS and a focal length
// 0.9 % shorter (measured: fx 531.85 against 536.46, 5.8 of its own standard deviations), which these
// 13 views cannot arbitrate (chessboard_detectors_test.cpp does, on views with a known camera). The
// bounds are 2-3x over the measured gaps.
TEST(RealChessboard, SectorBasedDetectorAgreesWithOpenCvsSampleWithinTwoPercent) {
  const std::vector<std::string> paths = photos();
  if (paths.empty()) GTEST_SKIP() << "OpenCV's chessboard photos are not at " << kPhotos << ": skipped";
  const SampleResult sample = opencv_sample(paths);
  const CameraCalibrationResult ours = esmservo(paths, ChessboardDetector::sector_based);
  const PinholeCamera& c = ours.camera.pinhole;
  print("esm calibrate --detector sb", c.fx, c.fy, c.cx, c.cy, ours.camera.distortion.data(), ours.rms_px,
        static_cast<int>(ours.view_names.size()));
  std::printf("  one sigma: fx %.3f fy %.3f cx %.3f cy %.3f px\n", ours.intrinsics_stddev[0], ours.intrinsics_stddev[1],
              ours.intrinsics_stddev[2], ours.intrinsics_stddev[3]);
  ASSERT_EQ(ours.view_names.size(), 13u);
  EXPECT_LT(std::abs(c.fx / sample.K.at<double>(0, 0) - 1.0), 0.02);
  EXPECT_LT(std::abs(c.fy / sample.K.at<double>(1, 1) - 1.0), 0.02);
  EXPECT_NEAR(c.cx, sample.K.at<double>(0, 2), 6.0);
  EXPECT_NEAR(c.cy, sample.K.at<double>(1, 2), 6.0);
  // A few tenths of a pixel on real photos, as the photos' README expects.
  EXPECT_LT(ours.rms_px, 0.5);
}

}  // namespace
}  // namespace esm
