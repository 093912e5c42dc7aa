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

#include <vpc/core/compiled.hpp>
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
  int compute(const Eigen::Ref<const MatX>& A);

  /// The singular values of the last compute(), one per column, in no particular order.
  const VecX& singular_values() const { return sigma_; }

  /// @brief x = A^+ b over the singular values above relative_threshold x the largest: the
  /// least-norm least-squares solution of A x = b on the numerical range of A.
  /// @param[in] b  rows() entries.
  /// @param[out] x cols() entries (resized if needed).
  void solve(const Eigen::Ref<const VecX>& b, double relative_threshold, VecX& x) const;

 private:
  static void rotate(MatX& M, Index i, Index j, double c, double s);

  MatX W_;      // A V: orthogonal columns once converged
  MatX V_;      // the accumulated rotations (orthogonal)
  VecX sigma_;  // the column norms of W_
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/core/jacobi_svd.hxx>
#endif
