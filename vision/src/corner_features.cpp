#include "esm/corner_features.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <Eigen/Cholesky>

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

// The tag's corners in its frame, in AprilTag's order, which is also the order SOLVEPNP_IPPE_SQUARE
// requires: (-s/2, s/2), (s/2, s/2), (s/2, -s/2), (-s/2, -s/2).
std::vector<cv::Point3d> object_points(double side) {
  std::vector<cv::Point3d> points;
  for (const Eigen::Vector3d& p : tag_corners(side)) points.emplace_back(p.x(), p.y(), p.z());
  return points;
}

// Gauss-Newton on the reprojection error in normalised coordinates. The Jacobian of the features with
// respect to a camera displacement xi is the interaction matrix L (point_features.hpp): s(xi) = s + L xi,
// so each step moves the camera by the least-squares xi and the tag by its inverse. IPPE fits the
// homography, not the reprojection error: on a fronto-parallel tag 0.5 m away with 0.1 px corner noise
// it left 0.9 px RMS, which these steps bring below the noise. cv::solvePnPRefineLM does the same at
// about 10 us per iteration for 4 points, as much as the rest of the features together.
Eigen::Isometry3d refine_pose(Eigen::Isometry3d T_camera_tag, const std::vector<cv::Point3d>& object,
                              const std::vector<cv::Point2d>& measured) {
  constexpr int kSteps = 3;
  for (int step = 0; step < kSteps; ++step) {
    Eigen::Matrix<double, 8, 6> L;
    Eigen::Matrix<double, 8, 1> e;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = T_camera_tag * Eigen::Vector3d(object[k].x, object[k].y, object[k].z);
      const double x = p.x() / p.z(), y = p.y() / p.z();
      L.middleRows<2>(2 * k) = point_interaction_matrix(x, y, p.z());
      e.segment<2>(2 * k) << measured[k].x - x, measured[k].y - y;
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

  for (std::size_t t = 0; t < kept.size(); ++t) {
    const TagDetection& d = *kept[t];
    const double side = *sizes.side(d.id);
    const std::vector<cv::Point3d> object = object_points(side);
    const std::vector<cv::Point2d> image(normalised.begin() + 4 * t, normalised.begin() + 4 * t + 4);
    cv::Vec3d rvec, tvec;
    cv::solvePnP(object, image, cv::Matx33d::eye(), cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE);
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);

    TagObservation tag;
    tag.id = d.id;
    tag.side = side;
    tag.hamming = d.hamming;
    tag.decision_margin = d.decision_margin;
    Eigen::Matrix3d R_eigen;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) R_eigen(i, j) = R(i, j);
    }
    tag.T_camera_tag.linear() = R_eigen;
    tag.T_camera_tag.translation() = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);
    tag.T_camera_tag = refine_pose(tag.T_camera_tag, object, image);
    const Eigen::AngleAxisd refined(tag.T_camera_tag.rotation());
    const Eigen::Vector3d r = refined.angle() * refined.axis();
    const Eigen::Vector3d position = tag.T_camera_tag.translation();
    std::vector<cv::Point2d> reprojected;
    cv::projectPoints(object, cv::Vec3d(r.x(), r.y(), r.z()), cv::Vec3d(position.x(), position.y(), position.z()), K,
                      camera.distortion, reprojected);
    double squared = 0.0;
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d e = reprojected[k] - pixels[4 * t + k];
      squared += e.dot(e);
      const Eigen::Vector3d p = tag.T_camera_tag * Eigen::Vector3d(object[k].x, object[k].y, object[k].z);
      const cv::Point2d& n = normalised[4 * t + k];
      out.corners.push_back({{d.id, k}, d.corners_px[k].x(), d.corners_px[k].y(), n.x, n.y, p.z()});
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
