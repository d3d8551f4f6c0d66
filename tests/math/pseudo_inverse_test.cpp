#include "esm/pseudo_inverse.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <random>

namespace esm {
namespace {

using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, 6>;

// A 12 x 6 matrix with the given singular values.
Jacobian with_singular_values(const Eigen::Matrix<double, 6, 1>& sigma, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::Random(12, 6)).householderQ() *
                            Eigen::MatrixXd::Identity(12, 6);
  const Eigen::Matrix<double, 6, 6> V =
      Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(Eigen::Matrix<double, 6, 6>::Random()).householderQ();
  return U * sigma.asDiagonal() * V.transpose();
}

// The reference: SVD of J itself, singular values below tau * sigma_max dropped.
Eigen::Matrix<double, 6, 1> svd_solve(const Jacobian& J, const Eigen::VectorXd& e, double tau) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(tau);
  return svd.solve(e);
}

TEST(PseudoInverse, MatchesTheTruncatedSvdOnEitherSideOfTheThreshold) {
  const Eigen::VectorXd e = Eigen::VectorXd::Random(12);
  // The smallest singular value, relative to the largest: far above, just above, just below and far below tau.
  for (double ratio : {1e-1, 1e-3, 3e-6, 1.5e-6, 6e-7, 1e-9, 0.0}) {
    Eigen::Matrix<double, 6, 1> sigma;
    sigma << 2.0, 1.5, 1.0, 0.7, 0.3, 2.0 * ratio;
    const Jacobian J = with_singular_values(sigma, 5);
    GramPseudoInverse<6> pinv;
    pinv.compute(J.transpose() * J);
    EXPECT_EQ(pinv.rank(), ratio >= 1e-6 ? 6 : 5) << ratio;
    const Eigen::Matrix<double, 6, 1> expected = svd_solve(J, e, 1e-6);
    const Eigen::Matrix<double, 6, 1> got = pinv.solve(J.transpose() * e);
    // The Gram matrix squares the condition number: relative accuracy ~ eps / ratio^2.
    const double tolerance = ratio >= 1e-3 ? 1e-9 : 1e-3;
    EXPECT_LT((got - expected).norm(), tolerance * expected.norm()) << ratio;
  }
}

TEST(PseudoInverse, InverseIsThePseudoInverseOfTheGramMatrix) {
  for (double ratio : {1e-2, 1e-8}) {
    Eigen::Matrix<double, 6, 1> sigma;
    sigma << 3.0, 2.0, 1.0, 0.5, 0.4, ratio;
    const Jacobian J = with_singular_values(sigma, 9);
    const Eigen::Matrix<double, 6, 6> G = J.transpose() * J;
    GramPseudoInverse<6> pinv;
    pinv.compute(G);
    const Eigen::Matrix<double, 6, 6> P = pinv.inverse();
    EXPECT_LT((G * P * G - G).norm(), 1e-9 * G.norm()) << ratio;  // Moore-Penrose conditions
    EXPECT_LT((P * G * P - P).norm(), 1e-9 * P.norm()) << ratio;
  }
}

TEST(PseudoInverse, NullSpaceIsWhatTheMatrixCannotSee) {
  Jacobian J = Jacobian::Random(12, 6);
  J.col(2) = 0.5 * J.col(0) - J.col(4);  // J (0.5, 0, -1, 0, -1, 0) = 0
  GramPseudoInverse<6> pinv;
  pinv.compute(J.transpose() * J);
  ASSERT_EQ(pinv.rank(), 5);
  const Eigen::Matrix<double, 6, 1> n = pinv.null_space().col(0);
  EXPECT_LT((J * n).norm(), 1e-12);
  EXPECT_NEAR(std::abs(n.dot(Eigen::Matrix<double, 6, 1>(0.5, 0, -1, 0, -1, 0).normalized())), 1.0, 1e-12);
}

TEST(PseudoInverse, ZeroMatrixHasRankZeroAndSolvesToZero) {
  GramPseudoInverse<6> pinv;
  pinv.compute(Eigen::Matrix<double, 6, 6>::Zero());
  EXPECT_EQ(pinv.rank(), 0);
  EXPECT_EQ(pinv.solve(Eigen::Matrix<double, 6, 1>::Ones()).norm(), 0.0);
}

}  // namespace
}  // namespace esm
