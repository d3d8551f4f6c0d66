#pragma once
// Rank-revealing pseudo-inverse of a tall m x Dim matrix J, through its Dim x Dim Gram matrix.
//
// J+ = (J^T J)+ J^T, and (J^T J)+ = V diag(1/lambda_i) V^T over the eigenvalues lambda_i = sigma_i^2 of
// G = J^T J that pass the threshold. A singular value counts when sigma_i >= tau * sigma_max, that is
// lambda_i >= tau^2 * lambda_max, with tau = kPseudoInverseThreshold by default (ViSP's 1e-6).
//
// Why the Gram matrix: it is Dim x Dim whatever the number of rows, so the decomposition is
// fixed-size, allocation-free and constant-time; forming J^T J is linear in m. The price is that
// singular values are resolved only down to about sqrt(eps) * sigma_max = 1.5e-8 * sigma_max, which
// is why tau must stay well above that; 1e-6 does.
//
// Why two paths: the eigen-decomposition costs about ten times a Cholesky factorisation. With
// G = L L^T, lambda_min = 1 / |L^-1|_2^2 >= 1 / |L^-1|_F^2 and lambda_max <= trace(G), so when
// 1 / |L^-1|_F^2 >= tau^2 trace(G) every singular value provably passes and G+ = G^-1 comes from the
// Cholesky factor. Otherwise (within a factor of about 6 of the threshold, or singular) the
// eigen-decomposition decides, exactly as documented above.

#include <Eigen/Cholesky>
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
    const double tau2 = threshold * threshold;
    cholesky_.compute(gram);
    if (cholesky_.info() == Eigen::Success) {
      inverse_factor_ = cholesky_.matrixL().solve(Matrix::Identity());
      if (1.0 / inverse_factor_.squaredNorm() >= tau2 * gram.trace()) {
        certified_full_rank_ = true;
        rank_ = Dim;
        return;
      }
    }
    certified_full_rank_ = false;
    eigen_.compute(gram);
    const Vector& lambda = eigen_.eigenvalues();  // ascending
    const double cutoff = tau2 * lambda(Dim - 1);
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
    if (certified_full_rank_) return cholesky_.solve(b);
    const Matrix& V = eigen_.eigenvectors();
    return V * inverse_eigenvalues_.cwiseProduct(V.transpose() * b);
  }

  // (J^T J)+ itself.
  Matrix inverse() const {
    if (certified_full_rank_) return inverse_factor_.transpose() * inverse_factor_;
    const Matrix& V = eigen_.eigenvectors();
    return V * inverse_eigenvalues_.asDiagonal() * V.transpose();
  }

  // Unit vectors spanning the null space of J (the directions it cannot see), as the first
  // Dim - rank() columns. Only meaningful when !full_rank().
  const Matrix& null_space() const { return eigen_.eigenvectors(); }

 private:
  Eigen::LLT<Matrix> cholesky_;
  Matrix inverse_factor_ = Matrix::Zero();  // L^-1
  bool certified_full_rank_ = false;
  Eigen::SelfAdjointEigenSolver<Matrix> eigen_;
  Vector inverse_eigenvalues_ = Vector::Zero();
  int rank_ = 0;
};

}  // namespace esm
