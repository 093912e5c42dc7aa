/// @file
/// @brief Row screening (internal): the rows the solver is given, and one guard row that stands
/// for all the others.
///
/// SLSQP's cost per iteration grows with the number of rows it is given, active or not, and most
/// rows of eq. (14)-(16) are far from active (a feature 3 units inside the image, a joint 1 rad
/// from its limit). The working set keeps the rows whose scaled value is within a margin of active
/// and stands for the others with one guard row, their Kreisselmeier-Steinhauser aggregate
/// KS(g) >= max g: the solver's points meet every row left out, and where the guard is inactive
/// the solver's point is a point of the whole problem (the rows left out are strictly inactive
/// there). Where the guard binds, the rows near active join and the solver runs again.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/types.hpp>

namespace vpc::detail {

/// @brief Which rows and box bounds a solve is given. State: the selection (rows kept, guarded
/// or unreachable; box rows kept or left out), the margin it was made with, and the arm the
/// solve is restricted to (-1: all), with or without the arm-arm rows. Box rows exist only when the
/// box is given as rows (preconditioned variables); otherwise the box goes to the solver as bounds.
class WorkingSet {
 public:
  explicit WorkingSet(const VpcProblem& p)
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

  /// Whether the box of eq. (13) is given to the solver as rows (scaled by its half range).
  void set_box_rows(bool rows) {
    box_rows_ = rows;
    rebuild();
  }
  bool box_rows() const { return box_rows_; }

  /// Restricts the selection to arm a's rows and box (a >= 0), with the arm-arm rows too if
  /// `coupling` (the other arms then held), or lifts it (a = -1).
  void restrict_to(Index a, bool coupling = false) {
    arm_ = a;
    coupling_ = a >= 0 && coupling;
    offset_ = a < 0 ? 0 : p_.x_offset(a);
    count_ = a < 0 ? p_.variables() : p_.arm_variables(a);
    rebuild();
  }
  Index arm() const { return arm_; }

  /// Every row and every box row (no screening).
  void select_all() {
    std::fill(keep_row_.begin(), keep_row_.end(), kKept);
    std::fill(keep_bound_.begin(), keep_bound_.end(), 1);
    rebuild();
  }

  /// @brief Keeps, from the evaluation e at x: the terminal rows, the joint-limit rows that some
  /// point of the box can make active, and the other rows whose scaled value is >= -margin; the
  /// guard row stands for the other image and distance rows.
  ///
  /// Joint-limit rows are linear in x, so SLSQP's iterates meet them exactly and their bound over
  /// the box is exact: q_s <= q_s(x) + T_s sum_b uses(b, s-1) (upper_b - x_b). A row that cannot
  /// become active anywhere in the box is left out with no guard; any other stays.
  ///
  /// With `leave_box`, the box rows are judged in two groups, the first inputs' (the paper's
  /// tight bound) and the later inputs': a group whose every input is farther than the margin
  /// from both its bounds (scaled by the half range) is left out, with no guard. A point that
  /// then crosses the box is caught by dropped_violated(). A group with an input within the
  /// margin stays whole: a box left out row by row lets SLSQP's steps run past it.
  void select_near_active(const Evaluation& e,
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

  /// @brief Adds every row left out behind the guard, and every box row left out, whose scaled
  /// value in e (the evaluation at x) is > -margin. @return how many joined.
  Index add_near_active(const Evaluation& e, const Eigen::Ref<const VecX>& x, double margin) {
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

  /// Whether a row or box row of the view left out is violated by more than `tol` (natural
  /// units) in e, the evaluation at x.
  bool dropped_violated(const Evaluation& e, const Eigen::Ref<const VecX>& x, double tol) const {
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

  /// @brief The guard row in e: KS(g) = g_max + ln(sum_i exp(rho (g_i - g_max))) / rho over every
  /// scaled row left out behind it, an upper bound of the largest. Its gradient in x (the view's
  /// columns only) into `grad` if not null (e must have gradients). -inf without a guard.
  double guard(const Evaluation& e, VecX* grad) {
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

  /// The rows given to the solver: the selected problem rows, the box rows, the guard.
  Index rows() const {
    return static_cast<Index>(selected_.size() + selected_bounds_.size()) + (guarded_ ? 1 : 0);
  }
  /// The selected problem rows, in order.
  const std::vector<Index>& selected() const { return selected_; }
  /// The selected box rows: 2 i (x_i <= upper_i) and 2 i + 1 (lower_i <= x_i).
  const std::vector<Index>& selected_bounds() const { return selected_bounds_; }
  /// Half the box's width at input i (the box rows' scale).
  double half_range(Index i) const { return half_range_(i); }
  bool has_guard() const { return guarded_; }
  /// Whether problem row r is in the selection, or left out behind the guard.
  bool selected(Index r) const { return keep_row_[static_cast<std::size_t>(r)] == kKept; }
  bool guarded(Index r) const { return keep_row_[static_cast<std::size_t>(r)] == kGuarded; }
  /// How many of the view's box rows are left out (0 when the box goes as bounds).
  Index box_rows_left_out() const {
    return box_rows_ ? 2 * count_ - static_cast<Index>(selected_bounds_.size()) : 0;
  }
  /// Whether a row of two arms (an arm-arm distance) is in the selection.
  bool coupling_selected() const {
    for (Index r = 0; r < p_.rows(); ++r) {
      if (p_.row(r).arm < 0 && selected(r)) return true;
    }
    return false;
  }

 private:
  static constexpr char kGuarded = 0, kKept = 1, kUnreachable = 2;  // states of keep_row_

  void rebuild() {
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

  bool in_view(Index r) const {
    return arm_ < 0 || p_.row(r).arm == arm_ || (coupling_ && p_.row(r).arm < 0);
  }
  bool is_guarded(Index r) const { return guarded(r) && in_view(r); }

  // Scaled value of box row (i, upper or lower) at x.
  double bound_value(const Eigen::Ref<const VecX>& x, Index i, bool upper) const {
    const std::size_t k = static_cast<std::size_t>(i);
    return (upper ? x(i) - p_.upper_bounds()[k] : p_.lower_bounds()[k] - x(i)) / half_range_(i);
  }

  // Whether every first input of x (`first`), or every later one, is farther than margin from
  // both its bounds.
  bool box_farther_than(const Eigen::Ref<const VecX>& x, double margin, bool first) const {
    for (Index i = 0; i < p_.variables(); ++i) {
      if ((first_input_[static_cast<std::size_t>(i)] != 0) != first) continue;
      if (!(bound_value(x, i, true) < -margin && bound_value(x, i, false) < -margin)) return false;
    }
    return true;
  }

  // Whether a joint-limit row (value c at x) can become active at some point of the box.
  bool joint_row_reachable(const Eigen::Ref<const VecX>& x, const RowInfo& info, double c) const {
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

  const VpcProblem& p_;
  std::vector<char> keep_row_, keep_bound_;
  std::vector<char> first_input_;  // 1 for an input of the first free input of its arm
  std::vector<Index> selected_, selected_bounds_;
  VecX half_range_;
  VecX weight_;  // KS weights of the rows (work space)
  bool guarded_ = false, box_rows_ = true, coupling_ = false;
  double margin_ = 0.5, rho_ = 1.0;
  Index arm_ = -1, offset_ = 0, count_ = 0;
};

}  // namespace vpc::detail
