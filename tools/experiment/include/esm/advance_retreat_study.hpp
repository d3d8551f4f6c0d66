#pragma once
// The advance/retreat study of Sec. VI: the camera starts rotated by rz about its optical axis
// (tz = 0) in front of a planar target parallel to the image, and each law must undo the rotation.
// The ideal path is a pure rotation: a straight line along rz at tz = 0 in the (tz, rz) plane.

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <string_view>

#include "esm/se3.hpp"

namespace esm {

// The six starts of Figs. 2-5 (a): rz in {pi/6, pi/3, pi/2, 2pi/3, 5pi/6, pi}.
inline constexpr std::array<double, 6> kSweepRotations{std::numbers::pi / 6, std::numbers::pi / 3,
                                                       std::numbers::pi / 2, 2 * std::numbers::pi / 3,
                                                       5 * std::numbers::pi / 6, std::numbers::pi};
// The start of the detail plots, Figs. 2-5 (c, d).
inline constexpr double kDetailRotation = std::numbers::pi / 4;

// The laws of Figs. 2-5: constant and varying JPC, MJPC, PMJC.
inline constexpr std::array<std::string_view, 4> kSweepLaws{"jp-desired", "jp-current", "mjp", "pmj"};

// (t, r) of a camera rotated by rz about its optical axis, at (0, 0, tz).
Vector6d tz_rz_pose(double tz, double rz);

// cost(i, j) = feature_cost(target, tz_rz_pose(tz(i), rz(j))): the isolines of Figs. 2-5 (a).
Eigen::MatrixXd cost_over_tz_rz(const Eigen::Matrix3Xd& target, const Eigen::VectorXd& tz, const Eigen::VectorXd& rz);

}  // namespace esm
