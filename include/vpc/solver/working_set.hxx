/// @file
/// @brief The definitions of <vpc/solver/working_set.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/working_set.hpp>

namespace vpc::detail {

VPC_INLINE WorkingSet::WorkingSet(const VpcProblem& p)
    : p_(p),
      keep_row_(static_cast<std::size_t>(p.rows()), kKept),
      keep_bound_(static_cast<std::size_t>(2 * p.variables()), 1),
      first_input_(static_cast<std::size_t>(p.variables()), 0),
      half_range_(p.variables()),
      weight_(VecX::Zero(p.rows())) {
  selected_.reserve(keep_row_.size());
  selected_bounds_.reserve(keep_bound_.size());
  for (Index a = 0; a < p.arms(); ++a) {
    for (Index i = 0; i < p.task(a).model.dof(); ++i) {
      first_input_[static_cast<std::size_t>(p.x_offset(a) + i)] = 1;
    }
  }
  for (Index i = 0; i < p.variables(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    half_range_(i) = std::max(p.upper_bounds()[k] - p.lower_bounds()[k], 1e-12) / 2;
  }
  count_ = p.variables();
  rebuild();
}

VPC_INLINE void WorkingSet::restrict_to(Index a, bool coupling) {
  arm_ = a;
  coupling_ = a >= 0 && coupling;
  offset_ = a < 0 ? 0 : p_.x_offset(a);
  count_ = a < 0 ? p_.variables() : p_.arm_variables(a);
  rebuild();
}

VPC_INLINE void WorkingSet::select_all() {
  std::fill(keep_row_.begin(), keep_row_.end(), kKept);
  std::fill(keep_bound_.begin(), keep_bound_.end(), 1);
  rebuild();
}

VPC_INLINE void WorkingSet::select_near_active(const Evaluation& e,
                                               const Eigen::Ref<const VecX>& x,
                                               double margin,
                                               bool leave_box) {
  for (Index r = 0; r < p_.rows(); ++r) {
    const RowInfo& info = p_.row(r);
    char keep = kGuarded;
    if (info.kind == RowKind::JointUpper || info.kind == RowKind::JointLower) {
      keep = joint_row_reachable(x, info, e.c(r)) ? kKept : kUnreachable;
    } else if (info.kind == RowKind::Terminal || !(info.scale * e.c(r) < -margin)) {
      keep = kKept;
    }
    keep_row_[static_cast<std::size_t>(r)] = keep;
  }
  // Behind the guard row, box rows would let SLSQP wander: the two sides of a box cancel in
  // its gradient.
  const bool first_far = leave_box && box_farther_than(x, margin, true);
  const bool later_far = leave_box && box_farther_than(x, margin, false);
  for (Index i = 0; i < p_.variables(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const char keep = (first_input_[k] ? first_far : later_far) ? 0 : 1;
    keep_bound_[2 * k] = keep;
    keep_bound_[2 * k + 1] = keep;
  }
  margin_ = margin;
  rebuild();
}

VPC_INLINE Index WorkingSet::add_near_active(const Evaluation& e,
                                             const Eigen::Ref<const VecX>& x,
                                             double margin) {
  Index added = 0;
  for (Index r = 0; r < p_.rows(); ++r) {
    char& keep = keep_row_[static_cast<std::size_t>(r)];
    if (keep == kGuarded && in_view(r) && p_.row(r).scale * e.c(r) > -margin) {
      keep = kKept;
      ++added;
    }
  }
  for (Index i = offset_; i < offset_ + count_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!keep_bound_[2 * k] && bound_value(x, i, true) > -margin) {
      keep_bound_[2 * k] = 1;
      ++added;
    }
    if (!keep_bound_[2 * k + 1] && bound_value(x, i, false) > -margin) {
      keep_bound_[2 * k + 1] = 1;
      ++added;
    }
  }
  if (added > 0) rebuild();
  return added;
}

VPC_INLINE bool WorkingSet::dropped_violated(const Evaluation& e,
                                             const Eigen::Ref<const VecX>& x,
                                             double tol) const {
  for (Index r = 0; r < p_.rows(); ++r) {
    if (keep_row_[static_cast<std::size_t>(r)] != kKept && in_view(r) && !(e.c(r) <= tol)) {
      return true;
    }
  }
  if (!box_rows_) return false;  // the box was given to the solver as bounds
  for (Index i = offset_; i < offset_ + count_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if ((!keep_bound_[2 * k] && !(x(i) - p_.upper_bounds()[k] <= tol)) ||
        (!keep_bound_[2 * k + 1] && !(p_.lower_bounds()[k] - x(i) <= tol))) {
      return true;
    }
  }
  return false;
}

VPC_INLINE double WorkingSet::guard(const Evaluation& e, VecX* grad) {
  if (!guarded_) return -std::numeric_limits<double>::infinity();
  double top = -std::numeric_limits<double>::infinity();
  for (Index r = 0; r < p_.rows(); ++r) {
    if (is_guarded(r)) top = std::max(top, p_.row(r).scale * e.c(r));
  }
  double sum = 0.0;
  for (Index r = 0; r < p_.rows(); ++r) {
    weight_(r) = is_guarded(r) ? std::exp(rho_ * (p_.row(r).scale * e.c(r) - top)) : 0.0;
    sum += weight_(r);
  }
  if (grad != nullptr) {
    for (Index r = 0; r < p_.rows(); ++r) weight_(r) *= p_.row(r).scale / sum;
    grad->segment(offset_, count_).noalias() =
        e.J.middleCols(offset_, count_).transpose() * weight_;
  }
  return top + std::log(sum) / rho_;
}

VPC_INLINE bool WorkingSet::coupling_selected() const {
  for (Index r = 0; r < p_.rows(); ++r) {
    if (p_.row(r).arm < 0 && selected(r)) return true;
  }
  return false;
}

VPC_INLINE void WorkingSet::rebuild() {
  selected_.clear();
  selected_bounds_.clear();
  Index left_out = 0;
  for (Index r = 0; r < p_.rows(); ++r) {
    if (!in_view(r)) continue;
    if (selected(r)) selected_.push_back(r);
    if (guarded(r)) ++left_out;
  }
  for (Index b = 2 * offset_; box_rows_ && b < 2 * (offset_ + count_); ++b) {
    if (keep_bound_[static_cast<std::size_t>(b)]) selected_bounds_.push_back(b);
  }
  // KS(g) <= max g + ln(k) / rho: with rho = 2 ln(k) / margin the guard is at most margin / 2
  // above the largest row it aggregates, so it is inactive where the selection was made (every
  // row left out is below -margin there) and it binds only once one of them is within margin / 2
  // of active.
  guarded_ = left_out > 0;
  rho_ = 2.0 * std::log(std::max<double>(static_cast<double>(left_out), 2.0)) / margin_;
}

VPC_INLINE bool WorkingSet::box_farther_than(const Eigen::Ref<const VecX>& x,
                                             double margin,
                                             bool first) const {
  for (Index i = 0; i < p_.variables(); ++i) {
    if ((first_input_[static_cast<std::size_t>(i)] != 0) != first) continue;
    if (!(bound_value(x, i, true) < -margin && bound_value(x, i, false) < -margin)) return false;
  }
  return true;
}

VPC_INLINE bool WorkingSet::joint_row_reachable(const Eigen::Ref<const VecX>& x,
                                                const RowInfo& info,
                                                double c) const {
  const MoveBlocking& mb = p_.blocking();
  const Index off = p_.x_offset(info.arm), n = p_.task(info.arm).model.dof();
  const bool upper = info.kind == RowKind::JointUpper;
  double slack = 0.0;
  for (Index b = 0; b < mb.control_horizon(); ++b) {
    const Index k = off + b * n + info.index;
    const std::size_t j = static_cast<std::size_t>(k);
    slack += static_cast<double>(mb.uses(b, info.step - 1)) *
             (upper ? p_.upper_bounds()[j] - x(k) : x(k) - p_.lower_bounds()[j]);
  }
  return !(c + p_.options().dt * slack < 0.0);
}

}  // namespace vpc::detail
