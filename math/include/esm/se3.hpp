#pragma once
// Rigid motions of the camera.
//
// Conventions, used everywhere in esmservo:
//  - A twist is the 6-vector xi = (v, w): linear velocity v (m/s) then angular velocity w (rad/s),
//    both expressed in the *current* camera frame (the paper's v, Sec. VI).
//  - A pose T_ac maps coordinates in frame c to frame a: p_a = T_ac * p_c.
//  - Applying a twist for dt moves the camera in its own frame:  T_wc <- T_wc * exp(xi * dt).
//  - A pose written as a 6-vector is (t, r): translation in metres, then the rotation vector
//    r = theta * axis in radians (exponential coordinates of SO(3)), so R = exp([r]x).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace esm {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Twist = Vector6d;

// [a]x, so that [a]x b = a x b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

// exp: se(3) -> SE(3), in closed form:  R = exp([w]x),  t = V(w) v,
// V = I + (1 - cos th)/th^2 [w]x + (th - sin th)/th^3 [w]x^2,  th = |w|.
Eigen::Isometry3d exp_se3(const Twist& xi);

// log: SE(3) -> se(3), the inverse of exp_se3 for rotations of angle < pi.
Twist log_se3(const Eigen::Isometry3d& T);

// Ad_T, which carries twists from frame b to frame a for T = T_ab:  xi_a = Ad_T xi_b, and
// T exp(xi_b) T^-1 = exp(Ad_T xi_b). In (v, w) order: Ad_T = [R, [t]x R; 0, R]. Covectors on twists
// (gradients) go the other way: g_b = Ad_T^T g_a.
Matrix6d adjoint(const Eigen::Isometry3d& T);

// T <- T * exp(xi * dt): the camera moves with the twist xi, held for dt seconds, in its own frame.
Eigen::Isometry3d integrate_twist(const Eigen::Isometry3d& T, const Twist& xi, double dt);

// (t, r) with r the rotation vector, see the conventions above.
Eigen::Isometry3d pose_from_vector(const Vector6d& translation_rotation);
Vector6d pose_to_vector(const Eigen::Isometry3d& T);

}  // namespace esm
