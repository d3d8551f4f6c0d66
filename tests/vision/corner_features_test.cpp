// From detections to features, on exact corners: the pose, depth and undistortion are right when
// the corners are.

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <cmath>

#include "esm/corner_features.hpp"

namespace esm {
namespace {

// Exact detections of a tag at T_camera_tag, projected with OpenCV's model (distortion included) and
// moved to camera.hpp's pixel convention, which OpenCV shares.
TagDetection exact_detection(int id, double side, const Eigen::Isometry3d& T_camera_tag,
                             const CameraCalibration& camera) {
  std::vector<cv::Point3d> in_camera;
  for (const Eigen::Vector3d& p : tag_corners(side)) {
    const Eigen::Vector3d q = T_camera_tag * p;
    in_camera.emplace_back(q.x(), q.y(), q.z());
  }
  const PinholeCamera& c = camera.pinhole;
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::vector<cv::Point2d> px;
  cv::projectPoints(in_camera, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, camera.distortion, px);
  TagDetection d;
  d.id = id;
  for (int k = 0; k < 4; ++k) d.corners_px[k] = {px[k].x, px[k].y};
  return d;
}

Eigen::Isometry3d tag_pose(double x, double y, double z, const Eigen::Vector3d& rotation) {
  Vector6d v;
  v << x, y, z, rotation;
  return pose_from_vector(v);
}

TEST(CornerFeatures, ExactCornersGiveTheTagPoseDepthAndNormalisedCoordinates) {
  CameraCalibration camera;
  camera.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
  const Eigen::Isometry3d T_camera_tag = tag_pose(0.05, -0.03, 0.8, {0.3, -0.2, 0.7});
  const double side = 0.12;
  TagSizes sizes;
  sizes.side_by_id[7] = side;
  const ImageFeatures f = corner_features({exact_detection(7, side, T_camera_tag, camera)}, sizes, camera);
  ASSERT_EQ(f.tags.size(), 1u);
  ASSERT_EQ(f.corners.size(), 4u);
  EXPECT_TRUE(f.tags[0].T_camera_tag.isApprox(T_camera_tag, 1e-6));
  EXPECT_LT(f.tags[0].reprojection_error_px, 1e-6);
  EXPECT_DOUBLE_EQ(f.tags[0].side, side);
  const auto in_tag = tag_corners(side);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = T_camera_tag * in_tag[k];
    EXPECT_EQ(f.corners[k].key, (CornerKey{7, k}));
    EXPECT_NEAR(f.corners[k].z, p.z(), 1e-6);
    EXPECT_LT((f.corners[k].normalised() - p.head<2>() / p.z()).norm(), 1e-6) << "corner " << k;
  }
}

TEST(CornerFeatures, ReprojectionErrorGrowsWithCornerNoise) {
  CameraCalibration camera;
  const double side = 0.1;
  TagSizes sizes;
  sizes.any_id_side = side;
  TagDetection d = exact_detection(1, side, tag_pose(0, 0, 0.5, {0.1, 0.2, 0.0}), camera);
  d.corners_px[2] += Eigen::Vector2d(2.0, -1.0);
  const ImageFeatures f = corner_features({d}, sizes, camera);
  ASSERT_EQ(f.tags.size(), 1u);
  EXPECT_GT(f.tags[0].reprojection_error_px, 0.3);
}

TEST(CornerFeatures, PoseFitsNoisyCornersOfAFrontoParallelTagAsWellAsTheyFitTheTruth) {
  CameraCalibration camera;
  const double side = 0.2;
  TagSizes sizes;
  sizes.any_id_side = side;
  TagDetection d = exact_detection(0, side, tag_pose(0, 0, 0.5, {0, 0, 0}), camera);
  const Eigen::Vector2d noise[4] = {{0.1, -0.1}, {-0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  for (int k = 0; k < 4; ++k) d.corners_px[k] += noise[k];
  const ImageFeatures f = corner_features({d}, sizes, camera);
  ASSERT_EQ(f.tags.size(), 1u);
  EXPECT_LE(f.tags[0].reprojection_error_px, std::sqrt(0.1 * 0.1 + 0.1 * 0.1));
  EXPECT_NEAR(f.tags[0].T_camera_tag.translation().z(), 0.5, 0.005);
}

TEST(CornerFeatures, PointFeaturesFollowTheRequestedKeysAndNeedAllOfThem) {
  CameraCalibration camera;
  TagSizes sizes;
  sizes.any_id_side = 0.1;
  const ImageFeatures f = corner_features({exact_detection(2, 0.1, tag_pose(0.1, 0, 1, {0, 0, 0}), camera),
                                           exact_detection(9, 0.1, tag_pose(-0.1, 0, 1, {0, 0, 0}), camera)},
                                          sizes, camera);
  const std::vector<CornerKey> keys = {{9, 3}, {2, 0}};
  const auto s = point_features(f, keys);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->size(), 2);
  EXPECT_EQ(s->xy.col(0), f.find({9, 3})->normalised());
  EXPECT_EQ(s->xy.col(1), f.find({2, 0})->normalised());
  EXPECT_DOUBLE_EQ(s->depth(0), f.find({9, 3})->z);
  const std::vector<CornerKey> missing = {{2, 0}, {4, 1}};
  EXPECT_FALSE(point_features(f, missing));
}

TEST(AprilTagOptions, BadOptionsAreRejectedWithTheirName) {
  auto message = [](AprilTagOptions o) {
    try {
      validate(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({}), "");
  AprilTagOptions o;
  o.family = "tag99h1";
  EXPECT_NE(message(o).find("tag99h1"), std::string::npos);
  o = {};
  o.quad_decimate = 0.5f;
  EXPECT_NE(message(o).find("quad_decimate"), std::string::npos);
  o = {};
  o.nthreads = 0;
  EXPECT_NE(message(o).find("nthreads"), std::string::npos);
  o = {};
  o.max_hamming = 4;
  EXPECT_NE(message(o).find("max_hamming"), std::string::npos);
  o = {};
  o.min_decision_margin = -1;
  EXPECT_NE(message(o).find("min_decision_margin"), std::string::npos);
  EXPECT_THROW(AprilTagDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace esm
