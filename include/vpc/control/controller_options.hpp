/// @file
/// @brief The controller's options: the budget and deadline of a step, then the solver strategy,
/// each lever with the options only it has, the stall escape, and the preset of the paper's
/// literal problem.
///
/// ControllerOptions{} with VpcOptions{} is the fast, convergent controller behind the project's
/// section 5 results (docs/design.md says what each lever buys). vpc::paper_exact() gives the
/// paper's problem as written: its cost alone, every row, no move blocking.
#pragma once

#include <optional>
#include <string>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/solver/solver_types.hpp>
#include <vpc/solver/strategy.hpp>

namespace vpc {

/// Estimating each target's own image motion (a swaying fruit) for the predictions: after each
/// step the controller keeps the features its model predicts at the next period, and the next
/// measurement's difference from them, per period, corrects the estimate d of the target's image
/// velocity, which the predictions add to the features' velocity (VpcProblem::set_feature_drift).
struct TargetMotion {
  double gain = 0.5;  ///< alpha in (0, 1]: d += alpha (s - s_predicted) / T_s at each step.
};

/// @brief Detecting a loop that has stalled pressed against a constraint, and escaping it.
///
/// A loop has stalled where, over `window` consecutive steps, each plan held a joint-limit or
/// distance row active (eq. 14, 16) and the measured image error (the sum over the arms of
/// |s - s*|^2) fell by less than `min_decrease`: the arms are held in a configuration from which
/// no plan of the horizon improves on standing still (StepResult::stuck). With two arms or more
/// and an arm-arm row pressed at the stall, the escape first has the arm nearest its goal (the
/// smallest |s - s*|^2) give way for `yield_periods`: its image weight
/// (VpcProblem::set_image_weight()) is `yield_weight`, so that the other passes. Then, or at once
/// otherwise, it adds the limit-push term (VpcProblem::set_limit_push()) to the cost, which moves
/// the joints pressed at their limits `push_margin` back inside them, so that the arms reach
/// their goals through their redundancy. The escape lasts until the error is below `release`
/// times its value at the stall, or for `max_periods` in all.
struct StallEscape {
  int window = 20;             ///< periods over which the error must fall, >= 1.
  double min_decrease = 0.05;  ///< the fraction by which it must fall, in (0, 1).
  double release = 0.5;        ///< the escape ends below this times the error at the stall, (0, 1).
  int max_periods = 600;       ///< the escape's longest duration, periods, >= 1.
  double push_weight = 1e-5;   ///< w of the limit-push term while escaping, > 0.
  double push_margin = 0.5;    ///< its margin inside the joint limits (rad or m), > 0.
  int yield_periods = 40;      ///< periods the arm nearest its goal gives way first, >= 0 (0: no
                               ///< yield, the limit push at once).
  double yield_weight = 0.1;   ///< its image weight while it gives way, in (0, 1].
};

/// Options of VpcController beyond the problem's.
struct ControllerOptions {
  /// The budget of one whole step, in objective evaluations over all its NLopt runs (>= 1): it
  /// ends a step at the same point on any machine (each run also stops at
  /// solver.max_evaluations). The deadline max_time_s is the safety net.
  int max_step_evaluations = 40;
  double max_time_s = 0.02;  ///< deadline of one whole step (every solve, the re-check, the
                             ///< fallback), seconds on the controller's clock
                             ///< (VpcController::set_clock()), > 0; each solver run keeps one
                             ///< iteration back from it (NloptSolver::iteration_s()).
  double feasibility_tolerance = 1e-6;  ///< largest violation accepted at the re-check, natural
                                        ///< units, >= 0.
  /// The target-motion estimate (swaying targets); nullopt (the default): the targets are taken
  /// as static. Off by default: on section 5.3's static targets it holds the loop in a stall
  /// (docs/campaigns.md, "Swaying targets").
  std::optional<TargetMotion> target_motion;
  /// Consecutive periods a target may have no usable point (all unseen or outliers), its
  /// features then all predicted, >= 0; beyond them its arm holds (StepStatus::TargetLost).
  int max_lost_periods = 10;
  /// A seen point farther than this from its prediction (normalised units, Euclidean, > 0) is
  /// an outlier, used as unseen; nullopt: no gate.
  std::optional<double> outlier_gate;
  /// With outlier_gate: a point gated out for more than this many consecutive periods (>= 1) is
  /// used as measured again (re-acquired): its measurements agree with each other, so the
  /// prediction is what went wrong.
  int outlier_reacquire_periods = 10;
  SolverStrategy strategy;  ///< the levers.
  SolverOptions solver;     ///< NLopt algorithm, evaluation cap of each run, tolerances.
  std::optional<StallEscape> stall_escape = StallEscape{};  ///< nullopt: no stall detection.
};

/// A whole configuration: the problem's options and the controller's.
struct VpcConfiguration {
  VpcOptions problem;
  ControllerOptions controller;
};

/// @brief The paper's literal problem: its cost alone (no input terms), its link segments
/// (CollisionModel::PaperSegments), every row given to the solver, every input free, the desired
/// depth z*, static targets. Slower and less convergent than the defaults (docs/benchmarks.md
/// measures it); the strategy's other levers do not change the problem, and the stall escape
/// changes it only while the loop is stalled.
VPC_INLINE VpcConfiguration paper_exact();

namespace detail {

/// @throws vpc::InvalidArgument naming the first option out of range, or a combination of
/// levers of which one has no effect.
VPC_INLINE void validate(const ControllerOptions& o);

}  // namespace detail
}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/control/controller_options.hxx>
#endif
