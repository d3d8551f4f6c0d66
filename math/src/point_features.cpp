#include "esm/point_features.hpp"

namespace esm {

void project_points(const Eigen::Matrix3Xd& points_in_camera, PointFeatures& out) {
  const Eigen::Index n = points_in_camera.cols();
  if (out.size() != n) out = PointFeatures(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z = points_in_camera(2, i);
    out.xy.col(i) = points_in_camera.col(i).head<2>() / z;
    out.depth(i) = z;
  }
}

PointFeatures project_points(const Eigen::Matrix3Xd& points_in_camera) {
  PointFeatures out(points_in_camera.cols());
  project_points(points_in_camera, out);
  return out;
}

Eigen::Vector3d back_project(const PointFeatures& features, Eigen::Index i) {
  const double z = features.depth(i);
  return {features.xy(0, i) * z, features.xy(1, i) * z, z};
}

Eigen::Matrix<double, 2, 6> point_interaction_matrix(double x, double y, double depth) {
  const double inv_z = 1.0 / depth;
  Eigen::Matrix<double, 2, 6> L;
  L << -inv_z, 0.0, x * inv_z, x * y, -(1.0 + x * x), y,
       0.0, -inv_z, y * inv_z, 1.0 + y * y, -x * y, -x;
  return L;
}

// Column by column, as L is stored: the hot path of every control step.
void interaction_matrix(const PointFeatures& features, Eigen::Ref<InteractionMatrix> L) {
  const Eigen::Index n = features.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = features.xy(0, i), y = features.xy(1, i), inv_z = 1.0 / features.depth(i);
    const Eigen::Index r = 2 * i;
    L(r, 0) = -inv_z;
    L(r + 1, 0) = 0.0;
    L(r, 1) = 0.0;
    L(r + 1, 1) = -inv_z;
    L(r, 2) = x * inv_z;
    L(r + 1, 2) = y * inv_z;
    L(r, 3) = x * y;
    L(r + 1, 3) = 1.0 + y * y;
    L(r, 4) = -(1.0 + x * x);
    L(r + 1, 4) = -x * y;
    L(r, 5) = y;
    L(r + 1, 5) = -x;
  }
}

PointHessians point_hessians(double x, double y, double depth) {
  const Eigen::Vector3d P(x * depth, y * depth, depth);
  const double inv_z = 1.0 / depth;

  Eigen::Matrix<double, 3, 6> A;
  A << -Eigen::Matrix3d::Identity(), skew(P);

  // Hessians Q_j of the quadratic term 1/2 w x (w x P) + 1/2 w x v of P'_j.
  Matrix6d Q[3];
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(j);
    const Eigen::Matrix3d C = -skew(e);  // w^T C v = (w x v)_j
    Q[j].setZero();
    Q[j].block<3, 3>(3, 0) = 0.5 * C;
    Q[j].block<3, 3>(0, 3) = 0.5 * C.transpose();
    Q[j].block<3, 3>(3, 3) = 0.5 * (e * P.transpose() + P * e.transpose()) - P(j) * Eigen::Matrix3d::Identity();
  }

  // pi_x = X/Z and pi_y = Y/Z: gradients and Hessians with respect to P.
  const Eigen::Vector3d grad_x(inv_z, 0.0, -x * inv_z);
  const Eigen::Vector3d grad_y(0.0, inv_z, -y * inv_z);
  Eigen::Matrix3d hess_x = Eigen::Matrix3d::Zero();
  hess_x(0, 2) = hess_x(2, 0) = -inv_z * inv_z;
  hess_x(2, 2) = 2.0 * x * inv_z * inv_z;
  Eigen::Matrix3d hess_y = Eigen::Matrix3d::Zero();
  hess_y(1, 2) = hess_y(2, 1) = -inv_z * inv_z;
  hess_y(2, 2) = 2.0 * y * inv_z * inv_z;

  PointHessians H;
  H.x = A.transpose() * hess_x * A;
  H.y = A.transpose() * hess_y * A;
  for (int j = 0; j < 3; ++j) {
    H.x += grad_x(j) * Q[j];
    H.y += grad_y(j) * Q[j];
  }
  return H;
}

Matrix6d weighted_hessian_sum(const PointFeatures& features, const Eigen::Ref<const Eigen::VectorXd>& w) {
  Matrix6d sum = Matrix6d::Zero();
  for (Eigen::Index i = 0; i < features.size(); ++i) {
    const PointHessians H = point_hessians(features.xy(0, i), features.xy(1, i), features.depth(i));
    sum += w(2 * i) * H.x + w(2 * i + 1) * H.y;
  }
  return sum;
}

}  // namespace esm
