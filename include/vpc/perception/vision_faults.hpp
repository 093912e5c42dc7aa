/// @file
/// @brief The features a step uses when the cameras do not see every point (internal): the seen
/// points as measured, the unseen ones and the outliers as the model predicted them one period
/// ago, and the arms whose target cannot be predicted held.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/solver/step_result.hpp>

namespace vpc::detail {

/// Whether point i of a measurement is seen (an empty mask: every point is).
inline bool point_seen(const ArmMeasurement& m, Index i) {
  return m.seen.empty() || m.seen[static_cast<std::size_t>(i)];
}

/// How one arm's features were formed at a step.
enum class Sight {
  Measured,   ///< every point seen and inside the outlier gate.
  Predicted,  ///< some points taken from the prediction.
  Held,       ///< points are missing and cannot be predicted: the arm holds.
};

/// Why an arm holds.
enum class HoldReason {
  None,
  Lost,          ///< no point seen for more than the allowed periods.
  NoPrediction,  ///< a point unseen and no prediction of it (first step, new target, a step
                 ///< that stopped before predicting).
};

/// @brief Per arm: the number of consecutive periods without any usable point, whether the arm
/// holds at this step, and per point the consecutive periods its measurement was gated out.
/// Sized at construction and at an arm's first fill(); later steps allocate nothing.
class VisionFaults {
 public:
  explicit VisionFaults(Index arms)
      : lost_(static_cast<std::size_t>(arms), 0),
        reason_(static_cast<std::size_t>(arms), HoldReason::None),
        gated_(static_cast<std::size_t>(arms)) {}

  /// @brief Arm k's features for this step into s from the seen ones, `measured` (m.s, or m.s
  /// brought forward to the step's time; same size): a seen point farther than
  /// `gate` (normalised units, Euclidean; nullopt: no gate) from its prediction is an outlier and
  /// counts as unseen; unseen points take their prediction. Without a prediction (`predicted`
  /// null) any unseen point holds the arm; so does a target none of whose points is usable for
  /// more than `max_lost` consecutive periods. A point gated out for more than `reacquire`
  /// consecutive periods is taken as measured again: its measurements agree with each other, so
  /// the prediction is what went wrong (it re-acquires the point). Adds to `predicted_points`
  /// and `outliers`.
  Sight fill(std::size_t k,
             const ArmMeasurement& m,
             const VecX& measured,
             const VecX* predicted,
             const std::optional<double>& gate,
             int reacquire,
             int max_lost,
             VecX& s,
             int& predicted_points,
             int& outliers);

  /// Whether arm k holds at this step, and why.
  bool held(std::size_t k) const { return reason_[k] != HoldReason::None; }
  HoldReason reason(std::size_t k) const { return reason_[k]; }
  /// Consecutive periods (this one included) in which arm k had no usable point.
  int lost_periods(std::size_t k) const { return lost_[k]; }
  /// Zeroes the held arms' inputs in a plan x (the x layout of `problem`, a VpcProblem).
  template <typename Problem>
  void hold(const Problem& problem, VecX& x) const {
    for (Index a = 0; a < problem.arms(); ++a) {
      if (!held(static_cast<std::size_t>(a))) continue;
      x.segment(problem.x_offset(a), problem.arm_variables(a)).setZero();
    }
  }

  /// @brief StepStatus::TargetLost: the message names each held arm and why, then what the
  /// rest of the step did (its status and message). Allocates; only for a held arm.
  void report(int max_lost, StepResult& res) const;

  /// Clears the holds of a step that did not get as far as the features.
  void clear_holds() { std::fill(reason_.begin(), reason_.end(), HoldReason::None); }

 private:
  std::vector<int> lost_;
  std::vector<HoldReason> reason_;
  std::vector<std::vector<int>> gated_;  // per arm, per point: consecutive periods gated out
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/perception/vision_faults.hxx>
#endif
