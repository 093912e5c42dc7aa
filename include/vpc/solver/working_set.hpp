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

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_problem.hpp>

namespace vpc::detail {

/// @brief Which rows and box bounds a solve is given. State: the selection (rows kept, guarded
/// or unreachable; box rows kept or left out), the margin it was made with, and the arm the
/// solve is restricted to (-1: all), with or without the arm-arm rows. Box rows exist only when the
/// box is given as rows (preconditioned variables); otherwise the box goes to the solver as bounds.
class WorkingSet {
 public:
  explicit WorkingSet(const VpcProblem& p);

  /// Whether the box of eq. (13) is given to the solver as rows (scaled by its half range).
  void set_box_rows(bool rows) {
    box_rows_ = rows;
    rebuild();
  }
  bool box_rows() const { return box_rows_; }

  /// Restricts the selection to arm a's rows and box (a >= 0), with the arm-arm rows too if
  /// `coupling` (the other arms then held), or lifts it (a = -1).
  void restrict_to(Index a, bool coupling = false);
  Index arm() const { return arm_; }

  /// Every row and every box row (no screening).
  void select_all();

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
                          bool leave_box);

  /// @brief Adds every row left out behind the guard, and every box row left out, whose scaled
  /// value in e (the evaluation at x) is > -margin. @return how many joined.
  Index add_near_active(const Evaluation& e, const Eigen::Ref<const VecX>& x, double margin);

  /// Whether a row or box row of the view left out is violated by more than `tol` (natural
  /// units) in e, the evaluation at x.
  bool dropped_violated(const Evaluation& e, const Eigen::Ref<const VecX>& x, double tol) const;

  /// @brief The guard row in e: KS(g) = g_max + ln(sum_i exp(rho (g_i - g_max))) / rho over every
  /// scaled row left out behind it, an upper bound of the largest. Its gradient in x (the view's
  /// columns only) into `grad` if not null (e must have gradients). -inf without a guard.
  double guard(const Evaluation& e, VecX* grad);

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
  bool coupling_selected() const;

 private:
  static constexpr char kGuarded = 0, kKept = 1, kUnreachable = 2;  // states of keep_row_

  void rebuild();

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
  bool box_farther_than(const Eigen::Ref<const VecX>& x, double margin, bool first) const;

  // Whether a joint-limit row (value c at x) can become active at some point of the box.
  bool joint_row_reachable(const Eigen::Ref<const VecX>& x, const RowInfo& info, double c) const;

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

#ifndef VPC_COMPILED
#include <vpc/solver/working_set.hxx>
#endif
