/// @file
/// @brief The definitions of <vpc/solver/solver_view.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/solver_view.hpp>

namespace vpc::detail {

VPC_INLINE void SolverView::reset(const Eigen::Ref<const VecX>& x0,
                                  const MatX* P,
                                  Index arm,
                                  bool coupling) {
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

VPC_INLINE void SolverView::to_x(const double* u, VecX& x) const {
  x = x0_;
  if (!preconditioned_) {
    x.segment(offset_, count_) = Eigen::Map<const VecX>(u, count_);
    return;
  }
  x.segment(offset_, count_).noalias() +=
      P_->block(offset_, offset_, count_, count_) * Eigen::Map<const VecX>(u, count_);
}

VPC_INLINE double SolverView::objective(const double* u, double* grad) {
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

VPC_INLINE void SolverView::constraints(const double* u, double* c, double* grad) {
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

}  // namespace vpc::detail
