#pragma once
// From detected tags to the features the controller uses: every corner keyed by (tag id, corner),
// in pixels, in normalised coordinates (undistorted) and with its depth from the tag's pose.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "esm/apriltag_detector.hpp"
#include "esm/camera_calibration.hpp"
#include "esm/feature_point.hpp"
#include "esm/point_features.hpp"
#include "esm/scene.hpp"

namespace esm {

// The tags the features are made of: the side of each id (metres, the black square). Other ids are
// ignored and counted, unless any_id_side is set (no scene at hand: every id, with that side).
struct TagSizes {
  std::map<int, double> side_by_id;
  std::optional<double> any_id_side;

  std::optional<double> side(int id) const;
};

// The scene's tags of this family.
TagSizes tag_sizes(const Scene& scene, const std::string& family);

struct TagObservation {
  int id = 0;
  double side = 0.0;
  Eigen::Isometry3d T_camera_tag = Eigen::Isometry3d::Identity();  // tag frame of scene.hpp
  double reprojection_error_px = 0.0;  // RMS over the 4 corners, distortion included
  int hamming = 0;
  float decision_margin = 0.0f;
};

// The features of one image: each corner's normalised coordinates come from cv::undistortPoints and
// its depth from the tag's pose.
struct ImageFeatures {
  std::int64_t utime = 0;
  std::string name;
  std::vector<TagObservation> tags;    // sorted by id
  std::vector<FeaturePoint> corners;  // sorted by key
  int unknown_ids = 0;    // detections of ids not in the tag table, ignored
  int duplicate_ids = 0;  // detections dropped because their id was seen more than once
  std::string problem;    // why the frame gave no features (unreadable, empty); empty otherwise
  std::vector<std::string> notes;  // what was converted or dropped on the way

  const FeaturePoint* find(const CornerKey& key) const;
};

// The features of these detections. Pose: from the homography of the undistorted corners, refined by
// Gauss-Newton on the reprojection error. An id detected twice is dropped altogether, since which
// one is the tag is unknowable.
ImageFeatures corner_features(const std::vector<TagDetection>& detections, const TagSizes& sizes,
                              const CameraCalibration& camera);

// The features for these keys, in their order, or nullopt if one of them was not seen: the
// current features matching desired ones from features_seen_from (scene.hpp).
std::optional<PointFeatures> point_features(const ImageFeatures& frame, std::span<const CornerKey> keys);

}  // namespace esm
