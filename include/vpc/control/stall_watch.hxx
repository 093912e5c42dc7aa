/// @file
/// @brief The definitions of <vpc/control/stall_watch.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <limits>

#include <vpc/control/stall_watch.hpp>

namespace vpc::detail {

VPC_INLINE bool StallWatch::update(double error, bool is_pressed, const StallEscape& o) {
  if (escaping_) {
    ++periods_;
    if (!(error < o.release * at_stall_) && periods_ < o.max_periods) return false;
    clear();
    return false;
  }
  if (!is_pressed || !(error > kStallFloor)) {
    count_ = next_ = 0;
    return false;
  }
  const std::size_t n = errors_.size();
  errors_[next_] = error;
  next_ = (next_ + 1) % n;
  if (count_ < n) ++count_;
  if (count_ < n) return false;
  const double oldest = errors_[next_];  // window steps ago
  if (error < (1.0 - o.min_decrease) * oldest) return false;
  escaping_ = true;
  at_stall_ = error;
  periods_ = 0;
  return true;
}

VPC_INLINE bool row_pressed(const VpcProblem& p, const Evaluation& e, Index r) {
  return !(p.row(r).scale * e.c(r) < -kPressedTolerance);
}

VPC_INLINE double arm_image_error(const VpcProblem& p, const std::vector<VecX>& s, Index a) {
  return (s[static_cast<std::size_t>(a)] - p.task(a).s_star).squaredNorm();
}

VPC_INLINE bool pressed(const VpcProblem& p, const Evaluation& e) {
  for (Index r = 0; r < p.rows(); ++r) {
    const RowInfo& info = p.row(r);
    const bool bounding = info.kind == RowKind::JointUpper || info.kind == RowKind::JointLower ||
                          info.kind == RowKind::Distance;
    if (bounding && row_pressed(p, e, r)) return true;
  }
  return false;
}

VPC_INLINE double image_error(const VpcProblem& p, const std::vector<VecX>& s) {
  double error = 0.0;
  for (Index a = 0; a < p.arms(); ++a) error += arm_image_error(p, s, a);
  return error;
}

VPC_INLINE Index nearest_goal_arm(const VpcProblem& p,
                                  const std::vector<VecX>& s,
                                  const Evaluation& e) {
  bool arms_pressed = false;
  for (Index r = 0; r < p.rows() && !arms_pressed; ++r) {
    const RowInfo& info = p.row(r);
    arms_pressed = info.kind == RowKind::Distance && info.arm < 0 && row_pressed(p, e, r);
  }
  if (p.arms() < 2 || !arms_pressed) return -1;
  Index nearest = 0;
  double least = std::numeric_limits<double>::infinity();
  for (Index a = 0; a < p.arms(); ++a) {
    const double error = arm_image_error(p, s, a);
    if (error < least) {
      least = error;
      nearest = a;
    }
  }
  return nearest;
}

}  // namespace vpc::detail
