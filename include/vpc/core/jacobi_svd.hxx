/// @file
/// @brief The definitions of <vpc/core/jacobi_svd.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/core/jacobi_svd.hpp>

namespace vpc::detail {

VPC_INLINE int SmallJacobiSvd::compute(const Eigen::Ref<const MatX>& A) {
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

VPC_INLINE void SmallJacobiSvd::solve(const Eigen::Ref<const VecX>& b,
                                      double relative_threshold,
                                      VecX& x) const {
  x.setZero(V_.cols());
  const double top = sigma_.size() > 0 ? sigma_.maxCoeff() : 0.0;
  const double floor = relative_threshold * top;
  for (Index k = 0; k < sigma_.size(); ++k) {
    if (!(sigma_(k) > floor) || sigma_(k) == 0.0) continue;
    // (u_k . b) / sigma_k with u_k = w_k / sigma_k.
    x += (W_.col(k).dot(b) / (sigma_(k) * sigma_(k))) * V_.col(k);
  }
}

VPC_INLINE void SmallJacobiSvd::rotate(MatX& M, Index i, Index j, double c, double s) {
  for (Index r = 0; r < M.rows(); ++r) {
    const double mi = M(r, i);
    const double mj = M(r, j);
    M(r, i) = c * mi - s * mj;
    M(r, j) = s * mi + c * mj;
  }
}

}  // namespace vpc::detail
