#include "esm/corner_features.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace esm {

std::optional<double> TagSizes::side(int id) const {
  if (auto it = side_by_id.find(id); it != side_by_id.end()) return it->second;
  return any_id_side;
}

TagSizes tag_sizes(const Scene& scene, const std::string& family) {
  TagSizes sizes;
  for (const Tag& tag : scene.tags) {
    if (tag.family == family) sizes.side_by_id[tag.id] = tag.side;
  }
  return sizes;
}

const FeaturePoint* ImageFeatures::find(const CornerKey& key) const {
  auto it = std::lower_bound(corners.begin(), corners.end(), key,
                             [](const FeaturePoint& c, const CornerKey& k) { return c.key < k; });
  return it != corners.end() && it->key == key ? &*it : nullptr;
}

namespace {

using Corners = std::array<Eigen::Vector2d, 4>;

// The tag's pose from the homography that maps its corners, on the tag plane z = 0, to their
// normalised image coordinates: (x, y, 1) ~ [r1 r2 t] (X, Y, 1) (Zhang's decomposition), the nearest
// rotation taken by the SVD. Exact on exact corners; the Gauss-Newton steps then fit noisy ones.
// cv::solvePnP with SOLVEPNP_IPPE_SQUARE, before it, gave the same accuracy after those steps
// (docs/vision-accuracy.md) for 8 us a tag: most of what the pipeline added to detection with 16 tags
// in view (docs/benchmarks.md, "Vision").
Eigen::Isometry3d pose_from_homography(const std::array<Eigen::Vector3d, 4>& object, const Corners& image) {
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double X = object[k].x(), Y = object[k].y(), x = image[k].x(), y = image[k].y();
    A.row(2 * k) << X, Y, 1, 0, 0, 0, -x * X, -x * Y;
    A.row(2 * k + 1) << 0, 0, 0, X, Y, 1, -y * X, -y * Y;
    b.segment<2>(2 * k) << x, y;
  }
  const Eigen::Matrix<double, 8, 1> h = A.partialPivLu().solve(b);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;  // H(2, 2) ~ t_z > 0 for a tag in front
  const double scale = 2.0 / (H.col(0).norm() + H.col(1).norm());
  Eigen::Matrix3d R;
  R.col(0) = scale * H.col(0);
  R.col(1) = scale * H.col(1);
  R.col(2) = R.col(0).cross(R.col(1));
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = scale * H.col(2);
  return T;
}

// Gauss-Newton on the reprojection error in normalised coordinates. The Jacobian of the features with
// respect to a camera displacement xi is the interaction matrix L (point_features.hpp): s(xi) = s + L xi,
// so each step moves the camera by the least-squares xi and the tag by its inverse. A pose from the
// homography fits the homography, not the reprojection error: IPPE's, on a fronto-parallel tag 0.5 m
// away with 0.1 px corner noise, left 0.9 px RMS, which these steps bring below the noise. cv::solvePnPRefineLM does the same at
// about 10 us per iteration for 4 points, as much as the rest of the features together.
Eigen::Isometry3d refine_pose(Eigen::Isometry3d T_camera_tag, const std::array<Eigen::Vector3d, 4>& object,
                              const Corners& measured) {
  constexpr int kSteps = 3;
  for (int step = 0; step < kSteps; ++step) {
    Eigen::Matrix<double, 8, 6> L;
    Eigen::Matrix<double, 8, 1> e;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = T_camera_tag * object[k];
      const double x = p.x() / p.z(), y = p.y() / p.z();
      L.middleRows<2>(2 * k) = point_interaction_matrix(x, y, p.z());
      e.segment<2>(2 * k) << measured[k].x() - x, measured[k].y() - y;
    }
    const Twist xi = (L.transpose() * L).ldlt().solve(L.transpose() * e);
    T_camera_tag = exp_se3(xi).inverse() * T_camera_tag;
  }
  return T_camera_tag;
}

}  // namespace

ImageFeatures corner_features(const std::vector<TagDetection>& detections, const TagSizes& sizes,
                              const CameraCalibration& camera) {
  ImageFeatures out;
  std::map<int, int> seen;
  for (const TagDetection& d : detections) ++seen[d.id];
  for (const auto& [id, count] : seen) {
    if (!sizes.side(id)) {
      out.unknown_ids += count;
      out.notes.push_back("tag id " + std::to_string(id) + " is not in the scene: ignored");
    } else if (count > 1) {
      out.duplicate_ids += count;
      out.notes.push_back("tag id " + std::to_string(id) + " seen " + std::to_string(count) + " times: all dropped");
    }
  }
  std::vector<const TagDetection*> kept;
  for (const TagDetection& d : detections) {
    if (seen[d.id] == 1 && sizes.side(d.id)) kept.push_back(&d);
  }
  if (kept.empty()) return out;

  const PinholeCamera& c = camera.pinhole;
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  std::vector<cv::Point2d> pixels;
  pixels.reserve(kept.size() * 4);
  for (const TagDetection* d : kept) {
    for (const Eigen::Vector2d& p : d->corners_px) pixels.emplace_back(p.x(), p.y());
  }
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(pixels, normalised, K, camera.distortion);

  const bool distorted = camera.has_distortion();
  for (std::size_t t = 0; t < kept.size(); ++t) {
    const TagDetection& d = *kept[t];
    const double side = *sizes.side(d.id);
    const std::array<Eigen::Vector3d, 4> object = tag_corners(side);
    Corners image;
    for (int k = 0; k < 4; ++k) image[k] = {normalised[4 * t + k].x, normalised[4 * t + k].y};
    TagObservation tag;
    tag.id = d.id;
    tag.side = side;
    tag.hamming = d.hamming;
    tag.decision_margin = d.decision_margin;
    tag.T_camera_tag = refine_pose(pose_from_homography(object, image), object, image);
    std::array<Eigen::Vector3d, 4> in_camera;
    for (int k = 0; k < 4; ++k) in_camera[k] = tag.T_camera_tag * object[k];
    std::array<Eigen::Vector2d, 4> reprojected;
    if (distorted) {
      std::vector<cv::Point3d> points;
      for (const Eigen::Vector3d& p : in_camera) points.emplace_back(p.x(), p.y(), p.z());
      std::vector<cv::Point2d> projected;
      cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), K, camera.distortion, projected);
      for (int k = 0; k < 4; ++k) reprojected[k] = {projected[k].x, projected[k].y};
    } else {
      for (int k = 0; k < 4; ++k) reprojected[k] = normalised_to_pixel(c, in_camera[k].hnormalized());
    }
    double squared = 0.0;
    for (int k = 0; k < 4; ++k) {
      squared += (reprojected[k] - d.corners_px[k]).squaredNorm();
      out.corners.push_back({{d.id, k}, d.corners_px[k].x(), d.corners_px[k].y(), image[k].x(), image[k].y(),
                             in_camera[k].z()});
    }
    tag.reprojection_error_px = std::sqrt(squared / 4.0);
    out.tags.push_back(tag);
  }
  std::sort(out.tags.begin(), out.tags.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  std::sort(out.corners.begin(), out.corners.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  return out;
}

std::optional<PointFeatures> point_features(const ImageFeatures& frame, std::span<const CornerKey> keys) {
  PointFeatures features(static_cast<Eigen::Index>(keys.size()));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const FeaturePoint* c = frame.find(keys[i]);
    if (!c) return std::nullopt;
    features.xy.col(static_cast<Eigen::Index>(i)) = c->normalised();
    features.depth(static_cast<Eigen::Index>(i)) = c->z;
  }
  return features;
}

}  // namespace esm
