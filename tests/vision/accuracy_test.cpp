// The rendered camera and the vision pipeline together: detected corners against the corners the
// camera model projects, over poses a servoing run meets.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "esm/apriltag_detector.hpp"
#include "esm/renderer.hpp"
#include "esm/scene.hpp"
#include "esm/vision_pipeline.hpp"

namespace esm {
namespace {

struct ViewSample {
  double distance_m;
  double tilt_rad;
  double roll_rad;
  Scene scene;
  Eigen::Isometry3d T_world_camera;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Whether the whole bitmap (white border included, 10/8 of the side for tag36h11) is in the image
// with a margin, and the shortest side of the black square is at least min_side_px.
bool well_framed(const Scene& scene, const Eigen::Isometry3d& T_world_camera, double min_side_px) {
  const PinholeCamera& c = scene.camera.pinhole;
  const Eigen::Isometry3d T_camera_tag = T_world_camera.inverse() * scene.tags[0].T_world_tag;
  std::array<Eigen::Vector2d, 4> px;
  const auto inner = tag_corners(scene.tags[0].side);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d outer = T_camera_tag * (inner[k] * 10.0 / 8.0);
    if (visibility(c, outer, 3.0) != Visibility::visible) return false;
    px[k] = *project_to_pixel(c, T_camera_tag * inner[k]);
  }
  for (int k = 0; k < 4; ++k) {
    if ((px[k] - px[(k + 1) % 4]).norm() < min_side_px) return false;
  }
  return true;
}

// Distance, tilt (about a random axis in the tag plane) and in-plane rotation are drawn uniformly;
// then the tag's side is drawn until the tag fits the image and is wide enough.
std::vector<ViewSample> sample_views(int count, unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const double pi = std::numbers::pi;
  std::vector<ViewSample> views;
  while (static_cast<int>(views.size()) < count) {
    ViewSample v;
    v.distance_m = uniform(0.3, 2.0);
    v.tilt_rad = uniform(0.0, 50.0 * pi / 180.0);
    v.roll_rad = uniform(-pi, pi);
    const double axis_angle = uniform(0.0, 2.0 * pi);
    const Eigen::Vector3d tilt_axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
    Eigen::Isometry3d T_camera_tag = Eigen::Isometry3d::Identity();
    T_camera_tag.linear() = (Eigen::AngleAxisd(v.roll_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(v.tilt_rad, tilt_axis)).toRotationMatrix();
    const Eigen::Vector2d off_axis(uniform(-0.1, 0.1), uniform(-0.08, 0.08));
    T_camera_tag.translation() = v.distance_m * Eigen::Vector3d(off_axis.x(), off_axis.y(), 1.0).normalized();
    v.scene.tags = {Tag{}};
    v.T_world_camera = T_camera_tag.inverse();
    for (int attempt = 0; attempt < 200; ++attempt) {
      v.scene.tags[0].side = std::exp(uniform(std::log(0.02), std::log(0.5)));
      if (well_framed(v.scene, v.T_world_camera, 40.0)) {
        views.push_back(v);
        break;
      }
    }
  }
  return views;
}

struct Accuracy {
  std::vector<double> corner_error_px, depth_error, reprojection_px;
};

// The views rendered with these options, through the vision pipeline, against the projected truth.
void measure(const std::vector<ViewSample>& views, const RenderOptions& options, Accuracy& out,
             const AprilTagOptions& detector = {}) {
  Renderer renderer(options);
  for (const ViewSample& v : views) {
    VisionPipeline pipeline(v.scene, detector);
    const ImageFeatures f = pipeline.process(make_frame(renderer.render(v.scene, v.T_world_camera), 0, "render"));
    ASSERT_EQ(f.tags.size(), 1u) << "distance " << v.distance_m << " m, tilt " << v.tilt_rad << " rad, side "
                                 << v.scene.tags[0].side << " m";
    ASSERT_EQ(f.tags[0].id, v.scene.tags[0].id);
    out.reprojection_px.push_back(f.tags[0].reprojection_error_px);
    const SceneFeatures truth = features_seen_from(v.scene, v.T_world_camera);
    ASSERT_EQ(f.corners.size(), truth.keys.size());
    for (std::size_t i = 0; i < truth.keys.size(); ++i) {
      ASSERT_EQ(f.corners[i].key, truth.keys[i]);
      const Eigen::Vector2d true_px =
          normalised_to_pixel(v.scene.camera.pinhole, truth.features.xy.col(static_cast<Eigen::Index>(i)));
      const double true_depth = truth.features.depth(static_cast<Eigen::Index>(i));
      out.corner_error_px.push_back((f.corners[i].pixel() - true_px).norm());
      out.depth_error.push_back(std::abs(f.corners[i].z - true_depth) / true_depth);
    }
  }
}

TEST(VisionAccuracy, RenderedCornersAreDetectedWithinAFractionOfAPixel) {
  const auto views = sample_views(60, 2004);
  std::vector<double> distance, tilt, roll;
  for (const ViewSample& v : views) {
    distance.push_back(v.distance_m);
    tilt.push_back(v.tilt_rad * 180.0 / std::numbers::pi);
    roll.push_back(std::abs(v.roll_rad) * 180.0 / std::numbers::pi);
  }
  Accuracy a;
  measure(views, RenderOptions{}, a);
  if (HasFatalFailure()) return;
  std::printf("%zu views: distance %.2f-%.2f m, tilt %.1f-%.1f deg, |roll| %.1f-%.1f deg\n", views.size(),
              *std::min_element(distance.begin(), distance.end()), max_of(distance),
              *std::min_element(tilt.begin(), tilt.end()), max_of(tilt),
              *std::min_element(roll.begin(), roll.end()), max_of(roll));
  std::printf("corner error: median %.3f px, max %.3f px; depth error: median %.3f %%, max %.3f %%\n",
              median(a.corner_error_px), max_of(a.corner_error_px), 100 * median(a.depth_error),
              100 * max_of(a.depth_error));
  std::printf("reprojection error (RMS per tag): median %.3f px, max %.3f px\n", median(a.reprojection_px),
              max_of(a.reprojection_px));
  // Bounds at 2-3x what these 60 views measure (median 0.060 px, max 0.219 px, depth median 0.032 %,
  // reprojection max 0.128 px): a bias of a tenth of a pixel fails.
  EXPECT_LE(median(a.corner_error_px), 0.15);
  EXPECT_LE(max_of(a.corner_error_px), 0.6);
  EXPECT_LE(median(a.depth_error), 0.001);
  // The pose fits the detected corners as well as they fit the truth.
  EXPECT_LE(max_of(a.reprojection_px), 0.4);
}

// The area filter's one sample per pixel against the 16 point samples that were the default before
// it, on the same views: measured median 0.060 against 0.062 px, max 0.219 against 0.260 px.
TEST(VisionAccuracy, AreaFilteredCornersAreNoWorseThanSixteenPointSamplesPerPixel) {
  const auto views = sample_views(60, 2004);
  RenderOptions sixteen;
  sixteen.filter = PixelFilter::point;
  sixteen.supersampling = 4;
  Accuracy area, reference;
  measure(views, RenderOptions{}, area);
  measure(views, sixteen, reference);
  if (HasFatalFailure()) return;
  EXPECT_LE(median(area.corner_error_px), 1.05 * median(reference.corner_error_px));
  EXPECT_LE(max_of(area.corner_error_px), 1.05 * max_of(reference.corner_error_px));
}

// esm-vision's decimation against full-resolution detection on the same views: measured median 0.058
// against 0.060 px, max 0.199 against 0.219 px. Without refine_edges the decimated corners fail it
// (median 0.268 px, max 1.353 px).
TEST(VisionAccuracy, TheRealTimeDecimationKeepsTheCornersOfFullResolutionDetection) {
  const auto views = sample_views(60, 2004);
  AprilTagOptions real_time;
  real_time.quad_decimate = kRealTimeQuadDecimate;
  Accuracy decimated, full;
  measure(views, RenderOptions{}, decimated, real_time);
  measure(views, RenderOptions{}, full);
  if (HasFatalFailure()) return;
  std::printf("quad_decimate %.0f: corner error median %.3f px, max %.3f px; at 1: %.3f px, %.3f px\n",
              kRealTimeQuadDecimate, median(decimated.corner_error_px), max_of(decimated.corner_error_px),
              median(full.corner_error_px), max_of(full.corner_error_px));
  EXPECT_LE(median(decimated.corner_error_px), 1.05 * median(full.corner_error_px));
  EXPECT_LE(max_of(decimated.corner_error_px), 1.05 * max_of(full.corner_error_px));
}

// What the decimation costs (apriltag_detector.hpp): range. A tag facing the camera is found at every
// side from 17 px (measured: from 15.5 px, and at 14 but not 15), against 8 px at full resolution.
TEST(VisionAccuracy, TheRealTimeDecimationFindsTagsFromSeventeenPixels) {
  Scene scene;
  scene.tags = {Tag{"tag36h11", 0, 0.2, Eigen::Isometry3d::Identity()}};
  Renderer renderer;
  auto found_at_side_px = [&](float decimate, double side_px) {
    Vector6d pose;
    pose << 0.0, 0.0, -scene.camera.pinhole.fx * scene.tags[0].side / side_px, 0.0, 0.0, 0.0;
    AprilTagOptions options;
    options.quad_decimate = decimate;
    return AprilTagDetector(options).detect(renderer.render(scene, pose_from_vector(pose))).size() == 1;
  };
  for (int side_px = 17; side_px <= 40; ++side_px) {
    EXPECT_TRUE(found_at_side_px(kRealTimeQuadDecimate, side_px)) << side_px << " px";
  }
  for (int side_px = 8; side_px <= 40; ++side_px) EXPECT_TRUE(found_at_side_px(1.0f, side_px)) << side_px << " px";
  EXPECT_FALSE(found_at_side_px(kRealTimeQuadDecimate, 12.0));
}

// At the teach-by-showing goal (tests/system/teach_test.py: one 0.2 m tag, 1 m away), the camera moved
// by d along x and turned by -d rad about y keeps the tag centred: the weak direction, where the true
// corners move by 0.017 px per mm (their 8-vector). With the area filter the detected corners follow,
// at 0.49-0.67 of the true motion over 0.5-15 mm either way (0.49-0.72 at esm-vision's decimation),
// so a servo's one equilibrium is the pose it was taught (docs/vision-accuracy.md). 16 point samples
// per pixel give the same image over all of it (printed).
TEST(VisionAccuracy, DetectedCornersFollowTheWeakDirectionWithoutADeadZone) {
  Scene scene;
  scene.tags = {Tag{"tag36h11", 0, 0.2, Eigen::Isometry3d::Identity()}};
  auto camera_at = [](double d) {
    Vector6d v;
    v << d, 0.0, -1.0, 0.0, -d, 0.0;
    return pose_from_vector(v);
  };
  using Corners = Eigen::Matrix<double, 8, 1>;
  auto truth = [&](double d) {
    const SceneFeatures f = features_seen_from(scene, camera_at(d));
    Corners c;
    for (int k = 0; k < 4; ++k) c.segment<2>(2 * k) = normalised_to_pixel(scene.camera.pinhole, f.features.xy.col(k));
    return c;
  };
  for (float decimate : {1.0f, kRealTimeQuadDecimate}) {
    SCOPED_TRACE(decimate);
    AprilTagOptions options;
    options.quad_decimate = decimate;
    AprilTagDetector detector(options);
    auto detected = [&](Renderer& renderer, double d) {
      const std::vector<TagDetection> found = detector.detect(renderer.render(scene, camera_at(d)));
      Corners c = Corners::Constant(NAN);
      if (found.size() == 1) {
        for (int k = 0; k < 4; ++k) c.segment<2>(2 * k) = found[0].corners_px[k];
      }
      return c;
    };
    const Corners weak = (truth(0.01) - truth(-0.01)).normalized();
    RenderOptions sixteen;
    sixteen.filter = PixelFilter::point;
    sixteen.supersampling = 4;
    Renderer area, reference(sixteen);
    const Corners area_at_goal = detected(area, 0.0), reference_at_goal = detected(reference, 0.0);
    double lowest = INFINITY, highest = 0.0;
    int reference_moves = 0;
    for (double sign : {1.0, -1.0}) {
      double previous = 0.0;
      for (int step = 1; step <= 30; ++step) {
        const double d = sign * 0.0005 * step;
        const double seen = sign * weak.dot(detected(area, d) - area_at_goal);
        const double ratio = seen / (sign * weak.dot(truth(d) - truth(0.0)));
        EXPECT_GT(seen, previous) << "the detected corners stood still or went back at " << d * 1000 << " mm";
        EXPECT_GT(ratio, 0.25) << d * 1000 << " mm";
        lowest = std::min(lowest, ratio), highest = std::max(highest, ratio);
        previous = seen;
        if (weak.dot(detected(reference, d) - reference_at_goal) != 0.0) ++reference_moves;
      }
    }
    std::printf("weak direction, 0.5-15 mm either way, quad_decimate %.0f: area filter sees %.2f-%.2f of the "
                "corners' motion; 16 point samples per pixel see any at %d of 60 poses\n",
                decimate, lowest, highest, reference_moves);
  }
}

}  // namespace
}  // namespace esm
