/// @file
/// @brief The definitions of <vpc/control/vpc_controller.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/control/vpc_controller.hpp>

namespace vpc {

VPC_INLINE VpcController::VpcController(std::vector<ArmTask> tasks,
                                        std::vector<Obstacle> obstacles,
                                        const VpcOptions& options,
                                        const ControllerOptions& controller)
    : problem_(std::make_unique<VpcProblem>(std::move(tasks), std::move(obstacles), options)),
      options_((detail::validate(controller), controller)),
      n_(problem_->variables()),
      x_(VecX::Zero(n_)),
      x0_(VecX::Zero(n_)),
      x2_(VecX::Zero(n_)),
      plan_(VecX::Zero(n_)),
      candidate_(VecX::Zero(n_)),
      cold_(static_cast<std::size_t>(problem_->arms()), 0),
      tracker_(
          *problem_,
          {options_.outlier_gate, options_.outlier_reacquire_periods, options_.max_lost_periods,
           options_.target_motion ? std::optional<double>(options_.target_motion->gain)
                                  : std::nullopt}),
      stall_(options_.stall_escape ? options_.stall_escape->window : 0) {
  solver_ = std::make_unique<detail::StepSolver>(*problem_, detail::solver_options(options_));
  for (Index a = 0; a < problem_->arms(); ++a) {
    const ArmTask& t = problem_->task(a);
    rates_.push_back(std::make_unique<ResolvedRate>(t.model, t.s_star.size() / 2));
  }
}

VPC_INLINE void VpcController::reset() {
  have_plan_ = false;
  hint_ = {};
  last_cost_ = kNoCost;
  stall_.clear();
}

VPC_INLINE void VpcController::set_target(Index a, const VecX& s_star, const VecX& z_star) {
  problem_->set_target(a, s_star, z_star);
  tracker_.new_target(a);  // a new fruit: its motion is estimated afresh, never predicted
  last_cost_ = kNoCost;    // and the plan's cost is not comparable
  stall_.clear();          // nor its image error
}

VPC_INLINE void VpcController::set_obstacles(std::vector<Obstacle> obstacles) {
  problem_->set_obstacles(std::move(obstacles));
  const StrategyCounters counted = solver_->counters();
  solver_ = std::make_unique<detail::StepSolver>(*problem_, detail::solver_options(options_));
  solver_->counters() = counted;
  hint_ = {};
}

VPC_INLINE void VpcController::set_warm_start(const Eigen::Ref<const VecX>& plan,
                                              bool coupled,
                                              bool stalled) {
  VPC_CHECK_SIZE("VpcController::set_warm_start", "plan (problem().variables())", n_, plan.size());
  VPC_CHECK(plan.allFinite(), "VpcController::set_warm_start",
            "plan has a non-finite value; expected the finite plan of an earlier step");
  plan_ = plan;
  have_plan_ = true;
  hint_ = {coupled, stalled};
  last_cost_ = kNoCost;
  tracker_.plan_made();
}

VPC_INLINE StepResult VpcController::step(const std::vector<ArmMeasurement>& measurements,
                                          double t) {
  StepResult res;
  step(measurements, t, res);
  return res;
}

VPC_INLINE void VpcController::step(const std::vector<ArmMeasurement>& measurements,
                                    double t,
                                    StepResult& res) {
  const Deadline clock{&clock_, 0.0, &work_};
  const double start = clock.now();
  detail::StepBudget budget{{&clock_, start + options_.max_time_s, &work_},
                            options_.max_step_evaluations};
  clear(res);
  if (accept(measurements, t, res)) {
    escape();
    const bool warm = start_point(x0_);
    if (res.held_arms > 0) tracker_.vision().hold(*problem_, x0_);
    Candidate c = solve(warm, budget);
    if (res.held_arms > 0) {
      tracker_.vision().hold(*problem_, *c.x);
      c.check = detail::recheck(*problem_, *c.x);
    }
    choose_command(c, res);
    if (res.held_arms > 0) tracker_.vision().report(options_.max_lost_periods, res);
    tracker_.observe(*problem_, res, t);
    watch_stall(res);
  } else {
    stall_.clear();
  }
  tracker_.record(t, dt(), res);  // the commands, for late measurements
  res.solve_time_s = clock.now() - start;
}

VPC_INLINE void VpcController::clear(StepResult& res) const {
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

VPC_INLINE bool VpcController::accept(const std::vector<ArmMeasurement>& m,
                                      double t,
                                      StepResult& res) {
  if (!tracker_.prepare(*problem_, m, t, res)) {
    res.status = StepStatus::InvalidInput;
    have_plan_ = false;
    return false;
  }
  if (res.held_arms > 0 && have_plan_) tracker_.vision().hold(*problem_, plan_);
  problem_->set_state(tracker_.q(), tracker_.s(), tracker_.z(), t);
  problem_->set_terminal_active(true);
  tracker_.estimate_motion(*problem_, t);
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
  tracker_.forget_expected();
  return false;
}

VPC_INLINE bool VpcController::start_point(VecX& x) {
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
                          unshifted =
                              detail::judge(*problem_, candidate_, options_.feasibility_tolerance);
    if (unshifted.feasible && (!shifted.feasible || unshifted.cost < shifted.cost)) {
      x = candidate_;
      ++solver_->counters().unshifted_starts;
    }
  }
  return warm;
}

VPC_INLINE void VpcController::cold_start(VecX& x) {
  if (options_.strategy.cold_start != ColdStart::ResolvedRate) return;
  for (std::size_t k = 0; k < cold_.size(); ++k) cold_[k] = warm_arm(k) ? 0 : 1;
  solver_->counters().resolved_rate_starts +=
      detail::resolved_rate_start(*problem_, rates_, tracker_.q(), tracker_.s(), tracker_.z(),
                                  cold_, options_.feasibility_tolerance, candidate_, x);
}

VPC_INLINE VpcController::Candidate VpcController::solve(bool warm, detail::StepBudget& budget) {
  const double tol = options_.feasibility_tolerance;
  Candidate c;
  c.x = &x_;
  x_ = x0_;
  c.attempt = solver_->solve(x_, warm, hint_, budget);
  c.check = detail::recheck(*problem_, x_);
  if (!problem_->options().terminal || detail::is_broken(c.attempt.outcome.status) ||
      (c.check.violation.value <= tol && c.check.terminal <= tol) || budget.evaluations < 1 ||
      budget.deadline.left() <= detail::kMinSolveLeftS) {
    return c;
  }
  problem_->set_terminal_active(false);
  Candidate d;
  d.x = &x2_;
  d.terminal_dropped = true;
  x2_ = c.check.violation.value <= tol ? x_ : x0_;
  d.attempt = solver_->solve(x2_, warm, hint_, budget);
  d.check = detail::recheck(*problem_, x2_);
  problem_->set_terminal_active(true);
  d.attempt.outcome.evaluations += c.attempt.outcome.evaluations;
  if (d.check.violation.value <= tol || d.check.violation.value < c.check.violation.value) {
    d.check = detail::recheck(*problem_, x2_);  // the terminal violation, its rows back on
    return d;
  }
  c.terminal_dropped = true;
  c.attempt.outcome.evaluations = d.attempt.outcome.evaluations;
  return c;
}

VPC_INLINE void VpcController::choose_command(const Candidate& c, StepResult& res) {
  const double tol = options_.feasibility_tolerance;
  const SolverOutcome& out = c.attempt.outcome;
  res.evaluations = out.evaluations;
  res.solver_status = out.status;
  res.nlopt_code = out.nlopt_code;
  res.max_violation = c.check.violation.value;
  res.terminal_violation = c.check.terminal;
  double cost = std::numeric_limits<double>::infinity();
  try {
    cost = problem_->evaluate(*c.x, false).cost;
  } catch (const std::exception&) {
  }
  res.cost = cost;
  if (c.check.violation.value > tol) res.worst_constraint = label(c.check.violation.row);
  const bool capped =
      out.status == SolverStatus::MaxTime || out.status == SolverStatus::MaxEvaluations;
  const bool feasible =
      c.check.violation.value <= tol && !detail::is_broken(out.status) && std::isfinite(cost);
  // A step the clock cut (SolverStatus::MaxTime) does not judge the route: how far its cost
  // fell says how much time it had, not whether the arms in turn still progress.
  const bool cut = out.status == SolverStatus::MaxTime;
  const detail::RouteHint judged = std::exchange(hint_, {});
  const double last_cost = std::exchange(last_cost_, kNoCost);
  if (feasible) {
    res.source = CommandSource::Solution;
    plan_ = *c.x;
    have_plan_ = true;
    tracker_.plan_made();
    // Where a solve with the arm-arm rows ends with one near active, the arms solved alone at
    // the next step would cross it; a split solution may have one near active and the next
    // split solve still succeed: no hold then.
    res.coupled = hint_.coupled =
        solver_->splittable() && c.attempt.route != detail::SolveRoute::Apart &&
        options_.strategy.screening &&
        detail::coupling_near_active(*problem_, problem_->evaluate(*c.x, false),
                                     options_.strategy.screening->margin);
    // With the arms in turn, a plan whose cost barely fell, or one near the other arm with an
    // arm idle at its goal (which its own solve never moves out of the way), stalled. A whole
    // solve is kept while its cost falls as fast as taking turns would have to, and hands back
    // to the arms in turn where it falls less (or there is no last cost to compare with).
    const bool fell = cost < (1.0 - detail::kInTurnMinDecrease) * last_cost;
    const bool whole = c.attempt.route == detail::SolveRoute::Whole;
    res.stalled = hint_.stalled =
        solver_->in_turn() &&
        ((whole ? fell && std::isfinite(last_cost) : !fell) ||
         (res.coupled && detail::one_arm_idle(problem_->evaluate(*c.x, false))));
    last_cost_ = cost;
    if (cut) {  // the route stays as the last uncut step judged it, against that step's cost
      res.stalled = hint_.stalled = judged.stalled;
      last_cost_ = last_cost;
    }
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
    if (cut) {  // nor does a cut step whose point is infeasible
      hint_ = judged;
      last_cost_ = last_cost;
    }
  }
  if (res.source == CommandSource::Zero) return;
  for (Index a = 0; a < problem_->arms(); ++a) {
    res.command[static_cast<std::size_t>(a)] =
        plan_.segment(problem_->x_offset(a), problem_->task(a).model.dof());
  }
  res.plan = plan_;
}

VPC_INLINE CommandSource VpcController::fallback() {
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

VPC_INLINE void VpcController::escape() {
  const bool on = options_.stall_escape && stall_.escaping();
  if (!on) yielding_ = -1;
  if (on) ++solver_->counters().escape_steps;
  const bool yield =
      on && yielding_ >= 0 && stall_.escape_periods() < options_.stall_escape->yield_periods;
  const bool push = on && !yield;
  problem_->set_limit_push(push ? options_.stall_escape->push_weight : 0.0,
                           push ? options_.stall_escape->push_margin : 0.0);
  for (Index a = 0; a < problem_->arms(); ++a) {
    problem_->set_image_weight(a,
                               yield && a == yielding_ ? options_.stall_escape->yield_weight : 1.0);
  }
}

VPC_INLINE void VpcController::watch_stall(StepResult& res) {
  if (!options_.stall_escape) return;
  const bool pressed = res.held_arms == 0 && res.source != CommandSource::Zero &&
                       tracker_.expected_valid() &&
                       detail::pressed(*problem_, problem_->evaluate(res.plan, false));
  if (stall_.update(detail::image_error(*problem_, tracker_.s()), pressed,
                    *options_.stall_escape)) {
    ++solver_->counters().stalls;
    yielding_ =
        detail::nearest_goal_arm(*problem_, tracker_.s(), problem_->evaluate(res.plan, false));
  }
  res.stuck = stall_.escaping();
}

VPC_INLINE std::string VpcController::label(Index row) const {
  if (row >= 0) return problem_->row_label(row);
  if (row == Violation::kBox) return "velocity bound (eq. 13)";
  if (row == Violation::kPrediction) return "prediction: a target point behind its camera";
  return "";
}

}  // namespace vpc
