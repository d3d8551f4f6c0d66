// The renderer's contract: its projection is camera.hpp's, pixel centres at integer coordinates,
// with each pixel holding the fraction of it that a surface covers.

#include <gtest/gtest.h>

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

TEST(Renderer, TagEdgesSitWhereTheCameraModelProjectsThem) {
  const double side = 0.16;
  const Scene scene = one_tag_scene(side);
  const RenderOptions options;
  Renderer renderer(options);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  const PinholeCamera& c = scene.camera.pinhole;
  for (int trial = 0; trial < 5; ++trial) {
    const double d = 0.9 + 0.05 * trial;
    const Eigen::Isometry3d T_world_camera = camera_at(offset(rng), offset(rng), -d);
    const cv::Mat image = renderer.render(scene, T_world_camera);
    ASSERT_EQ(image.type(), CV_8UC1);
    ASSERT_EQ(image.cols, c.width);
    ASSERT_EQ(image.rows, c.height);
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
    const double tolerance = 0.5 / options.supersampling + 0.02;
    EXPECT_NEAR(edge_from_coverage(along_row, static_cast<int>(left) - margin, static_cast<int>(left) + margin), left,
                tolerance);
    EXPECT_NEAR(edge_from_coverage(along_col, static_cast<int>(top) - margin, static_cast<int>(top) + margin), top,
                tolerance);
    // From the far side, mirrored: pixel i of the mirror is c.width - 1 - i.
    const double right_mirrored = edge_from_coverage(reversed(along_row), c.width - 1 - static_cast<int>(right) - margin,
                                                     c.width - 1 - static_cast<int>(right) + margin);
    EXPECT_NEAR(c.width - 1 - right_mirrored, right, tolerance);
    const double bottom_mirrored = edge_from_coverage(reversed(along_col),
                                                      c.height - 1 - static_cast<int>(bottom) - margin,
                                                      c.height - 1 - static_cast<int>(bottom) + margin);
    EXPECT_NEAR(c.height - 1 - bottom_mirrored, bottom, tolerance);
  }
}

}  // namespace
}  // namespace esm
