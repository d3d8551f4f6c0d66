#include "esm/advance_retreat_study.hpp"

#include "esm/ibvs_simulation.hpp"

namespace esm {

Vector6d tz_rz_pose(double tz, double rz) {
  Vector6d pose;
  pose << 0.0, 0.0, tz, 0.0, 0.0, rz;
  return pose;
}

Eigen::MatrixXd cost_over_tz_rz(const Eigen::Matrix3Xd& target, const Eigen::VectorXd& tz, const Eigen::VectorXd& rz) {
  Eigen::MatrixXd cost(tz.size(), rz.size());
  for (Eigen::Index i = 0; i < tz.size(); ++i) {
    for (Eigen::Index j = 0; j < rz.size(); ++j) cost(i, j) = feature_cost(target, tz_rz_pose(tz(i), rz(j)));
  }
  return cost;
}

}  // namespace esm
