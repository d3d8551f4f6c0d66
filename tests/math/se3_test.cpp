#include "esm/se3.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <random>

namespace esm {
namespace {

Twist random_twist(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Twist xi;
  for (int i = 0; i < 6; ++i) xi(i) = u(rng);
  return xi;
}

TEST(Se3, LogInvertsExpForRotationsBelowPi) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    Twist xi = random_twist(rng, 1.5);
    if (xi.tail<3>().norm() > 3.0) continue;
    EXPECT_LT((log_se3(exp_se3(xi)) - xi).norm(), 1e-10) << xi.transpose();
  }
}

TEST(Se3, ExpIsExactNearZero) {
  const Twist xi = (Twist() << 1e-7, -2e-7, 3e-7, 4e-8, -1e-8, 2e-8).finished();
  const Eigen::Isometry3d T = exp_se3(xi);
  EXPECT_LT((log_se3(T) - xi).norm(), 1e-18);
  EXPECT_LT((T.translation() - xi.head<3>()).norm(), 1e-13);
}

TEST(Se3, ExpMatchesMatrixExponentialSeries) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Twist xi = random_twist(rng, 1.0);
    Eigen::Matrix4d hat = Eigen::Matrix4d::Zero();
    hat.topLeftCorner<3, 3>() = skew(xi.tail<3>());
    hat.topRightCorner<3, 1>() = xi.head<3>();
    Eigen::Matrix4d sum = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
    for (int k = 1; k < 40; ++k) {
      term = term * hat / k;
      sum += term;
    }
    EXPECT_LT((exp_se3(xi).matrix() - sum).norm(), 1e-12);
  }
}

// The twist is in the current camera frame: a forward velocity moves the camera along its own
// optical axis, wherever that axis points in the world.
TEST(Se3, IntegrationMovesAlongTheCurrentOpticalAxis) {
  const Eigen::Isometry3d T = pose_from_vector((Vector6d() << 1, 2, 3, 0, M_PI / 2, 0).finished());
  const Twist forward = (Twist() << 0, 0, 0.5, 0, 0, 0).finished();
  const Eigen::Isometry3d moved = integrate_twist(T, forward, 2.0);
  const Eigen::Vector3d expected = T.translation() + T.rotation().col(2) * 1.0;
  EXPECT_LT((moved.translation() - expected).norm(), 1e-12);
  EXPECT_NEAR(expected.x(), 2.0, 1e-12);  // the optical axis was turned to world +x
}

// Against an independent reference, Eigen's matrix exponential of the 4x4 twist, with rotation and
// translation together: a first-order integrator (T + T * hat * dt) fails this by about |xi dt|^2 / 2.
TEST(Se3, IntegrationIsTheMatrixExponentialOfTheTwistInTheCurrentFrame) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = exp_se3(random_twist(rng, 1.0));
    const Twist xi = random_twist(rng, 0.8);
    const double dt = 0.3;
    Eigen::Matrix4d hat = Eigen::Matrix4d::Zero();
    hat.topLeftCorner<3, 3>() = skew(xi.tail<3>());
    hat.topRightCorner<3, 1>() = xi.head<3>();
    const Eigen::Matrix4d expected = T.matrix() * (hat * dt).exp();
    EXPECT_LT((integrate_twist(T, xi, dt).matrix() - expected).norm(), 1e-12) << "trial " << trial;
  }
}

TEST(Se3, AdjointConjugatesTwists) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = exp_se3(random_twist(rng, 1.0));
    const Twist xi = random_twist(rng, 0.5);
    const Eigen::Isometry3d conjugated = T * exp_se3(xi) * T.inverse();
    EXPECT_LT((exp_se3(adjoint(T) * xi).matrix() - conjugated.matrix()).norm(), 1e-12);
  }
}

// A twist is its own exponential's fixed point: the step a camera took reads the same in the frame
// it arrived in.
TEST(Se3, ATwistIsInvariantUnderItsOwnAdjoint) {
  const Twist xi = (Twist() << 0.1, -0.2, 0.3, 0.4, 0.1, -0.3).finished();
  EXPECT_LT((adjoint(exp_se3(xi)) * xi - xi).norm(), 1e-14);
}

TEST(Se3, PoseVectorRoundTrips) {
  const Vector6d p = (Vector6d() << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6).finished();
  EXPECT_LT((pose_to_vector(pose_from_vector(p)) - p).norm(), 1e-12);
}

}  // namespace
}  // namespace esm
