/// @file
/// @brief The change of variables x = x0 + P u in which the controller solves (internal).
///
/// P = L^-T, with L L^T = H + mu I the regularised Gauss-Newton Hessian of the cost at x0. SLSQP
/// starts its quasi-Newton model from the identity; in u that model is already close to the true
/// curvature, so the weakly determined directions of the camera pose (a small, distant target)
/// converge in a few iterations instead of dozens.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_problem.hpp>

namespace vpc::detail {

/// @brief P for one solve. State: the last P computed (identity until compute()); sized once.
class Preconditioner {
 public:
  explicit Preconditioner(Index n) : H_(n, n), P_(MatX::Identity(n, n)), llt_(n) {}

  /// @brief P = L^-T with L L^T = H + mu_rel mean(diag H) I + sum_a damping f_a mean(diag H_aa)
  /// I_a, H the Gauss-Newton Hessian at x0 and f_a arm a's cost share there.
  ///
  /// `mu_rel` regularises every input. `damping` adds to arm a's block a Levenberg-Marquardt term
  /// in proportion to its cost share: the Gauss-Newton Hessian leaves out the curvature
  /// sum_i r_i d2r_i, which grows with the residuals, so far from the target (the cold first
  /// step, the approach) it is the poorest model SLSQP could start from; the term vanishes as
  /// the arm converges, where mu_rel alone keeps the distant target's directions well scaled.
  /// If the factorisation fails, P is the identity.
  const MatX& compute(VpcProblem& p,
                      const Eigen::Ref<const VecX>& x0,
                      double mu_rel,
                      double damping);

  /// The identity (no preconditioning).
  const MatX& identity() {
    P_.setIdentity();
    return P_;
  }

  /// The last P.
  const MatX& P() const { return P_; }

 private:
  MatX H_, P_;
  Eigen::LLT<MatX> llt_;
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/solver/preconditioner.hxx>
#endif
