#include "esm/point_features.hpp"

#include <gtest/gtest.h>

#include <random>

namespace esm {
namespace {

// The true features of camera-frame point P after the camera moved by xi: pi(exp(xi)^-1 P).
Eigen::Vector2d moved_projection(const Eigen::Vector3d& P, const Twist& xi) {
  const Eigen::Vector3d p = exp_se3(xi).inverse() * P;
  return p.head<2>() / p.z();
}

std::vector<Eigen::Vector3d> sample_points() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> lateral(-0.4, 0.4), depth(0.5, 2.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) points.emplace_back(lateral(rng), lateral(rng), depth(rng));
  return points;
}

TEST(PointFeatures, InteractionMatrixIsTheDerivativeOfTheTrueProjection) {
  constexpr double h = 1e-6;
  for (const Eigen::Vector3d& P : sample_points()) {
    const Eigen::Matrix<double, 2, 6> L = point_interaction_matrix(P.x() / P.z(), P.y() / P.z(), P.z());
    for (int j = 0; j < 6; ++j) {
      const Twist e = Twist::Unit(j) * h;
      const Eigen::Vector2d numeric = (moved_projection(P, e) - moved_projection(P, -e)) / (2 * h);
      EXPECT_LT((L.col(j) - numeric).norm(), 1e-8) << "column " << j << " at " << P.transpose();
    }
  }
}

TEST(PointFeatures, HessiansAreTheSecondDerivativesOfTheTrueProjection) {
  constexpr double h = 1e-4;
  for (const Eigen::Vector3d& P : sample_points()) {
    const PointHessians H = point_hessians(P.x() / P.z(), P.y() / P.z(), P.z());
    EXPECT_LT((H.x - H.x.transpose()).norm(), 1e-12);
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b) {
        const Twist ea = Twist::Unit(a) * h, eb = Twist::Unit(b) * h;
        const Eigen::Vector2d numeric = (moved_projection(P, ea + eb) - moved_projection(P, ea - eb) -
                                         moved_projection(P, eb - ea) + moved_projection(P, -ea - eb)) /
                                        (4 * h * h);
        EXPECT_NEAR(H.x(a, b), numeric.x(), 1e-6) << a << "," << b << " at " << P.transpose();
        EXPECT_NEAR(H.y(a, b), numeric.y(), 1e-6) << a << "," << b << " at " << P.transpose();
      }
    }
  }
}

TEST(PointFeatures, StackedInteractionMatrixFollowsTheOrderOfS) {
  Eigen::Matrix3Xd points(3, 2);
  points << 0.1, -0.2, 0.2, 0.3, 1.0, 2.0;
  const PointFeatures f = project_points(points);
  InteractionMatrix L(4, 6);
  interaction_matrix(f, L);
  EXPECT_EQ(L.row(2), point_interaction_matrix(-0.1, 0.15, 2.0).row(0));
  EXPECT_EQ(L.row(3), point_interaction_matrix(-0.1, 0.15, 2.0).row(1));
  EXPECT_LT((back_project(f, 1) - points.col(1)).norm(), 1e-15);
}

TEST(PointFeatures, WeightedHessianSumWeighsEachCoordinate) {
  Eigen::Matrix3Xd points(3, 2);
  points << 0.1, -0.2, 0.2, 0.3, 1.0, 2.0;
  const PointFeatures f = project_points(points);
  const Eigen::Vector4d w(1.0, -2.0, 0.5, 3.0);
  const PointHessians h0 = point_hessians(0.1, 0.2, 1.0), h1 = point_hessians(-0.1, 0.15, 2.0);
  const Matrix6d expected = h0.x - 2.0 * h0.y + 0.5 * h1.x + 3.0 * h1.y;
  EXPECT_LT((weighted_hessian_sum(f, w) - expected).norm(), 1e-12);
}

}  // namespace
}  // namespace esm
