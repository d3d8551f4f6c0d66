#pragma once
// Shared scenes for the control tests: points of a target seen from a camera pose.

#include <Eigen/Core>

#include "esm/point_features.hpp"
#include "esm/se3.hpp"

namespace esm::testing {

// Six points on a plane parallel to the image at 1 m, not symmetric, in the desired camera frame.
inline Eigen::Matrix3Xd target_points() {
  Eigen::Matrix3Xd P(3, 6);
  P << -0.10, 0.12, 0.10, -0.11, 0.02, -0.03,
       -0.10, -0.09, 0.11, 0.10, 0.05, -0.04,
        1.00, 1.00, 1.00, 1.00, 1.00, 1.00;
  return P;
}

// The features of the target seen by a camera at pose T (camera in the desired frame).
inline PointFeatures seen_from(const Eigen::Isometry3d& T, const Eigen::Matrix3Xd& points = target_points()) {
  return project_points(T.inverse() * points);
}

inline Eigen::Isometry3d pose(double tx, double ty, double tz, double rx, double ry, double rz) {
  return pose_from_vector((Vector6d() << tx, ty, tz, rx, ry, rz).finished());
}

}  // namespace esm::testing
