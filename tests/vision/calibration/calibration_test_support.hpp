#pragma once
// Shared by the calibration tests: a camera with known intrinsics, an AprilGrid, and views of it from
// poses a person calibrating would take (tilted, near and far, the target pushed into the corners).

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "esm/calibration_target.hpp"
#include "esm/camera_calibration.hpp"
#include "esm/renderer.hpp"
#include "esm/se3.hpp"
#include "esm/target_detection.hpp"

namespace esm::test {

inline Eigen::Isometry3d pose(double tx, double ty, double tz, double rx, double ry, double rz) {
  Vector6d v;
  v << tx, ty, tz, rx, ry, rz;
  return pose_from_vector(v);
}

// The words an std::invalid_argument from f carries, or "" when f does not throw one.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A rig that moves between places: 1 s of motion (slerp and lerp) from the previous place, then 1 s
// still at each; at time t (s) from the first.
inline Eigen::Isometry3d pose_between_places(const std::vector<Eigen::Isometry3d>& places, double t) {
  const int k = std::min(static_cast<int>(t / 2.0), static_cast<int>(places.size()) - 1);
  const double f = std::clamp(t - 2.0 * k, 0.0, 1.0);
  const Eigen::Isometry3d& from = places[k == 0 ? 0 : k - 1];
  const Eigen::Isometry3d& to = places[k];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(from.linear()).slerp(f, Eigen::Quaterniond(to.linear())).toRotationMatrix();
  T.translation() = (1 - f) * from.translation() + f * to.translation();
  return T;
}

inline CameraCalibration true_camera(bool distorted) {
  CameraCalibration camera;
  camera.pinhole = {612.0, 608.0, 322.3, 236.8, 640, 480};
  if (distorted) camera.distortion = {-0.21, 0.06, 0.0, 0.0, 0.0};
  return camera;
}

// 6 x 8 tags of 30 mm, 9 mm apart (Kalibr's 0.3 ratio): 0.31 m x 0.23 m.
inline AprilGrid test_grid() { return make_aprilgrid(6, 8, 0.03, 0.009); }

inline Eigen::Vector3d grid_centre(const AprilGrid& grid) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const GridTag& t : grid.tags) c += Eigen::Vector3d(t.x, t.y, 0.0) / static_cast<double>(grid.tags.size());
  return c;
}

// A camera distance d from the point `aim` of the target, its optical axis tilted by `tilt` from the
// target's normal (about an axis in the target plane at angle `azimuth`), rolled about its axis, then
// panned by (pan_x, pan_y) rad so that the target moves off the image centre. T_world_target = identity.
inline Eigen::Isometry3d view_pose(const Eigen::Vector3d& aim, double d, double tilt, double azimuth, double roll,
                                   double pan_x, double pan_y) {
  const Eigen::Vector3d tilt_axis(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Eigen::Matrix3d R_tilt = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix();
  // Identity: the camera looks along the target's +z (into it), upright; then tilted, rolled, panned.
  const Eigen::Matrix3d R = R_tilt * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(pan_y, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                            Eigen::AngleAxisd(pan_x, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  // The camera sits on the tilted normal through aim; the pan then turns it away from aim.
  T.translation() = aim - d * (R_tilt * Eigen::Vector3d::UnitZ());
  return T;
}

inline std::vector<Eigen::Isometry3d> calibration_poses(const AprilGrid& grid, int count, unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d centre = grid_centre(grid);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d aim = centre + Eigen::Vector3d(uniform(-0.05, 0.05), uniform(-0.04, 0.04), 0.0);
    const double d = uniform(0.32, 0.55);
    const double tilt = uniform(10.0, 40.0) * std::numbers::pi / 180.0;
    const double pan = 0.12 + 0.12 * (i % 3);  // rad: the target towards an image corner, more or less
    const double corner = (i % 4) * std::numbers::pi / 2.0 + std::numbers::pi / 4.0;
    poses.push_back(view_pose(aim, d, tilt, uniform(0.0, 2.0 * std::numbers::pi), uniform(-0.4, 0.4),
                              pan * std::cos(corner), pan * std::sin(corner)));
  }
  return poses;
}

inline std::vector<TargetView> rendered_views(const AprilGrid& grid, const CameraCalibration& camera,
                                              const std::vector<Eigen::Isometry3d>& poses, const RenderOptions& options) {
  Renderer renderer(options);
  TargetDetector detector(grid);
  const Scene scene = aprilgrid_scene(grid, camera);
  std::vector<TargetView> views;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    views.push_back(detector.detect(renderer.render(scene, poses[i]), "view " + std::to_string(i)));
  }
  return views;
}

}  // namespace esm::test
