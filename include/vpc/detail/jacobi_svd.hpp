/// @file
/// @brief The singular value decomposition of a small dense matrix by one-sided (Hestenes)
/// Jacobi rotations, and the rank-thresholded least-norm solve it gives, x = A^+ b.
///
/// ResolvedRate needs (L J)^+ e for a 2N x dof matrix (8 x 7 for the paper's four points). This
/// loop of plane rotations gives the same pseudo-inverse as Eigen::JacobiSVD to rounding, at the
/// same cost for such sizes, and without Eigen's SVD module: that module's templates (its QR
/// preconditioners, the Householder sequences) cost every translation unit that includes
/// vpc/vpc.hpp several seconds of compile time.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <vpc/core/types.hpp>

namespace vpc::detail {

/// @brief A V = W with orthogonal columns in W: the singular values are the column norms of W,
/// U = W diag(1/sigma). State: the work space sized at construction (compute() and solve() do
/// not allocate) and the last decomposition, valid until the next compute().
class SmallJacobiSvd {
 public:
  /// Sweeps over every column pair before compute() gives up (an 8 x 7 matrix of rank 6 takes
  /// 5-9).
  static constexpr int kMaxSweeps = 60;

  /// A decomposition of the zero matrix until the first compute().
  SmallJacobiSvd(Index rows, Index cols)
      : W_(MatX::Zero(rows, cols)), V_(MatX::Identity(cols, cols)), sigma_(VecX::Zero(cols)) {}

  /// @brief Decomposes A (the size given at construction; its entries finite).
  /// @return the number of sweeps it took (kMaxSweeps if the columns are not yet orthogonal to
  /// working precision: the decomposition is then the best one reached).
  int compute(const Eigen::Ref<const MatX>& A) {
    W_ = A;
    V_.setIdentity();
    const Index n = W_.cols();
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    // A column below this squared norm is zero to working precision (rank-deficient and wide
    // matrices have such columns; their directions are rounding noise, never orthogonal).
    const double negligible = (kEps * W_.norm()) * (kEps * W_.norm());
    int sweep = 0;
    for (bool rotated = true; rotated && sweep < kMaxSweeps; ++sweep) {
      rotated = false;
      for (Index i = 0; i + 1 < n; ++i) {
        for (Index j = i + 1; j < n; ++j) {
          const double alpha = W_.col(i).squaredNorm();
          const double beta = W_.col(j).squaredNorm();
          const double gamma = W_.col(i).dot(W_.col(j));
          if (alpha <= negligible || beta <= negligible) continue;
          if (!(std::abs(gamma) > kEps * std::sqrt(alpha * beta))) continue;
          rotated = true;
          // The rotation that makes columns i and j orthogonal (the smaller angle).
          const double zeta = (beta - alpha) / (2.0 * gamma);
          const double t = std::copysign(1.0, zeta) / (std::abs(zeta) + std::hypot(1.0, zeta));
          const double c = 1.0 / std::hypot(1.0, t);
          const double s = c * t;
          rotate(W_, i, j, c, s);
          rotate(V_, i, j, c, s);
        }
      }
    }
    for (Index k = 0; k < n; ++k) sigma_(k) = W_.col(k).norm();
    return sweep;
  }

  /// The singular values of the last compute(), one per column, in no particular order.
  const VecX& singular_values() const { return sigma_; }

  /// @brief x = A^+ b over the singular values above relative_threshold x the largest: the
  /// least-norm least-squares solution of A x = b on the numerical range of A.
  /// @param[in] b  rows() entries.
  /// @param[out] x cols() entries (resized if needed).
  void solve(const Eigen::Ref<const VecX>& b, double relative_threshold, VecX& x) const {
    x.setZero(V_.cols());
    const double top = sigma_.size() > 0 ? sigma_.maxCoeff() : 0.0;
    const double floor = relative_threshold * top;
    for (Index k = 0; k < sigma_.size(); ++k) {
      if (!(sigma_(k) > floor) || sigma_(k) == 0.0) continue;
      // (u_k . b) / sigma_k with u_k = w_k / sigma_k.
      x += (W_.col(k).dot(b) / (sigma_(k) * sigma_(k))) * V_.col(k);
    }
  }

 private:
  static void rotate(MatX& M, Index i, Index j, double c, double s) {
    for (Index r = 0; r < M.rows(); ++r) {
      const double mi = M(r, i);
      const double mj = M(r, j);
      M(r, i) = c * mi - s * mj;
      M(r, j) = s * mi + c * mj;
    }
  }

  MatX W_;      // A V: orthogonal columns once converged
  MatX V_;      // the accumulated rotations (orthogonal)
  VecX sigma_;  // the column norms of W_
};

}  // namespace vpc::detail
