#pragma once
// Rank-revealing pseudo-inverse of a tall m x Dim matrix J, through its Dim x Dim Gram matrix.
//
// J+ = (J^T J)+ J^T, and (J^T J)+ = V diag(1/lambda_i) V^T over the eigenvalues lambda_i = sigma_i^2 of
// J^T J that pass the threshold. A singular value counts when sigma_i >= tau * sigma_max, that is
// lambda_i >= tau^2 * lambda_max, with tau = kPseudoInverseThreshold by default (ViSP's 1e-6).
//
// Why the Gram matrix: it is Dim x Dim whatever the number of rows, so the decomposition is
// fixed-size, allocation-free and constant-time; forming J^T J is linear in m. The price is that
// singular values are resolved only down to about sqrt(eps) * sigma_max = 1.5e-8 * sigma_max, which
// is why tau must stay well above that; 1e-6 does.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace esm {

inline constexpr double kPseudoInverseThreshold = 1e-6;

template <int Dim>
class GramPseudoInverse {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;

  // gram = J^T J (symmetric positive semi-definite).
  void compute(const Matrix& gram, double threshold = kPseudoInverseThreshold) {
    solver_.compute(gram);
    const Vector& lambda = solver_.eigenvalues();  // ascending
    const double cutoff = threshold * threshold * lambda(Dim - 1);
    rank_ = 0;
    for (int i = 0; i < Dim; ++i) {
      const bool kept = lambda(i) > 0.0 && lambda(i) >= cutoff;
      inverse_eigenvalues_(i) = kept ? 1.0 / lambda(i) : 0.0;
      rank_ += kept ? 1 : 0;
    }
  }

  int rank() const { return rank_; }
  bool full_rank() const { return rank_ == Dim; }

  // (J^T J)+ b; with b = J^T e this is J+ e.
  Vector solve(const Vector& b) const {
    const Matrix& V = solver_.eigenvectors();
    return V * inverse_eigenvalues_.cwiseProduct(V.transpose() * b);
  }

  // (J^T J)+ itself.
  Matrix inverse() const {
    const Matrix& V = solver_.eigenvectors();
    return V * inverse_eigenvalues_.asDiagonal() * V.transpose();
  }

  // The first Dim - rank() columns span the null space of J: the directions it cannot see.
  const Matrix& eigenvectors() const { return solver_.eigenvectors(); }

 private:
  Eigen::SelfAdjointEigenSolver<Matrix> solver_;
  Vector inverse_eigenvalues_ = Vector::Zero();
  int rank_ = 0;
};

}  // namespace esm
