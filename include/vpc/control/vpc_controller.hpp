/// @file
/// @brief The receding-horizon controller (paper section 4.1): from the measured joints and
/// features, solve the problem of eq. (10)-(18) and apply the first input of the optimal sequence.
///
/// step() never throws for an expected outcome (ruckig style): a bad measurement, an infeasible
/// state, a solver fault or the deadline each give a StepStatus and a safe command. Targets and
/// obstacles may change between any two steps (set_target(), set_obstacles()). Points the camera
/// does not see (ArmMeasurement::seen) or gated out as outliers are taken from the model's
/// prediction; perception/tracker.hpp holds what the controller knows of its targets between steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/control/stall_watch.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/perception/tracker.hpp>
#include <vpc/prediction/resolved_rate.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/admissible.hpp>
#include <vpc/solver/cold_start.hpp>
#include <vpc/solver/recheck.hpp>
#include <vpc/solver/step_clock.hpp>
#include <vpc/solver/step_result.hpp>
#include <vpc/solver/step_solver.hpp>

namespace vpc {

namespace detail {
/// The step solver's part of the controller's options.
inline StepSolverOptions solver_options(const ControllerOptions& o) {
  return {o.strategy, o.solver, o.feasibility_tolerance};
}
}  // namespace detail

/// @brief Receding-horizon VPC of several arms: each step solves the problem from the measured
/// state and applies only the first input of its solution.
///
/// State kept between steps: the last feasible plan (the warm start, and the fallback when a
/// solve fails), its cost and whether it was a coupled solution near an arm-arm row or a stalled
/// one (which route the next step takes, solver/step_solver.hpp), which arms have a new target
/// since it was made (they start cold), the strategy's counters, the features the model predicts
/// for the next period (for unseen points and the target-motion estimate), each target's periods
/// without a usable point and the last commands (for late measurements), the stall watch
/// (control/stall_watch.hpp) and the arm that gives way in its escape, and the clock the deadline
/// is read on. Everything else is work space, sized at construction, so that a step after the
/// first allocates nothing in vpc.
///
/// Movable, not copyable: the problem, which the solvers refer to, lives on the heap, so that a
/// controller moved into an optional, a growing vector or by assignment steps exactly as the
/// original would have. A moved-from controller may only be assigned to or destroyed.
class VpcController {
 public:
  /// @throws vpc::InvalidArgument for bad options or tasks, naming the field.
  VpcController(std::vector<ArmTask> tasks,
                std::vector<Obstacle> obstacles,
                const VpcOptions& options = {},
                const ControllerOptions& controller = {});
  /// The same, from a whole configuration (e.g. vpc::paper_exact()).
  VpcController(std::vector<ArmTask> tasks,
                std::vector<Obstacle> obstacles,
                const VpcConfiguration& configuration)
      : VpcController(std::move(tasks),
                      std::move(obstacles),
                      configuration.problem,
                      configuration.controller) {}

  const VpcProblem& problem() const { return *problem_; }
  /// Number of arms, arm a's task (its current target), the period T_s.
  Index arms() const { return problem_->arms(); }
  const ArmTask& task(Index a) const { return problem_->task(a); }
  double dt() const { return problem_->options().dt; }
  const ControllerOptions& options() const { return options_; }
  /// How often each lever of the strategy acted.
  const StrategyCounters& counters() const { return solver_->counters(); }

  /// @brief The deadline and StepResult::solve_time_s read on `clock` (empty: steady_clock), and
  /// the iteration a run keeps back (NloptSolver::iteration_s()) on `work` (empty: thread CPU
  /// time), from the next step on. A test cuts the steps it chooses with a clock that jumps, and
  /// gives a `work` clock that stands still: the same loop on every machine (docs/design.md).
  void set_clock(StepClock clock, StepClock work = {}) {
    clock_ = std::move(clock);
    work_ = std::move(work);
  }
  /// Whether a last feasible plan is held (warm start and fallback available).
  bool has_plan() const { return have_plan_; }

  /// Forgets the last feasible plan: the next step starts cold.
  void reset();

  /// @brief Gives arm a (0-based) a new target, with as many points as the old one. The other
  /// arms keep their warm start; arm a starts cold at the next step. Allocates nothing.
  /// @throws vpc::InvalidArgument for an arm out of range or a bad target (size, finite, image
  /// bounds, depths > 0).
  void set_target(Index a, const VecX& s_star, const VecX& z_star);

  /// Arm a's estimate of its target's image velocity (ControllerOptions::target_motion; zero
  /// when off), as the last step used it.
  const VecX& target_drift(Index a) const { return problem_->feature_drift(a); }

  /// @brief Replaces the obstacles (any number); the plan is kept as the next warm start.
  /// Allocates (the rows of eq. 16 are rebuilt).
  /// @throws vpc::InvalidArgument as DistanceSet.
  void set_obstacles(std::vector<Obstacle> obstacles);

  /// @brief Sets the last feasible plan (x layout of VpcProblem), as if the previous step had
  /// returned it, with that step's StepResult::coupled and stalled: the next step warm-starts
  /// from it and may fall back on it, taking the path the loop took (replays, benchmarks); its
  /// own `stalled` is false (the cost before it is not known).
  /// @throws vpc::InvalidArgument if the size differs from problem().variables() or a value is
  /// not finite.
  void set_warm_start(const Eigen::Ref<const VecX>& plan,
                      bool coupled = false,
                      bool stalled = false);

  /// @brief The problem's values at a plan (x layout of VpcProblem) from the measured state of
  /// the last step, for inspection: a plan's predicted features, joints and distances (then also
  /// through problem().predicted_features() and predicted_joints()). Valid until the next call.
  /// @throws vpc::InvalidArgument for a plan of the wrong size or with a non-finite value.
  const Evaluation& evaluate(const Eigen::Ref<const VecX>& plan) {
    VPC_CHECK_SIZE("VpcController::evaluate", "plan (problem().variables())", n_, plan.size());
    return problem_->evaluate(plan, false);
  }

  /// @brief One control step at time t from the measured state of every arm.
  StepResult step(const std::vector<ArmMeasurement>& measurements, double t);

  /// @brief The same step, written into `res`: reusing one StepResult across steps, a step
  /// after the first allocates nothing in vpc (NLopt's C core allocates its own work arrays).
  /// The paper's loop: validate, start, solve, re-check, choose the command.
  void step(const std::vector<ArmMeasurement>& measurements, double t, StepResult& res);

 private:
  // A solved point, re-checked, whether the terminal rows were dropped to reach it, and what the
  // solver said.
  struct Candidate {
    VecX* x = nullptr;  // the point: x_, or x2_ for the solve without the terminal rows
    detail::SolveAttempt attempt;
    detail::Recheck check;
    bool terminal_dropped = false;
  };

  void clear(StepResult& res) const;

  // Validates the measurement and the measured state; false (with the status, a zero command and
  // no plan kept) if the step cannot solve.
  bool accept(const std::vector<ArmMeasurement>& m, double t, StepResult& res);

  // The start point x: per arm, the previous plan shifted (or unshifted, WarmStart::
  // ShiftedOrUnshifted) where it is usable, else the cold start; admissible. Returns whether
  // every arm starts warm.
  bool start_point(VecX& x);

  // The cold arms' part of x (the arms without a usable plan) from ColdStart::ResolvedRate
  // (solver/cold_start.hpp).
  void cold_start(VecX& x);

  // Whether arm k starts from the previous plan.
  bool warm_arm(std::size_t k) const {
    return have_plan_ && options_.strategy.warm_start != WarmStart::None && !tracker_.fresh(k);
  }

  // Solves from x0_ (into x_) and re-checks; where the terminal constraint may be out of reach of
  // the horizon, solves again without it (into x2_), so that the arms still make safe progress.
  // The candidate returned carries the point it chose.
  Candidate solve(bool warm, detail::StepBudget& budget);

  // The status and command of the step from the candidate at c.x: the solution if it meets every
  // row, else the rest of the last feasible plan if that still does, else zero.
  void choose_command(const Candidate& c, StepResult& res);

  // The last feasible plan shifted by one period, if it still meets every row from this state
  // (it becomes the plan); else zero, and no plan is kept.
  CommandSource fallback();

  // ControllerOptions::stall_escape: the limit-push term in the cost while the loop escapes a
  // stall, none otherwise.
  void escape();

  // After a step that solved: its measured image error and whether its plan is pressed, into the
  // stall watch. Steps with a held arm or without a plan are not pressed; Tracker::observe() has
  // evaluated the plan (Tracker::expected_valid()), so that this evaluation is the cached one.
  void watch_stall(StepResult& res);

  // Label of a violated row (building it allocates; called only for a violation that matters).
  std::string label(Index row) const;

  static constexpr double kNoCost = std::numeric_limits<double>::infinity();

  std::unique_ptr<VpcProblem> problem_;  // on the heap: the solvers refer to it
  ControllerOptions options_;
  std::unique_ptr<detail::StepSolver> solver_;
  Index n_;
  VecX x_, x0_, x2_;  // the solvers' points (work space): the solve, its start, the solve without
                      // the terminal rows (Candidate::x)
  VecX plan_;         // the last feasible plan
  VecX candidate_;    // the unshifted start, the cold start, the fallback (work space)
  bool have_plan_ = false;
  detail::RouteHint hint_;      // what the last plan's step found: coupled, stalled
  double last_cost_ = kNoCost;  // the last plan's cost (kNoCost: none comparable)
  std::vector<char> cold_;      // 1 for an arm that starts cold (work space)
  std::vector<std::unique_ptr<ResolvedRate>> rates_;  // the cold start of each arm
  detail::Tracker tracker_;   // the measured state, the expected features, the vision faults
  detail::StallWatch stall_;  // ControllerOptions::stall_escape
  Index yielding_ = -1;       // the arm that gives way while escaping (-1: none; escape())
  StepClock clock_, work_;    // empty: steady_seconds(), thread_cpu_seconds()
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/control/vpc_controller.hxx>
#endif
