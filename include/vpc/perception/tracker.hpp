/// @file
/// @brief What the controller knows of its targets in the image between steps (internal): the
/// measured state it gives the problem, the features it expects at the next step, the commands
/// it applied (for late frames), the vision faults, and the target-motion estimate.
///
/// A step asks it twice: prepare() turns the measurements into the problem's state before the
/// solve, observe() records what the applied plan predicts for the next step after it; record()
/// keeps the command.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/perception/latency.hpp>
#include <vpc/perception/measurement_check.hpp>
#include <vpc/perception/vision_faults.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/step_result.hpp>

namespace vpc::detail {

/// The controller's options that the tracker reads (ControllerOptions, control/).
struct TrackerSettings {
  std::optional<double> outlier_gate;  ///< ControllerOptions::outlier_gate.
  int outlier_reacquire_periods = 10;  ///< ControllerOptions::outlier_reacquire_periods.
  int max_lost_periods = 10;           ///< ControllerOptions::max_lost_periods.
  std::optional<double> motion_gain;   ///< ControllerOptions::target_motion->gain, if estimated.
};

/// @brief The targets as the controller tracks them from step to step.
///
/// State, per arm (sized at construction, no allocation after it):
/// - q(), s(), z(): the measured state as the problem uses it (s with the unseen and outlying
///   points taken from the prediction, s* for a held arm; z the measured depths with
///   DepthPolicy::Real, else z*);
/// - the features the last applied plan predicts for the next step (expected_, at expected_t_ +
///   T_s; expected_valid_ while they predict it), and whether they predict the current target
///   (trusted_: not after a new target);
/// - fresh_: a target set since the last plan was made (its motion is estimated afresh, and its
///   arm starts cold);
/// - the drift estimate of each target (drift_), the commands applied (history_, for late
///   frames), late frames brought forward (late_, work space), and the vision faults (vision()).
class Tracker {
 public:
  Tracker(const VpcProblem& problem, const TrackerSettings& settings);

  /// A new target for arm a: its points were never predicted, its motion is estimated afresh.
  void new_target(Index a) {
    fresh_[static_cast<std::size_t>(a)] = 1;
    trusted_[static_cast<std::size_t>(a)] = 0;
  }
  /// A plan was made for every arm's current target (a solved step, a given warm start).
  void plan_made() { std::fill(fresh_.begin(), fresh_.end(), 0); }
  /// Whether arm k's target was set after the last plan was made.
  bool fresh(std::size_t k) const { return fresh_[k] != 0; }

  /// @brief The measurements of a step into q(), s() and z(): validated, late frames brought
  /// forward with the commands applied since their capture, unseen and outlying points taken
  /// from the expected features, a lost target held (res.held, res.held_arms; res.predicted_points
  /// and res.outliers counted). Returns false, with res.message, for an invalid measurement; the
  /// expected features and the holds are then forgotten.
  bool prepare(const VpcProblem& problem,
               const std::vector<ArmMeasurement>& m,
               double t,
               StepResult& res);

  /// With TrackerSettings::motion_gain: each target's drift, corrected by the measurement's
  /// difference from the expected features, into the problem (zero for a new target or after a
  /// step that did not predict this one). The expected features are then spent.
  void estimate_motion(VpcProblem& problem, double t);

  /// After a step with a command: the features the model predicts at the next period under
  /// res.plan (a held arm keeps its last prediction: it does not move).
  void observe(VpcProblem& problem, const StepResult& res, double t);

  /// The step's command, for the late frames of the next steps (a stop for an invalid step).
  void record(double t, double dt, const StepResult& res);

  /// The expected features are forgotten (a step that did not solve).
  void forget_expected() { expected_valid_ = false; }
  /// Whether the expected features predict the next step.
  bool expected_valid() const { return expected_valid_; }

  const std::vector<VecX>& q() const { return q_; }
  const std::vector<VecX>& s() const { return s_; }
  const std::vector<VecX>& z() const { return z_; }
  VisionFaults& vision() { return vision_; }
  const VisionFaults& vision() const { return vision_; }

 private:
  // The depths the problem uses, then each late frame's features brought forward to t (into
  // late_); false, with why, for a capture time after t or not covered by the commands kept.
  bool bring_forward(const VpcProblem& problem,
                     const std::vector<ArmMeasurement>& m,
                     double t,
                     std::string& why);

  TrackerSettings settings_;
  std::vector<char> fresh_;    // 1 for an arm whose target changed since the plan was made
  std::vector<char> trusted_;  // 1 for an arm whose expected_ predicts its current target
  VisionFaults vision_;        // unseen points, outliers, lost targets
  std::vector<std::unique_ptr<CommandHistory>> history_;  // each arm's last commands
  std::vector<VecX> late_;                                // late frames brought forward
  std::vector<VecX> q_, s_, z_;                           // the state the problem uses
  std::vector<VecX> expected_, drift_;  // the features expected at expected_t_ + T_s, drifts
  double expected_t_ = 0.0;
  bool expected_valid_ = false;
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/perception/tracker.hxx>
#endif
