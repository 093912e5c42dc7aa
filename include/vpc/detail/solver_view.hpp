/// @file
/// @brief The problem as NLopt sees it (internal): in variables u with x = x0 + P u
/// (detail/preconditioner.hpp), with the rows of a working set (detail/working_set.hpp), over
/// every arm's inputs or one arm's alone.
#pragma once

#include <string>
#include <vector>

#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/types.hpp>
#include <vpc/detail/working_set.hpp>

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
  void reset(const Eigen::Ref<const VecX>& x0, const MatX* P, Index arm, bool coupling = false) {
    VPC_CHECK(arm >= -1 && arm < p_.arms(), "SolverView::reset",
              "arm " + std::to_string(arm) + "; expected -1 (every arm) or 0 .. " +
                  std::to_string(p_.arms() - 1));
    preconditioned_ = P != nullptr;
    x0_ = x0;
    P_ = preconditioned_ ? P : &identity_;
    arm_ = arm;
    offset_ = arm < 0 ? 0 : p_.x_offset(arm);
    count_ = arm < 0 ? n_ : p_.arm_variables(arm);
    w_.set_box_rows(preconditioned_);
    w_.restrict_to(arm, coupling);
  }

  /// The solver's variables: every input, or those of the arm of the restriction.
  Index variables() const { return count_; }
  /// The solver's rows now (NloptSolver's Problem interface).
  Index rows() const { return w_.rows(); }
  bool preconditioned() const { return preconditioned_; }

  /// x of a point u (u has variables() values): x0 outside the view's inputs.
  void to_x(const double* u, VecX& x) const {
    x = x0_;
    if (!preconditioned_) {
      x.segment(offset_, count_) = Eigen::Map<const VecX>(u, count_);
      return;
    }
    x.segment(offset_, count_).noalias() +=
        P_->block(offset_, offset_, count_, count_) * Eigen::Map<const VecX>(u, count_);
  }

  /// The objective at u: the cost, or the restricted arm's share; its gradient in u.
  double objective(const double* u, double* grad) {
    to_x(u, x_);
    double* gx = grad != nullptr ? g_.data() : nullptr;
    const double f = arm_ < 0 ? p_.objective(x_.data(), gx) : p_.arm_objective(arm_, x_.data(), gx);
    if (grad != nullptr && preconditioned_) {
      Eigen::Map<VecX>(grad, count_).noalias() =
          P_->block(offset_, offset_, count_, count_).transpose() * g_.head(count_);
    } else if (grad != nullptr) {
      Eigen::Map<VecX>(grad, count_) = g_.head(count_);
    }
    return f;
  }

  /// The working set's rows at u (scaled), and their gradients in u (row-major) if grad is set.
  void constraints(const double* u, double* c, double* grad) {
    to_x(u, x_);
    const Evaluation& e = p_.evaluate(x_, grad != nullptr);
    const std::vector<Index>& rows = w_.selected();
    const Index ms = static_cast<Index>(rows.size());
    for (Index k = 0; k < ms; ++k) {
      const Index r = rows[static_cast<std::size_t>(k)];
      c[k] = p_.row(r).scale * e.c(r);
    }
    Index k = ms;
    const auto& lb = p_.lower_bounds();
    const auto& ub = p_.upper_bounds();
    for (const Index b : w_.selected_bounds()) {
      const Index i = b / 2;
      const std::size_t j = static_cast<std::size_t>(i);
      c[k++] = (b % 2 == 0 ? x_(i) - ub[j] : lb[j] - x_(i)) / w_.half_range(i);
    }
    if (w_.has_guard()) c[k] = w_.guard(e, grad != nullptr ? &gx_ : nullptr);
    if (grad == nullptr) return;
    // Only the view's columns: the others never reach the solver.
    auto G = G_.topLeftCorner(ms, count_);
    for (Index q = 0; q < ms; ++q) {
      const Index r = rows[static_cast<std::size_t>(q)];
      G.row(q) = p_.row(r).scale * e.J.row(r).segment(offset_, count_);
    }
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Gu(
        grad, w_.rows(), count_);
    const auto Pb = P_->block(offset_, offset_, count_, count_);
    if (preconditioned_) {
      Gu.topRows(ms).noalias() = G * Pb;
    } else {
      Gu.topRows(ms) = G;
    }
    k = ms;
    for (const Index b : w_.selected_bounds()) {
      const Index i = b / 2;
      Gu.row(k++) = ((b % 2 == 0 ? 1.0 : -1.0) / w_.half_range(i)) * Pb.row(i - offset_);
    }
    if (w_.has_guard()) Gu.row(k).noalias() = gx_.segment(offset_, count_).transpose() * Pb;
  }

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
