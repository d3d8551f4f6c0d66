#pragma once
// The desired features s*: what the camera should see at the goal, named by (tag id, corner).
// Either computed from the scene and a desired pose, or taught by showing: the features a camera saw
// at the goal, saved to a file by `tools/esm teach` (esm-teach).
//
// Teach file: text, '#' comments, one point per line:  tag_id corner u_px v_px x y z_m
// written with 17 significant digits so that a file read back gives the same doubles.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "esm/feature_frame.hpp"
#include "esm/scene.hpp"

namespace esm {

// Sorted by key, no key twice.
using DesiredFeatures = std::vector<FeaturePoint>;

// The corners the scene's camera sees from T_world_camera, ideal pinhole (no distortion). Throws
// std::invalid_argument when fewer than min_points are visible.
DesiredFeatures desired_from_scene(const Scene& scene, const Eigen::Isometry3d& T_world_camera, int min_points = 4);

// Throws std::runtime_error naming the file and line.
DesiredFeatures load_desired_features(const std::string& path);
void save_desired_features(const std::string& path, const DesiredFeatures& desired);

// Sorts by key; throws std::invalid_argument on a duplicate key, a bad corner, a non-finite value or Z <= 0.
void normalise(DesiredFeatures& desired);

}  // namespace esm
