/// @file
/// @brief One solve of a step's problem from a start point, within the step's budget (a count of
/// evaluations and a deadline), with the controller's strategy (internal): preconditioning, row
/// screening with its re-solve rounds, and the arms solved one by one while apart.
#pragma once

#include <algorithm>
#include <exception>
#include <limits>
#include <memory>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/control/nlopt_solver.hpp>
#include <vpc/control/step_clock.hpp>
#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/types.hpp>
#include <vpc/detail/admissible.hpp>
#include <vpc/detail/preconditioner.hpp>
#include <vpc/detail/solver_view.hpp>
#include <vpc/detail/working_set.hpp>

namespace vpc {

/// How often each lever of the strategy acted, since the controller was built.
struct StrategyCounters {
  long screening_resolves = 0;    ///< solves run again because a row left out was violated.
  long box_screened_solves = 0;   ///< solves that started with box rows left out.
  long unshifted_starts = 0;      ///< steps that started from the previous plan unshifted.
  long separated_solves = 0;      ///< solves done arm by arm and accepted.
  long separated_fallbacks = 0;   ///< arm-by-arm solves whose joined point broke an arm-arm row.
  long in_turn_solves = 0;        ///< solves done arm after arm with the arm-arm rows
                                  ///< (ArmSplit::InTurn).
  long coupled_holds = 0;         ///< whole solves without the arm-by-arm attempt (a coupled
                                  ///< solution near an arm-arm row at the step before, or, with
                                  ///< ArmSplit::InTurn, a stalled plan near one).
  long resolved_rate_starts = 0;  ///< arms started cold from the resolved-rate command.
  long stalls = 0;                ///< stalls detected (StepResult::stuck set after a step that
                                  ///< had not it).
  long escape_steps = 0;          ///< steps solved with the stall escape on.
};

namespace detail {

/// @brief What a step may still spend on its solves: its deadline, on the controller's clock,
/// and the objective evaluations left of its budget (ControllerOptions::max_step_evaluations).
/// Each NLopt run takes its share of both and gives back what it did not use.
struct StepBudget {
  Deadline deadline;
  long evaluations = std::numeric_limits<long>::max();
};

/// Whether an NLopt outcome means the solver could not run at all (its point is meaningless).
inline bool is_broken(SolverStatus s) {
  return s == SolverStatus::CallbackError || s == SolverStatus::InvalidArguments ||
         s == SolverStatus::OutOfMemory;
}

/// Whether an arm-arm row is within `margin` of active (scaled value >= -margin) in e.
inline bool coupling_near_active(const VpcProblem& p, const Evaluation& e, double margin) {
  for (Index r = 0; r < p.rows(); ++r) {
    if (p.row(r).arm < 0 && !(p.row(r).scale * e.c(r) < -margin)) return true;
  }
  return false;
}

/// Whether one arm's share of the cost in e is below kInTurnIdleShare times another's.
inline bool one_arm_idle(const Evaluation& e) {
  return e.arm_cost.size() > 1 && e.arm_cost.minCoeff() < kInTurnIdleShare * e.arm_cost.maxCoeff();
}

/// How a solve reached its point.
enum class SolveRoute {
  Whole,   ///< one solve over every arm.
  Apart,   ///< each arm alone on its own rows, the joined point accepted.
  InTurn,  ///< the arms one after the other, each with the arm-arm rows.
};

/// What one solve returned: the outcome of its runs (the worst status, every evaluation) and its
/// route.
struct SolveAttempt {
  SolverOutcome outcome;
  SolveRoute route = SolveRoute::Whole;
};

/// What the last step leaves the next one's choice of route (VpcController's state).
struct RouteHint {
  bool coupled = false;  ///< the last plan ended with an arm-arm row near active (no Apart).
  bool stalled = false;  ///< its cost fell by less than kInTurnMinDecrease, or it was coupled
                         ///< with one arm idle (one_arm_idle): no InTurn.
};

/// @brief Runs the strategy's solves. State: the solvers (one for the whole problem, one per arm
/// when the arms may be split), the working set, preconditioner and view, work space, the
/// options it was built with and the counters. With two arms or more the route is: Apart while
/// no arm-arm row is near active; else, or where the joined point breaks one, InTurn
/// (ArmSplit::InTurn) unless the last plan stalled; else Whole. The route never depends on the
/// time: a step cut by its deadline leaves the next step's route as it would have been.
///
/// Invariant: `p` outlives the solver and stays at its address (VpcController holds it on the
/// heap). The view keeps a reference to the working set beside it, so a StepSolver is neither
/// copied nor moved.
class StepSolver {
 public:
  StepSolver(VpcProblem& p, const ControllerOptions& o)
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
  StepSolver(const StepSolver&) = delete;
  StepSolver& operator=(const StepSolver&) = delete;
  StepSolver(StepSolver&&) = delete;
  StepSolver& operator=(StepSolver&&) = delete;

  /// How often each lever acted.
  StrategyCounters& counters() { return counters_; }
  const StrategyCounters& counters() const { return counters_; }

  /// Whether solves may split the arms (ArmSplit other than Never, and two arms or more).
  bool splittable() const { return o_.strategy.arms != ArmSplit::Never && p_.arms() > 1; }
  /// Whether they may take turns near an arm-arm row (ArmSplit::InTurn, two arms or more).
  bool in_turn() const { return o_.strategy.arms == ArmSplit::InTurn && p_.arms() > 1; }

  /// @brief Solves from x, which becomes the solver's point (made admissible, detail/
  /// admissible.hpp), or stays the start if no run produced a finite point, within `budget`
  /// (its evaluations are spent). `warm`: x is a previous plan (box rows may be left out), and
  /// then `hint` says what its step found: a plan near an arm-arm row makes no Apart attempt, a
  /// stalled one no InTurn solve. Never throws.
  SolveAttempt solve(VecX& x, bool warm, RouteHint hint, StepBudget& budget) {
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

 private:
  static constexpr int kScreeningRounds = 3;
  static constexpr double kGuardSlack = 0.1;  // guard within 10 % of the margin (or 1e-6): binds
  static constexpr double kMinRunS = 1e-4;    // no screening round with less time left

  // One iteration of the whole problem estimated from the arms' solvers: the longest of their
  // measured iterations scaled by the cube of the variables (SLSQP's dense algebra); 0 before
  // any has one.
  double whole_guess_s() const {
    double guess = 0.0;
    for (Index a = 0; a < p_.arms(); ++a) {
      const double ratio =
          static_cast<double>(p_.variables()) / static_cast<double>(p_.arm_variables(a));
      guess = std::max(guess,
                       arms_[static_cast<std::size_t>(a)]->iteration_s() * ratio * ratio * ratio);
    }
    return guess;
  }

  static unsigned max_rows(const VpcProblem& p) {
    return static_cast<unsigned>(p.rows() + 2 * p.variables() + 1);
  }

  // The view from x (P, arm) and its working set: every row, or the screened rows at x.
  void start(const Eigen::Ref<const VecX>& x, const MatX* P, Index arm, bool box) {
    view_.reset(x, P, arm);
    if (o_.strategy.screening) {
      ws_.select_near_active(p_.evaluate(x, false), x, o_.strategy.screening->margin, box);
    } else {
      ws_.select_all();
    }
  }

  // Each arm alone (its block of P, its own rows) from x, each with an equal share of the time
  // left; then the arms' points joined and the arm-arm rows checked there. Where none is violated
  // (beyond the feasibility tolerance) the joined point meets every row, and where the arms'
  // solves converged with no arm-arm row active it solves the whole problem (the multipliers of
  // the arm-arm rows are zero): x becomes it. Otherwise x is untouched. Each arm's SLSQP runs in
  // dof * Nc variables instead of the whole problem's, and its dense algebra costs about the cube.
  SolveAttempt solve_split(VecX& x, const MatX* P, StepBudget& budget) {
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

  // The arms one after the other from x (block Gauss-Seidel), each with an equal share of the
  // time left: arm a on its block of P, its own rows and the arm-arm rows, the other arms held
  // at their latest inputs; x takes each arm's point. Every solve meets the arm-arm rows against
  // the others' latest inputs, so the joined point meets every row (to the solver's tolerance;
  // the step re-checks it). Where the arms press against each other each may be unable to
  // progress alone; the controller then solves the whole problem (RouteHint::stalled).
  SolveAttempt solve_in_turn(VecX& x, const MatX* P, StepBudget& budget) {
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

  // Arm a alone from x, as arm a of the arms solved one after the other: its block of P, its own
  // rows (the selection kept, restricted to arm a) and, with `coupling`, the arm-arm rows against
  // the other arms' inputs in x; an equal share of the time and of the evaluations left among it
  // and the arms after it (what it leaves goes to them). Its point goes to arm_x_ (x outside arm
  // a's inputs).
  SolverOutcome solve_arm(const VecX& x, const MatX* P, Index a, bool coupling, StepBudget& b) {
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

  // Adds one arm's run to the outcome of a split solve, which reports the worst status.
  static void merge(const SolverOutcome& o, SolverOutcome& into) {
    into.evaluations += o.evaluations;
    into.f += o.f;
    if (severity(o.status) > severity(into.status)) {
      into.status = o.status;
      into.nlopt_code = o.nlopt_code;
      into.message = o.message;
    }
  }

  // Which of two arms' outcomes the joined solve reports: the worse one.
  static int severity(SolverStatus s) {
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

  // NLopt from u with the view's selection, then the rounds of screening: the point, admissible,
  // is written to x after each run; a row left out and found violated, or the guard found
  // binding, brings the rows near active into the selection and NLopt runs again from u. Every
  // run spends from `evaluations`, and none starts without one left.
  SolverOutcome solve_rounds(NloptSolver& solver,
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
          evaluations_left < 1 || deadline.left() <= kMinRunS) {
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

  VpcProblem& p_;
  ControllerOptions o_;
  StrategyCounters counters_;
  WorkingSet ws_;
  Preconditioner pre_;
  SolverView view_;
  NloptSolver whole_;
  std::vector<double> u_, free_lower_, free_upper_;
  VecX xv_, joined_, arm_x_;  // the solver's raw point; the arms' joined point; one arm's point
  std::vector<std::unique_ptr<NloptSolver>> arms_;
  std::vector<std::vector<double>> arm_u_, arm_lower_, arm_upper_;
};

}  // namespace detail
}  // namespace vpc
