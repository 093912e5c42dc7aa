/// @file
/// @brief The receding-horizon controller (paper section 4.1): from the measured joints and
/// features, solve the problem of eq. (10)-(18) and apply the first input of the optimal sequence.
///
/// step() never throws for an expected outcome (ruckig style): a bad measurement, an infeasible
/// state, a solver fault or the deadline each give a StepStatus and a safe command. Targets and
/// obstacles may change between any two steps (set_target(), set_obstacles()). Points the camera
/// does not see (ArmMeasurement::seen) or gated out as outliers are taken from the model's
/// prediction (detail/vision_faults.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/control/resolved_rate.hpp>
#include <vpc/control/step_clock.hpp>
#include <vpc/control/step_result.hpp>
#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/detail/admissible.hpp>
#include <vpc/detail/cold_start.hpp>
#include <vpc/detail/latency.hpp>
#include <vpc/detail/measurement_check.hpp>
#include <vpc/detail/recheck.hpp>
#include <vpc/detail/stall_watch.hpp>
#include <vpc/detail/step_solver.hpp>
#include <vpc/detail/vision_faults.hpp>

namespace vpc {

/// @brief Receding-horizon VPC of several arms: each step solves the problem from the measured
/// state and applies only the first input of its solution.
///
/// State kept between steps: the last feasible plan (the warm start, and the fallback when a
/// solve fails), its cost and whether it was a coupled solution near an arm-arm row or a stalled
/// one (which route the next step takes, detail/step_solver.hpp), which arms have a new target
/// since it was made (they start cold), the strategy's counters, the features the model predicts
/// for the next period (for unseen points and the target-motion estimate), each target's periods
/// without a usable point and the last commands (for late measurements), the stall watch
/// (detail/stall_watch.hpp) and the clock the deadline is read on. Everything else is work
/// space, sized at construction, so that a step after the first allocates nothing in vpc.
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
                const ControllerOptions& controller = {})
      : problem_(std::make_unique<VpcProblem>(std::move(tasks), std::move(obstacles), options)),
        options_((detail::validate(controller), controller)),
        n_(problem_->variables()),
        x_(VecX::Zero(n_)),
        x0_(VecX::Zero(n_)),
        x2_(VecX::Zero(n_)),
        plan_(VecX::Zero(n_)),
        candidate_(VecX::Zero(n_)),
        fresh_(static_cast<std::size_t>(problem_->arms()), 1),
        trusted_(static_cast<std::size_t>(problem_->arms()), 0),
        cold_(static_cast<std::size_t>(problem_->arms()), 0),
        vision_(problem_->arms()),
        stall_(options_.stall_escape ? options_.stall_escape->window : 0) {
    solver_ = std::make_unique<detail::StepSolver>(*problem_, options_);
    for (Index a = 0; a < problem_->arms(); ++a) {
      const ArmTask& t = problem_->task(a);
      rates_.push_back(std::make_unique<ResolvedRate>(t.model, t.s_star.size() / 2));
      history_.push_back(std::make_unique<detail::CommandHistory>(t.model, t.s_star.size() / 2));
      late_.push_back(t.s_star);
      q_.push_back(VecX::Zero(t.model.dof()));
      s_.push_back(t.s_star);
      z_.push_back(t.z_star);
      expected_.push_back(t.s_star);
      drift_.push_back(VecX::Zero(t.s_star.size()));
    }
  }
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
  void reset() {
    have_plan_ = false;
    hint_ = {};
    last_cost_ = kNoCost;
    stall_.clear();
  }

  /// @brief Gives arm a (0-based) a new target, with as many points as the old one. The other
  /// arms keep their warm start; arm a starts cold at the next step. Allocates nothing.
  /// @throws vpc::InvalidArgument for an arm out of range or a bad target (size, finite, image
  /// bounds, depths > 0).
  void set_target(Index a, const VecX& s_star, const VecX& z_star) {
    problem_->set_target(a, s_star, z_star);
    fresh_[static_cast<std::size_t>(a)] = 1;    // a new fruit: its motion is estimated afresh
    trusted_[static_cast<std::size_t>(a)] = 0;  // and its points were never predicted
    last_cost_ = kNoCost;                       // and the plan's cost is not comparable
    stall_.clear();                             // nor its image error
  }

  /// Arm a's estimate of its target's image velocity (ControllerOptions::target_motion; zero
  /// when off), as the last step used it.
  const VecX& target_drift(Index a) const { return problem_->feature_drift(a); }

  /// @brief Replaces the obstacles (any number); the plan is kept as the next warm start.
  /// Allocates (the rows of eq. 16 are rebuilt).
  /// @throws vpc::InvalidArgument as DistanceSet.
  void set_obstacles(std::vector<Obstacle> obstacles) {
    problem_->set_obstacles(std::move(obstacles));
    const StrategyCounters counted = solver_->counters();
    solver_ = std::make_unique<detail::StepSolver>(*problem_, options_);
    solver_->counters() = counted;
    hint_ = {};
  }

  /// @brief Sets the last feasible plan (x layout of VpcProblem), as if the previous step had
  /// returned it, with that step's StepResult::coupled and stalled: the next step warm-starts
  /// from it and may fall back on it, taking the path the loop took (replays, benchmarks); its
  /// own `stalled` is false (the cost before it is not known).
  /// @throws vpc::InvalidArgument if the size differs from problem().variables() or a value is
  /// not finite.
  void set_warm_start(const Eigen::Ref<const VecX>& plan,
                      bool coupled = false,
                      bool stalled = false) {
    VPC_CHECK_SIZE("VpcController::set_warm_start", "plan (problem().variables())", n_,
                   plan.size());
    VPC_CHECK(plan.allFinite(), "VpcController::set_warm_start",
              "plan has a non-finite value; expected the finite plan of an earlier step");
    plan_ = plan;
    have_plan_ = true;
    hint_ = {coupled, stalled};
    last_cost_ = kNoCost;
    std::fill(fresh_.begin(), fresh_.end(), 0);
  }

  /// @brief The problem's values at a plan (x layout of VpcProblem) from the measured state of
  /// the last step, for inspection: a plan's predicted features, joints and distances (then also
  /// through problem().predicted_features() and predicted_joints()). Valid until the next call.
  /// @throws vpc::InvalidArgument for a plan of the wrong size or with a non-finite value.
  const Evaluation& evaluate(const Eigen::Ref<const VecX>& plan) {
    VPC_CHECK_SIZE("VpcController::evaluate", "plan (problem().variables())", n_, plan.size());
    return problem_->evaluate(plan, false);
  }

  /// @brief One control step at time t from the measured state of every arm.
  StepResult step(const std::vector<ArmMeasurement>& measurements, double t) {
    StepResult res;
    step(measurements, t, res);
    return res;
  }

  /// @brief The same step, written into `res`: reusing one StepResult across steps, a step
  /// after the first allocates nothing in vpc (NLopt's C core allocates its own work arrays).
  /// The paper's loop: validate, start, solve, re-check, choose the command.
  void step(const std::vector<ArmMeasurement>& measurements, double t, StepResult& res) {
    const Deadline clock{&clock_, 0.0, &work_};
    const double start = clock.now();
    detail::StepBudget budget{{&clock_, start + options_.max_time_s, &work_},
                              options_.max_step_evaluations};
    clear(res);
    if (accept(measurements, t, res)) {
      escape();
      const bool warm = start_point(x0_);
      if (res.held_arms > 0) vision_.hold(*problem_, x0_);
      Candidate c = solve(warm, budget);
      if (res.held_arms > 0) {
        vision_.hold(*problem_, x_);
        c.check = detail::recheck(*problem_, x_);
      }
      choose_command(c, res);
      if (res.held_arms > 0) vision_.report(options_.max_lost_periods, res);
      expect_next(res, t);
      watch_stall(res);
    } else {
      stall_.clear();
    }
    for (std::size_t a = 0; a < history_.size(); ++a) {  // the commands, for late measurements
      if (!std::isfinite(t)) {
        history_[a]->clear();
      } else if (res.status == StepStatus::InvalidInput) {  // the command was zero
        history_[a]->record_stop(t, dt());
      } else {
        history_[a]->record(t, q_[a], res.command[a]);
      }
    }
    res.solve_time_s = clock.now() - start;
  }

 private:
  // A solved point (x_) re-checked, whether the terminal rows were dropped to reach it, and what
  // the solver said.
  struct Candidate {
    detail::SolveAttempt attempt;
    detail::Recheck check;
    bool terminal_dropped = false;
  };

  void clear(StepResult& res) const {
    res.status = StepStatus::SolverFailure;
    res.source = CommandSource::Zero;
    res.command.resize(static_cast<std::size_t>(problem_->arms()));
    for (Index a = 0; a < problem_->arms(); ++a) {
      res.command[static_cast<std::size_t>(a)].setZero(problem_->task(a).model.dof());
    }
    res.plan.setZero(n_);
    res.cost = res.max_violation = res.terminal_violation = 0.0;
    res.worst_constraint.clear();
    res.evaluations = 0;
    res.coupled = res.stalled = res.stuck = false;
    res.solver_status = SolverStatus::Failure;
    res.nlopt_code = 0;
    res.message.clear();
    res.predicted_points = res.outliers = res.held_arms = 0;
    res.held.assign(static_cast<std::size_t>(problem_->arms()), false);
  }

  // Validates the measurement and the measured state; false (with the status, a zero command and
  // no plan kept) if the step cannot solve.
  bool accept(const std::vector<ArmMeasurement>& m, double t, StepResult& res) {
    const auto task_of = [this](Index a) -> const ArmTask& { return problem_->task(a); };
    const bool real = problem_->options().depth == DepthPolicy::Real;
    if (!detail::measurement_valid("[vpc] VpcController::step: ", problem_->arms(), task_of, real,
                                   m, t, &res.message, true) ||
        !bring_forward(m, t, res.message)) {
      res.status = StepStatus::InvalidInput;
      have_plan_ = false;
      expected_valid_ = false;
      vision_.clear_holds();
      return false;
    }
    const double dt = problem_->options().dt;
    const bool follows = expected_valid_ && std::abs(t - expected_t_ - dt) <= 0.5 * dt;
    for (std::size_t a = 0; a < m.size(); ++a) {
      const ArmTask& task = problem_->task(static_cast<Index>(a));
      q_[a] = m[a].q;
      const VecX* predicted = follows && trusted_[a] != 0 ? &expected_[a] : nullptr;
      const detail::Sight sight =
          vision_.fill(a, m[a], m[a].captured_at ? late_[a] : m[a].s, predicted,
                       options_.outlier_gate, options_.outlier_reacquire_periods,
                       options_.max_lost_periods, s_[a], res.predicted_points, res.outliers);
      if (sight != detail::Sight::Held) continue;
      ++res.held_arms;
      res.held[a] = true;
      s_[a] = task.s_star;  // no image error: the solver leaves the arm where it is
    }
    if (res.held_arms > 0 && have_plan_) vision_.hold(*problem_, plan_);
    problem_->set_state(q_, s_, z_, t);
    problem_->set_terminal_active(true);
    estimate_target_motion(t);
    try {
      if (problem_->state_inside(options_.feasibility_tolerance, &res.message)) return true;
      res.status = StepStatus::StateInfeasible;
      res.message.insert(0, "[vpc] VpcController::step: ");
    } catch (const std::exception& e) {  // the rows cannot be evaluated at all
      res.status = StepStatus::SolverFailure;
      res.message.assign("[vpc] VpcController::step: the constraints cannot be evaluated: ")
          .append(e.what());
    }
    have_plan_ = false;
    expected_valid_ = false;
    return false;
  }

  // The depths the problem uses, then each late measurement's features brought forward to t with
  // the commands applied since its capture (into late_); false, with why, for a capture time
  // after t or not covered by the commands kept.
  bool bring_forward(const std::vector<ArmMeasurement>& m, double t, std::string& why) {
    const bool real = problem_->options().depth == DepthPolicy::Real;
    const double dt = problem_->options().dt;
    for (std::size_t a = 0; a < m.size(); ++a) {
      const ArmTask& task = problem_->task(static_cast<Index>(a));
      for (Index i = 0; i < z_[a].size(); ++i) {
        z_[a](i) = !real ? task.z_star(i) : detail::point_seen(m[a], i) ? m[a].z(i) : z_[a](i);
      }
      if (!m[a].captured_at) continue;
      const double tc = *m[a].captured_at;
      late_[a] = m[a].s;
      if (std::isfinite(tc) && tc <= t &&
          (tc >= t - 1e-9 * dt ||
           history_[a]->advance(late_[a], m[a].seen, z_[a], task.s_star, tc, t, dt))) {
        continue;
      }
      why = "[vpc] VpcController::step: arm " + std::to_string(a + 1) +
            ": captured_at = " + detail::to_text(tc) +
            " s; expected a finite time <= t = " + detail::to_text(t) + " s, within the " +
            std::to_string(detail::CommandHistory::kPeriods) +
            " periods of commands kept since the last invalid step";
      return false;
    }
    return true;
  }

  // ControllerOptions::target_motion: each arm's drift estimate corrected by the measurement's
  // difference from the features predicted one period ago (restarted at zero for a new target or
  // after a step that did not predict this one).
  void estimate_target_motion(double t) {
    if (!options_.target_motion) return;
    const double dt = problem_->options().dt;
    const bool follows = expected_valid_ && std::abs(t - expected_t_ - dt) <= 0.5 * dt;
    for (Index a = 0; a < problem_->arms(); ++a) {
      const std::size_t k = static_cast<std::size_t>(a);
      drift_[k] = problem_->feature_drift(a);
      if (follows && fresh_[k] == 0 && !vision_.held(k)) {
        drift_[k] += (options_.target_motion->gain / dt) * (s_[k] - expected_[k]);
      } else {
        drift_[k].setZero();
      }
      problem_->set_feature_drift(a, drift_[k]);
    }
    expected_valid_ = false;
  }

  // The features the model predicts at the next period under the applied plan: the next step's
  // unseen points and target-motion correction. A held arm keeps its last prediction (it does
  // not move).
  void expect_next(const StepResult& res, double t) {
    try {
      problem_->evaluate(res.plan, false);
      for (Index a = 0; a < problem_->arms(); ++a) {
        const std::size_t k = static_cast<std::size_t>(a);
        if (vision_.held(k)) continue;
        expected_[k] = problem_->predicted_features(a).head(problem_->task(a).s_star.size());
        trusted_[k] = 1;
      }
      expected_t_ = t;
      expected_valid_ = true;
    } catch (const std::exception&) {
      expected_valid_ = false;
    }
  }

  // The start point x: per arm, the previous plan shifted (or unshifted, WarmStart::
  // ShiftedOrUnshifted) where it is usable, else the cold start; admissible. Returns whether
  // every arm starts warm.
  bool start_point(VecX& x) {
    const WarmStart mode = options_.strategy.warm_start;
    const bool plan = have_plan_ && mode != WarmStart::None;
    bool warm = plan;
    x.setZero();
    for (Index a = 0; a < problem_->arms(); ++a) {
      const bool arm_warm = warm_arm(static_cast<std::size_t>(a));
      warm = warm && arm_warm;
      const Index off = problem_->x_offset(a), nb = problem_->arm_variables(a);
      const Index dof = problem_->task(a).model.dof();
      if (arm_warm) problem_->blocking().shift(plan_.segment(off, nb), dof, x.segment(off, nb));
    }
    detail::make_admissible(*problem_, x);
    if (!warm) cold_start(x);
    if (warm && mode == WarmStart::ShiftedOrUnshifted) {
      candidate_ = plan_;
      detail::make_admissible(*problem_, candidate_);
      const detail::Verdict shifted = detail::judge(*problem_, x, options_.feasibility_tolerance),
                            unshifted = detail::judge(*problem_, candidate_,
                                                      options_.feasibility_tolerance);
      if (unshifted.feasible && (!shifted.feasible || unshifted.cost < shifted.cost)) {
        x = candidate_;
        ++solver_->counters().unshifted_starts;
      }
    }
    return warm;
  }

  // The cold arms' part of x (the arms without a usable plan) from ColdStart::ResolvedRate
  // (detail/cold_start.hpp).
  void cold_start(VecX& x) {
    if (options_.strategy.cold_start != ColdStart::ResolvedRate) return;
    for (std::size_t k = 0; k < cold_.size(); ++k) cold_[k] = warm_arm(k) ? 0 : 1;
    solver_->counters().resolved_rate_starts += detail::resolved_rate_start(
        *problem_, rates_, q_, s_, z_, cold_, options_.feasibility_tolerance, candidate_, x);
  }

  // Whether arm k starts from the previous plan.
  bool warm_arm(std::size_t k) const {
    return have_plan_ && options_.strategy.warm_start != WarmStart::None && fresh_[k] == 0;
  }

  // Solves from x0_ into x_ and re-checks; where the terminal constraint may be out of reach of
  // the horizon, solves again without it, so that the arms still make safe progress.
  Candidate solve(bool warm, detail::StepBudget& budget) {
    const double tol = options_.feasibility_tolerance;
    Candidate c;
    x_ = x0_;
    c.attempt = solver_->solve(x_, warm, hint_, budget);
    c.check = detail::recheck(*problem_, x_);
    if (!problem_->options().terminal || detail::is_broken(c.attempt.outcome.status) ||
        (c.check.violation.value <= tol && c.check.terminal <= tol) || budget.evaluations < 1 ||
        budget.deadline.left() <= kMinRetryS) {
      return c;
    }
    problem_->set_terminal_active(false);
    Candidate d;
    d.terminal_dropped = true;
    x2_ = c.check.violation.value <= tol ? x_ : x0_;
    d.attempt = solver_->solve(x2_, warm, hint_, budget);
    d.check = detail::recheck(*problem_, x2_);
    problem_->set_terminal_active(true);
    d.attempt.outcome.evaluations += c.attempt.outcome.evaluations;
    if (d.check.violation.value <= tol || d.check.violation.value < c.check.violation.value) {
      x_ = x2_;
      d.check =
          detail::recheck(*problem_, x_);  // the terminal violation, with the terminal rows back on
      d.terminal_dropped = true;
      return d;
    }
    c.terminal_dropped = true;
    c.attempt.outcome.evaluations = d.attempt.outcome.evaluations;
    return c;
  }

  // The status and command of the step from the candidate at x_: the solution if it meets every
  // row, else the rest of the last feasible plan if that still does, else zero.
  void choose_command(const Candidate& c, StepResult& res) {
    const double tol = options_.feasibility_tolerance;
    const SolverOutcome& out = c.attempt.outcome;
    res.evaluations = out.evaluations;
    res.solver_status = out.status;
    res.nlopt_code = out.nlopt_code;
    res.max_violation = c.check.violation.value;
    res.terminal_violation = c.check.terminal;
    double cost = std::numeric_limits<double>::infinity();
    try {
      cost = problem_->evaluate(x_, false).cost;
    } catch (const std::exception&) {
    }
    res.cost = cost;
    if (c.check.violation.value > tol) res.worst_constraint = label(c.check.violation.row);
    const bool capped =
        out.status == SolverStatus::MaxTime || out.status == SolverStatus::MaxEvaluations;
    const bool feasible =
        c.check.violation.value <= tol && !detail::is_broken(out.status) && std::isfinite(cost);
    hint_ = {};
    const double last_cost = std::exchange(last_cost_, kNoCost);
    if (feasible) {
      res.source = CommandSource::Solution;
      plan_ = x_;
      have_plan_ = true;
      std::fill(fresh_.begin(), fresh_.end(), 0);
      // Where a solve with the arm-arm rows ends with one near active, the arms solved alone at
      // the next step would cross it; a split solution may have one near active and the next
      // split solve still succeed: no hold then.
      res.coupled = hint_.coupled =
          solver_->splittable() && c.attempt.route != detail::SolveRoute::Apart &&
          options_.strategy.screening &&
          detail::coupling_near_active(*problem_, problem_->evaluate(x_, false),
                                       options_.strategy.screening->margin);
      // With the arms in turn, a plan whose cost barely fell, or one near the other arm with an
      // arm idle at its goal (which its own solve never moves out of the way), stalled.
      res.stalled = hint_.stalled =
          solver_->in_turn() &&
          (!(cost < (1.0 - detail::kInTurnMinDecrease) * last_cost) ||
           (res.coupled && detail::one_arm_idle(problem_->evaluate(x_, false))));
      last_cost_ = cost;
      if (capped) {
        res.status = StepStatus::TimeBudgetHit;
        res.message.append("solver stopped by ")
            .append(to_string(out.status))
            .append("; its point is feasible and applied");
      } else if (problem_->options().terminal && (c.check.terminal > tol || c.terminal_dropped)) {
        res.status = StepStatus::TerminalInfeasible;
        res.message.append(
            "the terminal constraint (eq. 17) cannot be met within the horizon; applying the best "
            "safe input without it");
      } else if (out.status == SolverStatus::Converged) {
        res.status = StepStatus::Solved;
      } else {
        res.status = StepStatus::SolverFailure;
        res.message.append("NLopt: ")
            .append(to_string(out.status))
            .append("; its last point is feasible and applied");
      }
    } else {
      res.status = capped                                  ? StepStatus::TimeBudgetHit
                   : out.status == SolverStatus::Converged ? StepStatus::Infeasible
                                                           : StepStatus::SolverFailure;
      res.message.append("NLopt: ").append(to_string(out.status));
      if (!out.message.empty()) res.message.append(" (").append(out.message).append(")");
      res.message.append("; largest violation ").append(detail::to_text(c.check.violation.value));
      if (!res.worst_constraint.empty()) res.message.append(" at ").append(res.worst_constraint);
      res.source = fallback();
    }
    if (res.source == CommandSource::Zero) return;
    for (Index a = 0; a < problem_->arms(); ++a) {
      res.command[static_cast<std::size_t>(a)] =
          plan_.segment(problem_->x_offset(a), problem_->task(a).model.dof());
    }
    res.plan = plan_;
  }

  // The last feasible plan shifted by one period, if it still meets every row from this state
  // (it becomes the plan); else zero, and no plan is kept.
  CommandSource fallback() {
    if (!have_plan_) return CommandSource::Zero;
    for (Index a = 0; a < problem_->arms(); ++a) {
      const Index off = problem_->x_offset(a), nb = problem_->arm_variables(a);
      problem_->blocking().shift(plan_.segment(off, nb), problem_->task(a).model.dof(),
                                 candidate_.segment(off, nb));
    }
    detail::make_admissible(*problem_, candidate_);
    if (detail::judge(*problem_, candidate_, options_.feasibility_tolerance).feasible) {
      plan_ = candidate_;
      return CommandSource::PreviousPlan;
    }
    have_plan_ = false;
    return CommandSource::Zero;
  }

  // ControllerOptions::stall_escape: the limit-push term in the cost while the loop escapes a
  // stall, none otherwise.
  void escape() {
    const bool on = options_.stall_escape && stall_.escaping();
    if (on) ++solver_->counters().escape_steps;
    problem_->set_limit_push(on ? options_.stall_escape->push_weight : 0.0,
                             on ? options_.stall_escape->push_margin : 0.0);
  }

  // After a step that solved: its measured image error and whether its plan is pressed, into the
  // stall watch. Steps with a held arm or without a plan are not pressed; expect_next() has
  // evaluated the plan (expected_valid_), so that this evaluation is the cached one.
  void watch_stall(StepResult& res) {
    if (!options_.stall_escape) return;
    const bool pressed = res.held_arms == 0 && res.source != CommandSource::Zero &&
                         expected_valid_ &&
                         detail::pressed(*problem_, problem_->evaluate(res.plan, false));
    if (stall_.update(detail::image_error(*problem_, s_), pressed, *options_.stall_escape)) {
      ++solver_->counters().stalls;
    }
    res.stuck = stall_.escaping();
  }

  // Label of a violated row (building it allocates; called only for a violation that matters).
  std::string label(Index row) const {
    if (row >= 0) return problem_->row_label(row);
    if (row == Violation::kBox) return "velocity bound (eq. 13)";
    if (row == Violation::kPrediction) return "prediction: a target point behind its camera";
    return "";
  }

  static constexpr double kMinRetryS = 1e-4;  // no terminal-free solve with less time left
  static constexpr double kNoCost = std::numeric_limits<double>::infinity();

  std::unique_ptr<VpcProblem> problem_;  // on the heap: the solvers refer to it
  ControllerOptions options_;
  std::unique_ptr<detail::StepSolver> solver_;
  Index n_;
  VecX x_, x0_, x2_;  // the solver's point, the start, the start of the terminal-free solve
  VecX plan_;         // the last feasible plan
  VecX candidate_;    // the unshifted start, the cold start, the fallback (work space)
  bool have_plan_ = false;
  detail::RouteHint hint_;       // what the last plan's step found: coupled, stalled
  double last_cost_ = kNoCost;   // the last plan's cost (kNoCost: none comparable)
  std::vector<char> fresh_;      // 1 for an arm whose target changed since the plan was made
  std::vector<char> trusted_;    // 1 for an arm whose expected_ predicts its current target
  std::vector<char> cold_;       // 1 for an arm that starts cold (work space)
  detail::VisionFaults vision_;  // unseen points, outliers, lost targets
  std::vector<std::unique_ptr<ResolvedRate>> rates_;              // the cold start of each arm
  std::vector<std::unique_ptr<detail::CommandHistory>> history_;  // each arm's last commands
  std::vector<VecX> late_;              // late measurements brought forward (work space)
  std::vector<VecX> q_, s_, z_;         // the measured state, as the problem uses it
  std::vector<VecX> expected_, drift_;  // the features predicted for expected_t_ + T_s, drifts
  double expected_t_ = 0.0;
  bool expected_valid_ = false;
  detail::StallWatch stall_;  // ControllerOptions::stall_escape
  StepClock clock_, work_;    // empty: steady_seconds(), thread_cpu_seconds()
};

}  // namespace vpc
