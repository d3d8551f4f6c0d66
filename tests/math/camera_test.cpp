#include "esm/camera.hpp"

#include <gtest/gtest.h>

namespace esm {
namespace {

TEST(Camera, PixelAndNormalisedCoordinatesRoundTrip) {
  const PinholeCamera camera{700, 650, 320, 240, 640, 480};
  const Eigen::Vector2d uv(12.25, 401.5);
  EXPECT_LT((normalised_to_pixel(camera, pixel_to_normalised(camera, uv)) - uv).norm(), 1e-12);
}

TEST(Camera, TheOpticalAxisProjectsOnThePrincipalPoint) {
  const PinholeCamera camera{700, 650, 320, 240, 640, 480};
  const auto uv = project_to_pixel(camera, {0, 0, 2});
  ASSERT_TRUE(uv);
  EXPECT_DOUBLE_EQ(uv->x(), 320);
  EXPECT_DOUBLE_EQ(uv->y(), 240);
}

TEST(Camera, PointsBehindOrOnTheCameraPlaneAreNotVisible) {
  const PinholeCamera camera;
  EXPECT_EQ(visibility(camera, {0, 0, -1}), Visibility::behind_camera);
  EXPECT_EQ(visibility(camera, {0, 0, 0}), Visibility::behind_camera);
  EXPECT_FALSE(project_to_pixel(camera, {0, 0, 0}));
}

TEST(Camera, TheImageSpansHalfAPixelBeyondTheOuterPixelCentres) {
  const PinholeCamera camera{100, 100, 0, 0, 10, 10};
  auto at_pixel = [&](double u, double v) { return Eigen::Vector3d(u / 100, v / 100, 1); };
  EXPECT_EQ(visibility(camera, at_pixel(-0.49, 0)), Visibility::visible);
  EXPECT_EQ(visibility(camera, at_pixel(-0.51, 0)), Visibility::outside_image);
  EXPECT_EQ(visibility(camera, at_pixel(9.49, 9.49)), Visibility::visible);
  EXPECT_EQ(visibility(camera, at_pixel(9.51, 0)), Visibility::outside_image);
  EXPECT_EQ(visibility(camera, at_pixel(5, 5), 5.0), Visibility::outside_image);
}

}  // namespace
}  // namespace esm
