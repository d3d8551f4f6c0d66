#include "esm/se3.hpp"

#include <cmath>

namespace esm {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return m;
}

namespace {

// Below this angle the closed forms lose precision to cancellation, and the Taylor series
// to second order is exact to double precision.
constexpr double kSmallAngle = 1e-5;

// V(w) of exp_se3, the left Jacobian of SO(3).
Eigen::Matrix3d left_jacobian_so3(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  const double theta2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / theta2 * W +
         (theta - std::sin(theta)) / (theta2 * theta) * W * W;
}

// V(w)^-1 = I - [w]x/2 + (1/th^2)(1 - th sin th / (2(1 - cos th))) [w]x^2.
Eigen::Matrix3d inverse_left_jacobian_so3(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (theta < kSmallAngle) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  const double theta2 = theta * theta;
  const double c = (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / theta2;
  return Eigen::Matrix3d::Identity() - 0.5 * W + c * W * W;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  if (theta < kSmallAngle) {
    const Eigen::Matrix3d W = skew(w);
    return Eigen::Matrix3d::Identity() + W + 0.5 * W * W;
  }
  return Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
}

}  // namespace

Eigen::Isometry3d exp_se3(const Twist& xi) {
  const Eigen::Vector3d v = xi.head<3>();
  const Eigen::Vector3d w = xi.tail<3>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = exp_so3(w);
  T.translation() = left_jacobian_so3(w) * v;
  return T;
}

Twist log_se3(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd aa(T.rotation());
  const Eigen::Vector3d w = aa.angle() * aa.axis();
  Twist xi;
  xi.head<3>() = inverse_left_jacobian_so3(w) * T.translation();
  xi.tail<3>() = w;
  return xi;
}

Matrix6d adjoint(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.rotation();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = skew(T.translation()) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

Eigen::Isometry3d integrate_twist(const Eigen::Isometry3d& T, const Twist& xi, double dt) {
  return T * exp_se3(xi * dt);
}

Eigen::Isometry3d pose_from_vector(const Vector6d& translation_rotation) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = translation_rotation.head<3>();
  T.linear() = exp_so3(translation_rotation.tail<3>());
  return T;
}

Vector6d pose_to_vector(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd aa(T.rotation());
  Vector6d out;
  out.head<3>() = T.translation();
  out.tail<3>() = aa.angle() * aa.axis();
  return out;
}

}  // namespace esm
