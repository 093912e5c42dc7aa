/// @file
/// @brief The definitions of <vpc/solver/preconditioner.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/preconditioner.hpp>

namespace vpc::detail {

VPC_INLINE const MatX& Preconditioner::compute(VpcProblem& p,
                                               const Eigen::Ref<const VecX>& x0,
                                               double mu_rel,
                                               double damping) {
  p.gauss_newton_hessian(x0, H_);
  const VecX& share = p.evaluate(x0, true).arm_cost;
  const double mu = std::max(mu_rel * H_.diagonal().mean(), 1e-12);
  for (Index a = 0; damping > 0.0 && a < p.arms(); ++a) {
    const double f = share(a);
    if (!(std::isfinite(f) && f > 0.0)) continue;
    auto d = H_.diagonal().segment(p.x_offset(a), p.arm_variables(a));
    d.array() += damping * f * d.mean();
  }
  H_.diagonal().array() += mu;
  P_.setIdentity();
  llt_.compute(H_);
  if (llt_.info() == Eigen::Success) llt_.matrixU().solveInPlace(P_);  // P = L^-T
  return P_;
}

}  // namespace vpc::detail
