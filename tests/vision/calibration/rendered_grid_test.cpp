// Intrinsics recovered from rendered views of an AprilGrid, whose truth is known: the bounds
// (fx, fy within 0.3 %, cx, cy within 1 px, k1 within 5 %, RMS <= 0.15 px without noise), with and
// without lens distortion and with 0.5 grey levels of noise.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calibration_test_support.hpp"
#include "esm/camera_calibrator.hpp"

namespace esm {
namespace {

struct Recovery {
  CameraCalibrationResult result;
  double fx_error_percent, fy_error_percent, cx_error_px, cy_error_px, k1_error_percent;
};

Recovery calibrate_rendered(bool distorted, double noise_sigma, const char* what) {
  const AprilGrid grid = test::test_grid();
  const CameraCalibration truth = test::true_camera(distorted);
  RenderOptions render;
  render.distort = distorted;
  render.noise_sigma = noise_sigma;
  render.noise_seed = 11;
  const std::vector<TargetView> views =
      test::rendered_views(grid, truth, test::calibration_poses(grid, 24, 5), render);
  CalibrationOptions options;
  options.model = distorted ? DistortionModel::radial2 : DistortionModel::none;
  Recovery r;
  r.result = calibrate_camera(views, options);
  const PinholeCamera &c = r.result.camera.pinhole, &t = truth.pinhole;
  r.fx_error_percent = 100.0 * std::abs(c.fx - t.fx) / t.fx;
  r.fy_error_percent = 100.0 * std::abs(c.fy - t.fy) / t.fy;
  r.cx_error_px = std::abs(c.cx - t.cx);
  r.cy_error_px = std::abs(c.cy - t.cy);
  r.k1_error_percent = distorted ? 100.0 * std::abs(r.result.camera.distortion[0] - truth.distortion[0]) /
                                       std::abs(truth.distortion[0])
                                 : 0.0;
  std::size_t points = 0;
  for (const TargetView& v : views) points += v.usable() ? v.image_points.size() : 0;
  std::printf("%s: %zu of %zu views, %zu corners: RMS %.4f px; fx %.3f (%.3f %%), fy %.3f (%.3f %%), cx %.3f (%.3f px), "
              "cy %.3f (%.3f px)",
              what, r.result.view_names.size(), views.size(), points, r.result.rms_px, c.fx, r.fx_error_percent, c.fy,
              r.fy_error_percent, c.cx, r.cx_error_px, c.cy, r.cy_error_px);
  if (distorted) {
    std::printf(", k1 %.5f (%.2f %%), k2 %.5f", r.result.camera.distortion[0], r.k1_error_percent,
                r.result.camera.distortion[1]);
  }
  std::printf("\n");
  for (const std::string& w : r.result.warnings) std::printf("  warning: %s\n", w.c_str());
  return r;
}

// Tolerances: the bounds, each 2-3x over what was measured (docs/calibration.md).
void expect_intrinsics_within_bounds(const Recovery& r) {
  EXPECT_GE(r.result.view_names.size(), 20u);
  EXPECT_LT(r.fx_error_percent, 0.3);
  EXPECT_LT(r.fy_error_percent, 0.3);
  EXPECT_LT(r.cx_error_px, 1.0);
  EXPECT_LT(r.cy_error_px, 1.0);
}

TEST(RenderedGridCalibration, PinholeViewsGiveBackTheIntrinsics) {
  const Recovery r = calibrate_rendered(false, 0.0, "pinhole, no noise");
  expect_intrinsics_within_bounds(r);
  EXPECT_LE(r.result.rms_px, 0.15);
}

TEST(RenderedGridCalibration, DistortedViewsGiveBackTheIntrinsicsAndK1) {
  const Recovery r = calibrate_rendered(true, 0.0, "distorted, no noise");
  expect_intrinsics_within_bounds(r);
  EXPECT_LT(r.k1_error_percent, 5.0);
  EXPECT_LE(r.result.rms_px, 0.15);
}

TEST(RenderedGridCalibration, NoisyDistortedViewsStayWithinTheBounds) {
  const Recovery r = calibrate_rendered(true, 0.5, "distorted, 0.5 grey-level noise");
  expect_intrinsics_within_bounds(r);
  EXPECT_LT(r.k1_error_percent, 5.0);
}

}  // namespace
}  // namespace esm
