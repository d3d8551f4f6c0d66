#pragma once
// Point features s and their derivatives with respect to the camera displacement.
//
// s stacks the normalised coordinates of N points: s = (x_1, y_1, ..., x_N, y_N), 2N entries.
// Each point also carries its depth Z (m) in the camera frame, which the interaction matrix needs.
//
// Parameterisation of the displacement: exponential coordinates xi = (v, w) of a motion of the
// camera expressed in its own frame, the camera moving to T * exp(xi). A fixed point P (camera
// frame) is then seen at P'(xi) = exp(xi)^-1 P, and the features are s(xi) = pi(P'(xi)).
//  - The interaction matrix is L = ds/dxi at xi = 0 (the paper's J, Sec. VI): s_dot = L xi.
//  - The Hessian H_k = d2 s_k / dxi2 at xi = 0, for Newton's law (paper eqs. 5-8).
// Both follow from P'(xi) = P - (v + w x P) + 1/2 w x (w x P + v) + O(|xi|^3).

#include <Eigen/Core>

#include "esm/se3.hpp"

namespace esm {

using InteractionMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6>;

struct PointFeatures {
  Eigen::Matrix2Xd xy;    // normalised coordinates, one column per point
  Eigen::VectorXd depth;  // Z (m) of each point in the camera frame

  PointFeatures() = default;
  explicit PointFeatures(Eigen::Index n) : xy(2, n), depth(n) {}
  Eigen::Index size() const { return xy.cols(); }
};

// The features of points given in the camera frame (columns). Allocates only if out has another size.
void project_points(const Eigen::Matrix3Xd& points_in_camera, PointFeatures& out);
PointFeatures project_points(const Eigen::Matrix3Xd& points_in_camera);

// The points of the camera frame back from their features: P = Z (x, y, 1).
Eigen::Vector3d back_project(const PointFeatures& features, Eigen::Index i);

// Lx = [-1/Z, 0, x/Z, xy, -(1+x^2), y],  Ly = [0, -1/Z, y/Z, 1+y^2, -xy, -x].
Eigen::Matrix<double, 2, 6> point_interaction_matrix(double x, double y, double depth);

// The 2N x 6 interaction matrix, rows in the order of s. L must already be 2N x 6.
void interaction_matrix(const PointFeatures& features, Eigen::Ref<InteractionMatrix> L);

struct PointHessians {
  Matrix6d x;  // d2 x / dxi2
  Matrix6d y;  // d2 y / dxi2
};

// H = A^T (d2 pi) A + sum_j (d pi / dP_j) Q_j, with A = dP'/dxi = [-I, [P]x] and Q_j the Hessian of
// the quadratic term of P'_j (see the header comment).
PointHessians point_hessians(double x, double y, double depth);

// sum_k H_k w_k over the 2N features, with w in the order of s: the second-order term of eqs. 5-6.
Matrix6d weighted_hessian_sum(const PointFeatures& features, const Eigen::Ref<const Eigen::VectorXd>& w);

}  // namespace esm
