// The round trip: a camera calibrated from rendered AprilGrid views, then used to servo. The
// servoing is esm_experiment's run_ibvs (PMJ, lambda 1, dt 0.04 s) with the true camera in the loop:
// each current feature is projected to its pixel by the true camera (distortion included,
// cv::projectPoints) and turned back into normalised coordinates by the camera the controller
// believes (cv::undistortPoints). The goal is given as a pose (its true features), so an error in the
// believed camera moves the pose the servoing ends at.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <opencv2/calib3d.hpp>

#include "calibration_test_support.hpp"
#include "esm/camera_calibrator.hpp"
#include "esm/ibvs_simulation.hpp"

namespace esm {
namespace {

// Nine points spread to 0.45 of the focal length from the centre (about 270 px), where the lens
// distortion moves them by over 10 px.
Eigen::Matrix3Xd wide_target() {
  Eigen::Matrix3Xd points(3, 9);
  int n = 0;
  for (double x : {-0.35, 0.0, 0.35}) {
    for (double y : {-0.25, 0.0, 0.25}) points.col(n++) = Eigen::Vector3d(x, y, 1.0 + 0.1 * x);
  }
  return points;
}

struct ServoRun {
  IbvsResult result;
  std::vector<IbvsSample> trajectory;
  double final_translation_mm = 0.0;
  double final_rotation_deg = 0.0;
};

ServoRun servo_believing(const CameraCalibration& truth, const CameraCalibration& believed) {
  IbvsScenario scenario;
  scenario.target = wide_target();
  scenario.start << 0.04, -0.03, -0.15, 0.08, -0.06, 0.35;
  IbvsRunOptions options;
  options.max_iterations = 400;
  options.tolerance = 1e-12;  // run every iteration: a believed camera can only approach its own goal
  const cv::Matx33d K_true(truth.pinhole.fx, 0, truth.pinhole.cx, 0, truth.pinhole.fy, truth.pinhole.cy, 0, 0, 1);
  const cv::Matx33d K_believed(believed.pinhole.fx, 0, believed.pinhole.cx, 0, believed.pinhole.fy, believed.pinhole.cy,
                               0, 0, 1);
  options.measurement.current = [=](int, const PointFeatures& t, PointFeatures& seen) {
    std::vector<cv::Point3d> rays;
    for (Eigen::Index i = 0; i < t.size(); ++i) rays.emplace_back(t.xy(0, i), t.xy(1, i), 1.0);
    std::vector<cv::Point2d> pixels, normalised;
    cv::projectPoints(rays, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K_true, truth.distortion, pixels);
    cv::undistortPoints(pixels, normalised, K_believed, believed.distortion, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      seen.xy(0, i) = normalised[static_cast<std::size_t>(i)].x;
      seen.xy(1, i) = normalised[static_cast<std::size_t>(i)].y;
    }
    seen.depth = t.depth;
  };
  ServoRun run;
  run.result = run_ibvs(scenario, options, &run.trajectory);
  run.final_translation_mm = run.result.final_pose.translation().norm() * 1e3;
  run.final_rotation_deg = Eigen::AngleAxisd(run.result.final_pose.linear()).angle() * 180.0 / std::numbers::pi;
  return run;
}

// The largest distance (mm) between the camera centres of two runs at the same iteration.
double path_gap_mm(const ServoRun& a, const ServoRun& b) {
  double gap = 0.0;
  for (std::size_t k = 0; k < std::min(a.trajectory.size(), b.trajectory.size()); ++k) {
    gap = std::max(gap, (a.trajectory[k].pose.head<3>() - b.trajectory[k].pose.head<3>()).norm());
  }
  return gap * 1e3;
}

void print(const char* what, const ServoRun& r, const ServoRun* reference) {
  std::printf("%-28s %s after %d iterations: final pose %.4f mm, %.5f deg from the goal", what,
              std::string(failure_name(r.result.failure)).c_str(), r.result.iterations, r.final_translation_mm,
              r.final_rotation_deg);
  if (reference) std::printf("; path within %.3f mm of the true camera's", path_gap_mm(r, *reference));
  std::printf("\n");
}

TEST(CalibrationRoundTrip, ServoingWithTheRecoveredCameraEndsWhereTheTrueCameraDoes) {
  const CameraCalibration truth = test::true_camera(true);
  const AprilGrid grid = test::test_grid();
  RenderOptions render;
  render.distort = true;
  render.noise_sigma = 0.5;
  CalibrationOptions calibration;
  calibration.model = DistortionModel::radial2;
  const CameraCalibration recovered =
      calibrate_camera(test::rendered_views(grid, truth, test::calibration_poses(grid, 24, 5), render), calibration)
          .camera;
  CameraCalibration distortion_ignored = recovered;
  distortion_ignored.distortion.clear();

  const ServoRun with_truth = servo_believing(truth, truth);
  const ServoRun with_recovered = servo_believing(truth, recovered);
  const ServoRun without_distortion = servo_believing(truth, distortion_ignored);
  print("true camera", with_truth, nullptr);
  print("recovered camera", with_recovered, &with_truth);
  print("recovered, distortion ignored", without_distortion, &with_truth);

  for (const ServoRun* r : {&with_truth, &with_recovered, &without_distortion}) {
    EXPECT_EQ(r->result.failure, RunFailure::max_iterations) << "a run stopped early: " << r->result.message;
  }
  EXPECT_LT(with_truth.final_translation_mm, 1e-3);
  // Measured: 0.53 mm and 0.006 deg from the goal (fx is 0.05 % off, so the depth of a goal 1 m away
  // is 0.5 mm off), the path within 0.53 mm of the true camera's.
  EXPECT_LT(with_recovered.final_translation_mm, 1.5);
  EXPECT_LT(with_recovered.final_rotation_deg, 0.02);
  EXPECT_LT(path_gap_mm(with_recovered, with_truth), 1.5);
  // The same check has teeth: ignoring the distortion ends 33 mm and 0.19 deg away (measured).
  EXPECT_GT(without_distortion.final_translation_mm, 20.0 * with_recovered.final_translation_mm);
}

}  // namespace
}  // namespace esm
