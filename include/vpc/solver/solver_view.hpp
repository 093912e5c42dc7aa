/// @file
/// @brief The problem as NLopt sees it (internal): in variables u with x = x0 + P u
/// (solver/preconditioner.hpp), with the rows of a working set (solver/working_set.hpp), over
/// every arm's inputs or one arm's alone.
#pragma once

#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/working_set.hpp>

namespace vpc::detail {

/// @brief The objective and rows NloptSolver calls. State: x0, P (the preconditioner's, or the
/// identity), the arm the view is restricted to, and work space sized once.
///
/// Preconditioned, the box bounds of eq. (13) are rows of the working set (scaled by 1/half
/// range) and the solver's own bounds are infinite; otherwise u = x and the box goes to the
/// solver as bounds. Restricted to arm a, the variables are arm a's inputs alone (x = x0 with
/// arm a's inputs x0_a + P_aa u_a), the objective is arm a's share of the cost and the rows are
/// arm a's (and the arm-arm rows, in arm a's columns, if asked): the cost is a sum of the arms'
/// shares and the Gauss-Newton Hessian is block diagonal, so P_aa is arm a's block of P.
class SolverView {
 public:
  SolverView(VpcProblem& p, WorkingSet& w)
      : p_(p),
        w_(w),
        n_(p.variables()),
        x0_(VecX::Zero(n_)),
        x_(VecX::Zero(n_)),
        g_(VecX::Zero(n_)),
        gx_(VecX::Zero(n_)),
        identity_(MatX::Identity(n_, n_)),
        G_(p.rows(), n_),
        count_(n_) {}

  /// @brief Starts a solve from x0 with P (preconditioned; P must outlive the solve) or in the
  /// problem's own variables (P null), over every arm (arm = -1) or arm `arm` alone, on its own
  /// rows or, with `coupling`, on the arm-arm rows too (the other arms held at x0). Sets the
  /// working set's box rows and restriction to match.
  /// @throws vpc::InvalidArgument for an arm out of range.
  void reset(const Eigen::Ref<const VecX>& x0, const MatX* P, Index arm, bool coupling = false);

  /// The solver's variables: every input, or those of the arm of the restriction.
  Index variables() const { return count_; }
  /// The solver's rows now (NloptSolver's Problem interface).
  Index rows() const { return w_.rows(); }
  bool preconditioned() const { return preconditioned_; }

  /// x of a point u (u has variables() values): x0 outside the view's inputs.
  void to_x(const double* u, VecX& x) const;

  /// The objective at u: the cost, or the restricted arm's share; its gradient in u.
  double objective(const double* u, double* grad);

  /// The working set's rows at u (scaled), and their gradients in u (row-major) if grad is set.
  void constraints(const double* u, double* c, double* grad);

 private:
  VpcProblem& p_;
  WorkingSet& w_;
  Index n_;
  bool preconditioned_ = false;
  VecX x0_, x_, g_, gx_;  // start, current x, cost gradient in x, guard gradient in x
  const MatX* P_ = &identity_;
  MatX identity_;
  MatX G_;  // the selected rows of the Jacobian in the view's columns (times scale), before P
  Index arm_ = -1, offset_ = 0, count_;
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/solver/solver_view.hxx>
#endif
