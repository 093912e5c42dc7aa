/// @file
/// @brief The loop's stall (internal): pressed against d_min or a joint limit with an image error
/// that has stopped falling, and the escape that follows it (ControllerOptions::stall_escape).
#pragma once

#include <cstddef>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/constraint_rows.hpp>
#include <vpc/problem/evaluation.hpp>
#include <vpc/problem/vpc_problem.hpp>

namespace vpc::detail {

/// A joint or distance row whose scaled value is at least -this is pressed (0.1 mm from d_min
/// at d_min = 0.1 m, 1 mrad from a joint limit).
inline constexpr double kPressedTolerance = 1e-3;
/// No stall below this image error (sum of squares, normalised units): a loop at its goal, whose
/// error no longer falls only because it is at rounding level.
inline constexpr double kStallFloor = 1e-14;

/// Whether row r of e is pressed: its scaled value is at least -kPressedTolerance.
VPC_INLINE bool row_pressed(const VpcProblem& p, const Evaluation& e, Index r);

/// Arm a's image error in the measured features s: |s_a - s*_a|^2.
VPC_INLINE double arm_image_error(const VpcProblem& p, const std::vector<VecX>& s, Index a);

/// Whether a joint-limit or distance row of e (eq. 14, 16) is pressed (kPressedTolerance).
VPC_INLINE bool pressed(const VpcProblem& p, const Evaluation& e);

/// The image error of the measured features s (one vector per arm): sum_a |s_a - s*_a|^2.
VPC_INLINE double image_error(const VpcProblem& p, const std::vector<VecX>& s);

/// The arm that gives way in a stall (StallEscape::yield_periods): with two arms or more and an
/// arm-arm distance row of e pressed (kPressedTolerance), the arm whose measured features s are
/// nearest its goal (the smallest |s_a - s*_a|^2, the first of equals); -1 otherwise.
VPC_INLINE Index nearest_goal_arm(const VpcProblem& p,
                                  const std::vector<VecX>& s,
                                  const Evaluation& e);

/// @brief Watches the image error of the loop's steps and says when it has stalled and for how
/// long the escape lasts. State: the errors of the last `window` + 1 consecutive pressed steps (a
/// ring sized at construction: no allocation after it), and the escape (its error at the stall,
/// its periods so far).
///
/// A stall is a window of consecutive steps, every one pressed, over which the error fell by less
/// than StallEscape::min_decrease. The escape then lasts until the error is below
/// StallEscape::release times its value at the stall, or for StallEscape::max_periods; a new
/// window starts after it.
class StallWatch {
 public:
  explicit StallWatch(int window)
      : errors_(static_cast<std::size_t>(window > 0 ? window + 1 : 1), 0.0) {}

  /// Forgets the window and ends an escape (a new target, an invalid step, a reset).
  void clear() {
    count_ = next_ = 0;
    escaping_ = false;
  }
  /// Whether the next step escapes.
  bool escaping() const { return escaping_; }
  /// The periods the escape has lasted so far (0 at the stall).
  int escape_periods() const { return escaping_ ? periods_ : 0; }

  /// @brief After a step: its measured image error (sum of squares over the arms) and whether its
  /// plan is pressed. Returns true when this step detects a stall (escaping() becomes true).
  bool update(double error, bool is_pressed, const StallEscape& o);

 private:
  std::vector<double> errors_;  // a ring of the last window + 1 errors of pressed steps
  std::size_t count_ = 0, next_ = 0;
  bool escaping_ = false;
  double at_stall_ = 0.0;  // the error at the stall
  int periods_ = 0;        // of the escape so far
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/control/stall_watch.hxx>
#endif
