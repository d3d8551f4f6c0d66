// The renderer's contract: its projection is camera.hpp's, pixel centres at integer coordinates,
// with each pixel holding the fraction of it that a surface covers (exactly with the area filter, to
// within the samples with point samples).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "esm/renderer.hpp"
#include "esm/scene.hpp"

namespace esm {
namespace {

Scene one_tag_scene(double side) {
  Scene scene;
  scene.tags = {Tag{"tag36h11", 0, side, Eigen::Isometry3d::Identity()}};
  return scene;
}

Eigen::Isometry3d camera_at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Where a black run starts along a line of pixels, from their coverage: if pixel i holds the edge
// e, its black fraction is i + 0.5 - e, and every pixel up to `inside` adds its black fraction.
double edge_from_coverage(const std::vector<double>& black_fraction, int first_white, int inside) {
  double sum = 0.0;
  for (int i = first_white; i <= inside; ++i) sum += black_fraction[static_cast<std::size_t>(i)];
  return inside + 0.5 - sum;
}

// The largest distance, over 5 views, between an edge of the black square recovered from the pixels'
// grey levels and the edge the camera model projects.
double worst_edge_error_px(const RenderOptions& options) {
  const double side = 0.16;
  const Scene scene = one_tag_scene(side);
  Renderer renderer(options);
  double worst = 0.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  const PinholeCamera& c = scene.camera.pinhole;
  for (int trial = 0; trial < 5; ++trial) {
    const double d = 0.9 + 0.05 * trial;
    const Eigen::Isometry3d T_world_camera = camera_at(offset(rng), offset(rng), -d);
    const cv::Mat image = renderer.render(scene, T_world_camera);
    EXPECT_EQ(image.type(), CV_8UC1);
    EXPECT_EQ(image.size(), cv::Size(c.width, c.height));
    if (image.type() != CV_8UC1 || image.size() != cv::Size(c.width, c.height)) return INFINITY;
    const Eigen::Vector3d t = T_world_camera.translation();
    auto u_of = [&](double x) { return c.fx * (x - t.x()) / (-t.z()) + c.cx; };
    auto v_of = [&](double y) { return c.fy * (y - t.y()) / (-t.z()) + c.cy; };
    const double cell = side / 8.0;
    // The black square's top row of cells is all black: a pixel row through its middle crosses the
    // square's left and right edges; a column through the left column of cells, its top and bottom.
    const int row = static_cast<int>(std::lround(v_of(-side / 2 + cell / 2)));
    const int col = static_cast<int>(std::lround(u_of(-side / 2 + cell / 2)));
    auto fraction = [&](int r, int q) {
      return (options.white - image.at<std::uint8_t>(r, q)) / (options.white - options.black);
    };
    std::vector<double> along_row(static_cast<std::size_t>(c.width)), along_col(static_cast<std::size_t>(c.height));
    for (int q = 0; q < c.width; ++q) along_row[static_cast<std::size_t>(q)] = fraction(row, q);
    for (int r = 0; r < c.height; ++r) along_col[static_cast<std::size_t>(r)] = fraction(r, col);
    const double left = u_of(-side / 2), right = u_of(side / 2), top = v_of(-side / 2), bottom = v_of(side / 2);
    const double cell_px = c.fx * cell / d;
    const int margin = static_cast<int>(cell_px / 2);
    auto reversed = [](std::vector<double> v) { return std::vector<double>(v.rbegin(), v.rend()); };
    auto record = [&](double recovered, double projected) {
      worst = std::max(worst, std::abs(recovered - projected));
    };
    record(edge_from_coverage(along_row, static_cast<int>(left) - margin, static_cast<int>(left) + margin), left);
    record(edge_from_coverage(along_col, static_cast<int>(top) - margin, static_cast<int>(top) + margin), top);
    // From the far side, mirrored: pixel i of the mirror is c.width - 1 - i.
    const double right_mirrored = edge_from_coverage(reversed(along_row), c.width - 1 - static_cast<int>(right) - margin,
                                                     c.width - 1 - static_cast<int>(right) + margin);
    record(c.width - 1 - right_mirrored, right);
    const double bottom_mirrored = edge_from_coverage(reversed(along_col),
                                                      c.height - 1 - static_cast<int>(bottom) - margin,
                                                      c.height - 1 - static_cast<int>(bottom) + margin);
    record(c.height - 1 - bottom_mirrored, bottom);
  }
  return worst;
}

// The default filter integrates each cell over the pixel: measured 0.0028 px, the 8-bit grey levels'
// rounding.
TEST(Renderer, TagEdgesSitWhereTheCameraModelProjectsThem) { EXPECT_LE(worst_edge_error_px(RenderOptions{}), 0.01); }

// Point samples quantise an edge to the samples: within half a sample, plus rounding (measured 0.489,
// 0.233, 0.122 and 0.055 px at 1, 2, 4 and 8 samples per axis).
TEST(Renderer, PointSampledEdgesSitWithinHalfASampleOfTheProjection) {
  RenderOptions point;
  point.filter = PixelFilter::point;
  for (int k : {1, 2, 4, 8}) {
    point.supersampling = k;
    EXPECT_LE(worst_edge_error_px(point), 0.5 / k + 0.02) << k << " samples per axis";
  }
}

// Over the edge pixels of tilted, rolled views (every pixel whose 8 x 8 render is not flat), the area
// filter's one sample against 64 point samples per pixel, and 16 against 64. Measured: RMS 0.61-1.26
// grey levels for the area filter, 1.99-3.23 for 16 samples, so most of what is left is the 64 samples'
// own quantisation.
TEST(Renderer, AreaFilterIsCloserToSixtyFourSamplesPerPixelThanSixteenAre) {
  const Scene scene = one_tag_scene(0.16);
  RenderOptions dense, sixteen;
  dense.filter = sixteen.filter = PixelFilter::point;
  dense.supersampling = 8;
  sixteen.supersampling = 4;
  Renderer area_renderer, dense_renderer(dense), sixteen_renderer(sixteen);
  for (int view = 0; view < 4; ++view) {
    Vector6d v;
    v << 0.02 * view, -0.01, -(0.5 + 0.3 * view), 0.5 - 0.2 * view, 0.3, 0.4 + 0.7 * view;
    const Eigen::Isometry3d T_world_camera = pose_from_vector(v);
    cv::Mat reference, gx, gy;
    dense_renderer.render(scene, T_world_camera).convertTo(reference, CV_32F);
    cv::Sobel(reference, gx, CV_32F, 1, 0);
    cv::Sobel(reference, gy, CV_32F, 0, 1);
    const cv::Mat edges = (cv::abs(gx) + cv::abs(gy)) > 0;
    auto rms_against_reference = [&](Renderer& renderer) {
      cv::Mat image;
      renderer.render(scene, T_world_camera).convertTo(image, CV_32F);
      const cv::Mat d = image - reference;
      return std::sqrt(cv::mean(d.mul(d), edges)[0]);
    };
    const double area = rms_against_reference(area_renderer), sixteen_samples = rms_against_reference(sixteen_renderer);
    EXPECT_LE(area, 2.5) << "view " << view;
    EXPECT_LE(area, 0.6 * sixteen_samples) << "view " << view;
  }
}

}  // namespace
}  // namespace esm
