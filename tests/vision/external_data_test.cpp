// Another project's images (ViSP's data set, see ../shared/data/visp-apriltag/README.md): a synthetic
// image with true poses, and a real photo with ViSP's reference detections.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "esm/vision_pipeline.hpp"

namespace esm {
namespace {

const std::filesystem::path kData = ESM_SHARED_DATA_DIR;

#define SKIP_WITHOUT_DATA()                                                                        \
  if (!std::filesystem::is_directory(kData)) GTEST_SKIP() << "no external test data in " << kData; \
  static_assert(true)

Eigen::Isometry3d read_homogeneous(const std::filesystem::path& path) {
  std::ifstream in(path);
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) in >> M(i / 4, i % 4);
  if (!in) ADD_FAILURE() << "cannot read a 4x4 matrix from " << path;
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

// "36h11_id:_<id>" then four lines of two numbers, in the file's order.
std::map<int, std::array<Eigen::Vector2d, 4>> read_reference_corners(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::map<int, std::array<Eigen::Vector2d, 4>> corners;
  std::string header;
  while (in >> header) {
    const int id = std::stoi(header.substr(header.rfind('_') + 1));
    for (auto& p : corners[id]) in >> p.x() >> p.y();
  }
  return corners;
}

Frame read_frame(const std::filesystem::path& path) {
  return make_frame(cv::imread(path.string(), cv::IMREAD_UNCHANGED), 0, path.string());
}

TEST(ExternalData, SyntheticImageCornersMatchTheTruePosesWithinHalfAPixel) {
  SKIP_WITHOUT_DATA();
  // ViSP's simulator, like AprilTag, puts pixel centres at half-integers: the README's principal point
  // (320, 240) is (319.5, 239.5) in camera.hpp's convention. Without that shift the corners sit
  // (-0.62, -0.50) px off on average; raw AprilTag corners (before the detector's own shift) match.
  CameraCalibration camera;
  camera.pinhole = {700, 700, 320 - 0.5, 240 - 0.5, 640, 480};
  TagSizes sizes;
  for (int id = 0; id < 5; ++id) sizes.side_by_id[id] = id < 3 ? 0.2 : 0.1;
  VisionPipeline pipeline(camera, sizes);
  const ImageFeatures f = pipeline.process(read_frame(kData / "tag36_11_640x480.png"));
  ASSERT_TRUE(f.problem.empty()) << f.problem;
  ASSERT_EQ(f.tags.size(), 5u);
  double max_px = 0.0, max_depth = 0.0;
  // ViSP's tag frame is AprilTag's rotated by pi about x, so there the corners are (-s/2, -s/2),
  // (s/2, -s/2), (s/2, s/2), (-s/2, s/2) (README).
  for (int id = 0; id < 5; ++id) {
    const Eigen::Isometry3d cMo = read_homogeneous(kData / ("cMo_" + std::to_string(id) + ".txt"));
    const double h = sizes.side_by_id[id] / 2;
    const std::array<Eigen::Vector3d, 4> in_visp_frame = {Eigen::Vector3d(-h, -h, 0), Eigen::Vector3d(h, -h, 0),
                                                          Eigen::Vector3d(h, h, 0), Eigen::Vector3d(-h, h, 0)};
    for (int k = 0; k < 4; ++k) {
      const FeaturePoint* c = f.find({id, k});
      ASSERT_NE(c, nullptr) << "tag " << id << " corner " << k;
      const Eigen::Vector3d p = cMo * in_visp_frame[k];
      const double error_px = (c->pixel() - *project_to_pixel(camera.pinhole, p)).norm();
      EXPECT_LT(error_px, 0.5) << "tag " << id << " corner " << k;
      max_px = std::max(max_px, error_px);
      if (id < 3) {
        const double depth_error = std::abs(c->z - p.z()) / p.z();
        EXPECT_LT(depth_error, 0.01) << "tag " << id << " corner " << k;
        max_depth = std::max(max_depth, depth_error);
      }
    }
  }
  std::printf("synthetic: 5 tags, corner error max %.3f px, depth error of tags 0-2 max %.3f %%\n", max_px,
              100 * max_depth);
}

TEST(ExternalData, RealPhotoCornersMatchTheReferenceWithinATenthOfAPixel) {
  SKIP_WITHOUT_DATA();
  CameraCalibration camera;
  camera.pinhole = {615.1674805, 615.1675415, 312.1889954, 243.4373779, 640, 480};
  TagSizes sizes;
  sizes.any_id_side = 0.053;
  VisionPipeline pipeline(camera, sizes);
  const ImageFeatures f = pipeline.process(read_frame(kData / "AprilTag.png"));
  ASSERT_TRUE(f.problem.empty()) << f.problem;
  const auto reference = read_reference_corners(kData / "AprilTag_detections.txt");
  ASSERT_EQ(reference.size(), 12u);
  ASSERT_EQ(f.tags.size(), reference.size());
  double max_px = 0.0;
  for (const auto& [id, corners] : reference) {
    for (int k = 0; k < 4; ++k) {
      const FeaturePoint* c = f.find({id, k});
      ASSERT_NE(c, nullptr) << "tag " << id << " corner " << k;
      // The file is (v, u), and raw AprilTag output: pixel centres at half-integers (apriltag_detector.hpp).
      const Eigen::Vector2d reference_px(corners[k].y() - 0.5, corners[k].x() - 0.5);
      const double error_px = (c->pixel() - reference_px).norm();
      // 0.044 px measured: ViSP runs the same detector, so only a changed convention moves this.
      EXPECT_LT(error_px, 0.1) << "tag " << id << " corner " << k;
      max_px = std::max(max_px, error_px);
    }
  }
  std::printf("photo: %zu tags, corner difference to ViSP's reference max %.4f px\n", f.tags.size(), max_px);
}

}  // namespace
}  // namespace esm
