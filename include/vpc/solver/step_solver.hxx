/// @file
/// @brief The definitions of <vpc/solver/step_solver.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/step_solver.hpp>

namespace vpc::detail {

VPC_INLINE StepSolver::StepSolver(VpcProblem& p, const StepSolverOptions& o)
    : p_(p),
      o_(o),
      ws_(p),
      pre_(p.variables()),
      view_(p, ws_),
      whole_(static_cast<unsigned>(p.variables()), max_rows(p), o.solver),
      u_(static_cast<std::size_t>(p.variables()), 0.0),
      free_lower_(u_.size(), -HUGE_VAL),
      free_upper_(u_.size(), HUGE_VAL),
      xv_(VecX::Zero(p.variables())),
      joined_(VecX::Zero(p.variables())),
      arm_x_(VecX::Zero(p.variables())) {
  for (Index a = 0; splittable() && a < p.arms(); ++a) {
    const unsigned nb = static_cast<unsigned>(p.arm_variables(a));
    arms_.push_back(std::make_unique<NloptSolver>(nb, max_rows(p), o.solver));
    arm_u_.emplace_back(nb, 0.0);
    arm_lower_.emplace_back(nb, -HUGE_VAL);
    arm_upper_.emplace_back(nb, HUGE_VAL);
  }
}

VPC_INLINE SolveAttempt StepSolver::solve(VecX& x, bool warm, RouteHint hint, StepBudget& budget) {
  SolveAttempt att;
  const bool box = o_.strategy.screening && o_.strategy.screening->box && warm;
  const MatX* P = nullptr;
  try {
    if (o_.strategy.precondition) {
      P = &pre_.compute(p_, x, o_.strategy.precondition->regularization,
                        o_.strategy.precondition->damping);
    }
    start(x, P, -1, box);
    if (ws_.box_rows_left_out() > 0) ++counters_.box_screened_solves;
  } catch (const std::exception& e) {
    att.outcome.status = SolverStatus::CallbackError;
    att.outcome.message = e.what();
    return att;
  }
  int evaluations = 0;
  if (splittable()) {
    const bool near = ws_.coupling_selected() || (warm && hint.coupled);
    if (!near) {
      const SolveAttempt split = solve_split(x, P, budget);
      if (split.route == SolveRoute::Apart) return split;
      evaluations = split.outcome.evaluations;
      try {  // the in-turn or whole solve, from the same start and its own selection
        start(x, P, -1, box);
      } catch (const std::exception& e) {
        att.outcome.status = SolverStatus::CallbackError;
        att.outcome.message = e.what();
        return att;
      }
    }
    // Before its first run, the whole problem's solver keeps back the arms' iteration scaled
    // to its size (whole_guess_s()), the first run included; a guess too long for the time
    // left delays that run by a few steps (NloptSolver::skip()), it never decides the route.
    if (!(whole_.iteration_s() > 0)) {
      whole_.assume_iteration(whole_guess_s(), static_cast<unsigned>(view_.rows()));
    }
    const bool whole = in_turn() && warm && hint.stalled;
    if (in_turn() && !whole) {
      att = solve_in_turn(x, P, budget);
      att.outcome.evaluations += evaluations;
      return att;
    }
    if (near && warm) ++counters_.coupled_holds;
  }
  if (P != nullptr) {
    std::fill(u_.begin(), u_.end(), 0.0);
  } else {
    std::copy(x.data(), x.data() + x.size(), u_.begin());
  }
  const bool rows = P != nullptr;  // preconditioned: the box is rows, the bounds are free
  att.outcome =
      solve_rounds(whole_, u_, x, rows ? free_lower_ : p_.lower_bounds(),
                   rows ? free_upper_ : p_.upper_bounds(), budget.deadline, budget.evaluations);
  att.outcome.evaluations += evaluations;
  return att;
}

VPC_INLINE double StepSolver::whole_guess_s() const {
  double guess = 0.0;
  for (Index a = 0; a < p_.arms(); ++a) {
    const double ratio =
        static_cast<double>(p_.variables()) / static_cast<double>(p_.arm_variables(a));
    guess =
        std::max(guess, arms_[static_cast<std::size_t>(a)]->iteration_s() * ratio * ratio * ratio);
  }
  return guess;
}

VPC_INLINE void StepSolver::start(const Eigen::Ref<const VecX>& x,
                                  const MatX* P,
                                  Index arm,
                                  bool box) {
  view_.reset(x, P, arm);
  if (o_.strategy.screening) {
    ws_.select_near_active(p_.evaluate(x, false), x, o_.strategy.screening->margin, box);
  } else {
    ws_.select_all();
  }
}

VPC_INLINE SolveAttempt StepSolver::solve_split(VecX& x, const MatX* P, StepBudget& budget) {
  SolveAttempt att;
  att.outcome.status = SolverStatus::Converged;
  joined_ = x;
  bool broken = false;
  for (Index a = 0; a < p_.arms() && !broken; ++a) {
    const SolverOutcome o = solve_arm(x, P, a, false, budget);
    const Index off = p_.x_offset(a), nb = p_.arm_variables(a);
    joined_.segment(off, nb) = arm_x_.segment(off, nb);
    merge(o, att.outcome);
    broken = is_broken(o.status);
  }
  view_.reset(x, P, -1);
  if (broken) return att;
  bool violated = true;
  try {
    const Evaluation& e = p_.evaluate(joined_, false);
    violated = false;
    for (Index r = 0; r < p_.rows() && !violated; ++r) {
      violated = p_.row(r).arm < 0 && !(e.c(r) <= o_.feasibility_tolerance);
    }
  } catch (const std::exception&) {
    violated = true;  // the whole solve meets the error again and reports it
  }
  if (violated) {
    ++counters_.separated_fallbacks;
    return att;
  }
  x = joined_;
  att.route = SolveRoute::Apart;
  ++counters_.separated_solves;
  return att;
}

VPC_INLINE SolveAttempt StepSolver::solve_in_turn(VecX& x, const MatX* P, StepBudget& budget) {
  SolveAttempt att;
  att.route = SolveRoute::InTurn;
  att.outcome.status = SolverStatus::Converged;
  for (Index a = 0; a < p_.arms(); ++a) {
    const SolverOutcome o = solve_arm(x, P, a, true, budget);
    const Index off = p_.x_offset(a), nb = p_.arm_variables(a);
    x.segment(off, nb) = arm_x_.segment(off, nb);
    merge(o, att.outcome);
    if (is_broken(o.status)) break;
  }
  view_.reset(x, P, -1);
  ++counters_.in_turn_solves;
  return att;
}

VPC_INLINE SolverOutcome
StepSolver::solve_arm(const VecX& x, const MatX* P, Index a, bool coupling, StepBudget& b) {
  const std::size_t k = static_cast<std::size_t>(a);
  view_.reset(x, P, a, coupling);
  std::fill(arm_u_[k].begin(), arm_u_[k].end(), 0.0);
  arm_x_ = x;
  const long left = static_cast<long>(p_.arms() - a);
  long share = b.evaluations / left + (b.evaluations % left != 0 ? 1 : 0);
  const long before = share;
  const SolverOutcome o =
      solve_rounds(*arms_[k], arm_u_[k], arm_x_, arm_lower_[k], arm_upper_[k],
                   b.deadline.in(b.deadline.left() / static_cast<double>(left)), share);
  b.evaluations -= before - share;
  return o;
}

VPC_INLINE void StepSolver::merge(const SolverOutcome& o, SolverOutcome& into) {
  into.evaluations += o.evaluations;
  into.f += o.f;
  if (severity(o.status) > severity(into.status)) {
    into.status = o.status;
    into.nlopt_code = o.nlopt_code;
    into.message = o.message;
  }
}

VPC_INLINE int StepSolver::severity(SolverStatus s) {
  if (is_broken(s)) return 5;
  switch (s) {
    case SolverStatus::MaxTime:
      return 4;
    case SolverStatus::MaxEvaluations:
      return 3;
    case SolverStatus::Failure:
      return 2;
    case SolverStatus::RoundoffLimited:
      return 1;
    default:
      return 0;
  }
}

VPC_INLINE SolverOutcome StepSolver::solve_rounds(NloptSolver& solver,
                                                  std::vector<double>& u,
                                                  VecX& x,
                                                  const std::vector<double>& lower,
                                                  const std::vector<double>& upper,
                                                  const Deadline& deadline,
                                                  long& evaluations_left) {
  SolverOutcome out;
  int evaluations = 0;
  for (int round = 0;; ++round) {
    const long cap = std::min<long>(evaluations_left, std::numeric_limits<int>::max());
    out = solver.solve(view_, u, lower, upper, deadline, static_cast<int>(cap));
    evaluations += out.evaluations;
    evaluations_left -= out.evaluations;
    view_.to_x(u.data(), xv_);
    if (!xv_.allFinite()) break;
    x = xv_;
    make_admissible(p_, x);
    if (!o_.strategy.screening || is_broken(out.status) || round + 1 >= kScreeningRounds ||
        evaluations_left < 1 || deadline.left() <= kMinSolveLeftS) {
      break;
    }
    const double margin = o_.strategy.screening->margin;
    Index added = 0;
    try {
      // The point solves the whole problem unless a row left out is violated or the guard
      // aggregating them bound it (then the rows near active join and it solves again).
      const Evaluation& e = p_.evaluate(xv_, false);
      const bool guard_bound = ws_.guard(e, nullptr) > -std::max(kGuardSlack * margin, 1e-6);
      if (!guard_bound && !ws_.dropped_violated(e, xv_, o_.feasibility_tolerance)) break;
      added = ws_.add_near_active(e, xv_, margin);
    } catch (const std::exception&) {
      break;  // the step's re-check reports it
    }
    if (added == 0) break;
    ++counters_.screening_resolves;
  }
  out.evaluations = evaluations;
  return out;
}

VPC_INLINE bool coupling_near_active(const VpcProblem& p, const Evaluation& e, double margin) {
  for (Index r = 0; r < p.rows(); ++r) {
    if (p.row(r).arm < 0 && !(p.row(r).scale * e.c(r) < -margin)) return true;
  }
  return false;
}

}  // namespace vpc::detail
