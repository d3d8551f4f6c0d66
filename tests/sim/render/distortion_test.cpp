// The renderer's lens distortion is OpenCV's model, all over the image, its corners included.
//
// Two instruments:
//  - A reference image ray-cast here on the CPU, independently of the renderer: each sample's ray is
//    OpenCV's undistortion of its pixel, checked by cv::projectPoints to land back on the pixel. The
//    AprilTag corners detected in the rendered image must match those detected in the reference, where
//    the detector's own errors on curved edges are the same for both.
//  - Directly, corners detected in the rendered image against cv::projectPoints of the true corners.
//    Distortion bends a tag's edges and the detector fits straight lines to them, so this holds to the
//    curvature's few tenths of a pixel (measured below), not better.

#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "esm/apriltag_detector.hpp"
#include "esm/renderer.hpp"
#include "esm/scene.hpp"
#include "esm/tag_family.hpp"

namespace esm {
namespace {

// A wall of tags 0.6 m in front of the camera, wide enough to fill a barrel-distorted image.
Scene wall_of_tags(const CameraCalibration& camera, double side = 0.03, double pitch = 0.05) {
  Scene scene;
  scene.camera = camera;
  int id = 0;
  const int half_cols = static_cast<int>(0.40 / pitch), half_rows = static_cast<int>(0.30 / pitch);
  for (int r = -half_rows; r <= half_rows; ++r) {
    for (int c = -half_cols; c <= half_cols; ++c) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(c * pitch, r * pitch, 0.0);
      scene.tags.push_back(Tag{"tag36h11", id++, side, T});
    }
  }
  return scene;
}

Eigen::Isometry3d camera_facing_wall() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.004, -0.003, -0.6);
  return T;
}

CameraCalibration camera_with(std::vector<double> distortion) {
  CameraCalibration camera;
  camera.pinhole = {600.0, 600.0, 319.5, 239.5, 640, 480};
  camera.distortion = std::move(distortion);
  return camera;
}

// The reference: k x k samples per pixel spread evenly over its square, each the grey level of the
// tag its ray meets first (or the background), averaged. Counts the samples whose ray does not
// reproject onto the sample within 1e-3 px.
struct Reference {
  cv::Mat image;
  int bad_rays = 0;
};

Reference raycast(const Scene& scene, const Eigen::Isometry3d& T_world_camera, const RenderOptions& o, int k) {
  const PinholeCamera& c = scene.camera.pinhole;
  std::vector<cv::Point2d> samples;
  samples.reserve(static_cast<std::size_t>(c.width) * c.height * k * k);
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      for (int j = 0; j < k; ++j) {
        for (int i = 0; i < k; ++i) samples.emplace_back(u + (i + 0.5) / k - 0.5, v + (j + 0.5) / k - 0.5);
      }
    }
  }
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::vector<cv::Point2d> rays;
  cv::undistortPoints(samples, rays, K, scene.camera.distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-12));
  std::vector<cv::Point3d> ray_points;
  ray_points.reserve(rays.size());
  for (const cv::Point2d& r : rays) ray_points.emplace_back(r.x, r.y, 1.0);
  std::vector<cv::Point2d> back;
  cv::projectPoints(ray_points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, scene.camera.distortion, back);
  Reference out;
  for (std::size_t n = 0; n < samples.size(); ++n) {
    if (cv::norm(back[n] - samples[n]) > 1e-3) ++out.bad_rays;
  }

  struct Plane {
    Eigen::Isometry3d T_tag_camera;
    double half;  // half the bitmap's width, m
    cv::Mat levels;
  };
  std::vector<Plane> planes;
  for (const Tag& tag : scene.tags) {
    const TagFamilyPtr family = make_tag_family(tag.family);
    const std::unique_ptr<image_u8_t, void (*)(image_u8_t*)> bitmap(apriltag_to_image(family.get(), tag.id),
                                                                    image_u8_destroy);
    cv::Mat levels = cv::Mat(bitmap->height, bitmap->width, CV_8UC1, bitmap->buf, bitmap->stride).clone();
    levels.convertTo(levels, CV_64F, (o.white - o.black) / 255.0, o.black);
    planes.push_back({(T_world_camera.inverse() * tag.T_world_tag).inverse(),
                      0.5 * tag.side * family->total_width / family->width_at_border, levels});
  }
  cv::Mat image(c.height, c.width, CV_64F, cv::Scalar(0));
  for (std::size_t n = 0; n < rays.size(); ++n) {
    const Eigen::Vector3d d(rays[n].x, rays[n].y, 1.0);
    double nearest = INFINITY, level = o.background;
    for (const Plane& p : planes) {
      // The ray s d, in the tag frame: origin o + s e; it meets z = 0 at s = -o_z / e_z.
      const Eigen::Vector3d origin = p.T_tag_camera.translation();
      const Eigen::Vector3d e = p.T_tag_camera.linear() * d;
      const double s = -origin.z() / e.z();
      if (!(s > 0.0) || s >= nearest) continue;
      const Eigen::Vector3d q = origin + s * e;
      if (std::abs(q.x()) >= p.half || std::abs(q.y()) >= p.half) continue;
      const int col = static_cast<int>((q.x() + p.half) / (2 * p.half) * p.levels.cols);
      const int row = static_cast<int>((q.y() + p.half) / (2 * p.half) * p.levels.rows);
      nearest = s;
      level = p.levels.at<double>(row, col);
    }
    const std::size_t pixel = n / static_cast<std::size_t>(k * k);
    image.at<double>(static_cast<int>(pixel / c.width), static_cast<int>(pixel % c.width)) += level / (k * k);
  }
  image.convertTo(out.image, CV_8U);
  return out;
}

struct Corner {
  Eigen::Vector2d detected;
  Eigen::Vector2d projected;  // cv::projectPoints of the true corner
};

// The corners of every tag wholly inside the image (white border 2 px in), by (id, corner).
std::map<std::pair<int, int>, Corner> detected_corners(const Scene& scene, const cv::Mat& image,
                                                       const Eigen::Isometry3d& T_world_camera) {
  AprilTagDetector detector;
  const PinholeCamera& c = scene.camera.pinhole;
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::map<std::pair<int, int>, Corner> out;
  for (const TagDetection& d : detector.detect(image)) {
    const Tag* tag = find_tag(scene, d.id);
    if (!tag) continue;
    std::vector<cv::Point3d> in_camera;
    for (double scale : {1.0, 10.0 / 8.0}) {
      for (const Eigen::Vector3d& p : tag_corners(tag->side)) {
        const Eigen::Vector3d q = T_world_camera.inverse() * tag->T_world_tag * (scale * p);
        in_camera.emplace_back(q.x(), q.y(), q.z());
      }
    }
    std::vector<cv::Point2d> projected;
    cv::projectPoints(in_camera, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, scene.camera.distortion, projected);
    const bool whole = std::all_of(projected.begin() + 4, projected.end(), [&](const cv::Point2d& p) {
      return p.x > 1.5 && p.y > 1.5 && p.x < c.width - 2.5 && p.y < c.height - 2.5;
    });
    if (!whole) continue;
    for (int k = 0; k < 4; ++k) out[{d.id, k}] = {d.corners_px[k], {projected[k].x, projected[k].y}};
  }
  return out;
}

struct Stats {
  std::size_t count = 0;
  double rms = 0.0, max = 0.0;
  void add(double e) {
    ++count;
    rms += e * e;
    max = std::max(max, e);
  }
  void finish() { rms = count ? std::sqrt(rms / count) : 0.0; }
};

double distance_to_nearest_image_corner(const PinholeCamera& c, const Eigen::Vector2d& p) {
  return std::min({p.norm(), (p - Eigen::Vector2d(c.width, 0)).norm(), (p - Eigen::Vector2d(0, c.height)).norm(),
                   (p - Eigen::Vector2d(c.width, c.height)).norm()});
}

// How far the rendered image is displaced from the reference over a block of pixels: the least-squares
// shift (sx, sy) with render - reference = -(gx sx + gy sy), g the reference's gradient. It resolves
// thousandths of a pixel where the AprilTag detector, whose quads jump by tenths of a pixel on
// curved edges as single grey levels change, cannot.
struct BlockShift {
  double shift_px = 0.0;    // |(sx, sy)|
  double rms_grey = 0.0;    // RMS of render - reference over the block
};

BlockShift block_shift(const cv::Mat& rendered, const cv::Mat& reference, const cv::Rect& block) {
  cv::Mat a, b;
  rendered(block).convertTo(a, CV_64F);
  reference(block).convertTo(b, CV_64F);
  cv::Mat gx, gy;
  cv::Sobel(b, gx, CV_64F, 1, 0, 1, 0.5);
  cv::Sobel(b, gy, CV_64F, 0, 1, 1, 0.5);
  const cv::Mat d = a - b;
  Eigen::Matrix2d AtA = Eigen::Matrix2d::Zero();
  Eigen::Vector2d Atr = Eigen::Vector2d::Zero();
  for (int r = 1; r + 1 < block.height; ++r) {
    for (int c = 1; c + 1 < block.width; ++c) {
      const Eigen::Vector2d g(gx.at<double>(r, c), gy.at<double>(r, c));
      AtA += g * g.transpose();
      Atr -= g * d.at<double>(r, c);
    }
  }
  BlockShift out;
  out.shift_px = AtA.determinant() > 1e-6 ? AtA.ldlt().solve(Atr).norm() : 0.0;
  out.rms_grey = std::sqrt(cv::mean(d.mul(d))[0]);
  return out;
}

void expect_rendering_follows_opencv(const CameraCalibration& camera, const char* what) {
  const Scene scene = wall_of_tags(camera);
  RenderOptions options;
  options.distort = true;
  Renderer renderer(options);
  const cv::Mat rendered = renderer.render(scene, camera_facing_wall());
  const Reference reference = raycast(scene, camera_facing_wall(), options, 4);  // 16 samples per pixel
  EXPECT_EQ(reference.bad_rays, 0) << "OpenCV's undistortion did not converge for some reference rays";
  // 80 x 80 blocks over the whole image, its four corners included.
  double worst_shift = 0.0, worst_rms = 0.0;
  for (int y = 0; y + 80 <= rendered.rows; y += 80) {
    for (int x = 0; x + 80 <= rendered.cols; x += 80) {
      const BlockShift b = block_shift(rendered, reference.image, cv::Rect(x, y, 80, 80));
      worst_shift = std::max(worst_shift, b.shift_px);
      worst_rms = std::max(worst_rms, b.rms_grey);
    }
  }
  const auto in_render = detected_corners(scene, rendered, camera_facing_wall());
  const auto in_reference = detected_corners(scene, reference.image, camera_facing_wall());
  Stats against_reference, against_projection, near_image_corners;
  for (const auto& [key, ref] : in_reference) {
    const auto it = in_render.find(key);
    if (it == in_render.end()) continue;
    against_reference.add((it->second.detected - ref.detected).norm());
    if (distance_to_nearest_image_corner(camera.pinhole, ref.projected) < 100.0) {
      near_image_corners.add((it->second.detected - ref.detected).norm());
    }
  }
  for (const auto& [key, c] : in_render) against_projection.add((c.detected - c.projected).norm());
  for (Stats* s : {&against_reference, &against_projection, &near_image_corners}) s->finish();
  std::printf("%s: render vs reference, worst 80x80 block: shift %.4f px, RMS difference %.2f grey levels\n", what,
              worst_shift, worst_rms);
  std::printf("%s: %zu corners in the reference, %zu in the render; render vs reference RMS %.3f px, max %.3f px "
              "(within 100 px of an image corner: %zu, max %.3f px); render vs cv::projectPoints RMS %.3f, max %.3f px\n",
              what, in_reference.size(), in_render.size(), against_reference.rms, against_reference.max,
              near_image_corners.count, near_image_corners.max, against_projection.rms, against_projection.max);
  // Every tag the reference shows whole, the render shows too, image corners included.
  EXPECT_GE(in_render.size() + 8, in_reference.size());
  EXPECT_GT(near_image_corners.count, 16u);
  // Measured: shifts up to 0.046 px and RMS differences up to 7.5 grey levels, mostly the reference's
  // own 16 samples per pixel (against 64, once: 0.014 px and 5.4 grey levels; 64 cost 13 s per test).
  // Before the fix the image corners were background (RMS 61 grey levels).
  EXPECT_LT(worst_shift, 0.1);
  EXPECT_LT(worst_rms, 15.0);
  // The detector on curved edges: measured RMS 0.14-0.18 px against the reference and the projection.
  EXPECT_LT(against_reference.rms, 0.35);
  EXPECT_LT(against_projection.rms, 0.35);
}

TEST(RendererDistortion, BarrelDistortionMatchesOpenCvAllOverTheImage) {
  expect_rendering_follows_opencv(camera_with({-0.25, 0.08, 0.0, 0.0, 0.0}), "barrel k1 -0.25, k2 0.08");
}

TEST(RendererDistortion, TangentialAndThirdOrderTermsMatchOpenCv) {
  expect_rendering_follows_opencv(camera_with({-0.18, 0.05, 0.0015, -0.001, -0.01}), "k1 k2 p1 p2 k3");
}

TEST(RendererDistortion, PincushionDistortionMatchesOpenCv) {
  expect_rendering_follows_opencv(camera_with({0.12, 0.0, 0.0, 0.0, 0.0}), "pincushion k1 0.12");
}

// The distortion path with a negligible distortion: the ideal view, widened or not, resampled at the
// same k x k positions, gives back the pinhole render.
TEST(RendererDistortion, NegligibleDistortionRendersAsThePinhole) {
  const CameraCalibration camera = camera_with({1e-12, 0.0, 0.0, 0.0, 0.0});
  const Scene scene = wall_of_tags(camera);
  RenderOptions options;
  options.distort = true;
  Renderer distorting(options);
  Renderer pinhole;
  cv::Mat difference;
  cv::absdiff(distorting.render(scene, camera_facing_wall()), pinhole.render(scene, camera_facing_wall()), difference);
  double worst = 0.0;
  cv::minMaxLoc(difference, nullptr, &worst);
  EXPECT_LE(worst, 1.0);
}

}  // namespace
}  // namespace esm
