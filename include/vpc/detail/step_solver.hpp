/// @file
/// @brief One solve of a step's problem from a start point, under a deadline, with the
/// controller's strategy (internal): preconditioning, row screening with its re-solve rounds,
/// and the arms solved one by one while apart.
#pragma once

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/control/nlopt_solver.hpp>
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
  long coupled_holds = 0;         ///< whole solves without the arm-by-arm attempt (a coupled
                                  ///< solution near an arm-arm row at the step before).
  long resolved_rate_starts = 0;  ///< arms started cold from the resolved-rate command.
};

namespace detail {

using Clock = std::chrono::steady_clock;

/// Seconds from now to t (negative once past).
inline double seconds_until(Clock::time_point t) {
  return std::chrono::duration<double>(t - Clock::now()).count();
}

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

/// What one solve returned: the outcome of its runs (the worst status, every evaluation) and
/// whether its point is the joined point of the arms' own solves.
struct SolveAttempt {
  SolverOutcome outcome;
  bool separated = false;
};

/// @brief Runs the strategy's solves. State: the solvers (one for the whole problem, one per arm
/// when the arms may be split), the working set, preconditioner and view, work space, counters.
class StepSolver {
 public:
  StepSolver(VpcProblem& p, const ControllerOptions& o, StrategyCounters& counters)
      : p_(p),
        o_(o),
        counters_(counters),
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

  /// Whether solves may split the arms (ArmSplit::WhileApart and two arms or more).
  bool splittable() const { return o_.strategy.arms == ArmSplit::WhileApart && p_.arms() > 1; }

  /// @brief Solves from x, which becomes the solver's point (made admissible, detail/
  /// admissible.hpp), or stays the start if no run produced a finite point. `warm`: x is a
  /// previous plan (box rows may be left out); `hold_coupled`: solve the whole problem without
  /// the arm-by-arm attempt. Never throws.
  SolveAttempt solve(VecX& x, bool warm, bool hold_coupled, Clock::time_point deadline) {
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
    if (splittable() && !ws_.coupling_selected()) {
      if (warm && hold_coupled) {
        ++counters_.coupled_holds;
      } else {
        const SolveAttempt split = solve_split(x, P, deadline);
        if (split.separated) return split;
        evaluations = split.outcome.evaluations;
        try {  // the whole problem, from the same start and its own selection
          start(x, P, -1, box);
        } catch (const std::exception& e) {
          att.outcome.status = SolverStatus::CallbackError;
          att.outcome.message = e.what();
          return att;
        }
      }
    }
    if (P != nullptr) {
      std::fill(u_.begin(), u_.end(), 0.0);
    } else {
      std::copy(x.data(), x.data() + x.size(), u_.begin());
    }
    const bool rows = P != nullptr;  // preconditioned: the box is rows, the bounds are free
    att.outcome = solve_rounds(whole_, u_, x, rows ? free_lower_ : p_.lower_bounds(),
                               rows ? free_upper_ : p_.upper_bounds(), deadline);
    att.outcome.evaluations += evaluations;
    return att;
  }

 private:
  static constexpr int kScreeningRounds = 3;
  static constexpr double kGuardSlack = 0.1;  // guard within 10 % of the margin (or 1e-6): binds
  static constexpr double kMinRunS = 1e-4;    // no screening round with less time left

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
  SolveAttempt solve_split(VecX& x, const MatX* P, Clock::time_point deadline) {
    SolveAttempt att;
    att.outcome.status = SolverStatus::Converged;
    joined_ = x;
    bool broken = false;
    for (Index a = 0; a < p_.arms() && !broken; ++a) {
      const std::size_t k = static_cast<std::size_t>(a);
      view_.reset(x, P, a);  // keeps the selection, restricted to arm a
      std::fill(arm_u_[k].begin(), arm_u_[k].end(), 0.0);
      arm_x_ = x;
      const double share = seconds_until(deadline) / static_cast<double>(p_.arms() - a);
      const auto arm_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(share));
      const SolverOutcome o =
          solve_rounds(*arms_[k], arm_u_[k], arm_x_, arm_lower_[k], arm_upper_[k], arm_deadline);
      const Index off = p_.x_offset(a), nb = p_.arm_variables(a);
      joined_.segment(off, nb) = arm_x_.segment(off, nb);
      att.outcome.evaluations += o.evaluations;
      att.outcome.f += o.f;
      if (severity(o.status) > severity(att.outcome.status)) {
        att.outcome.status = o.status;
        att.outcome.nlopt_code = o.nlopt_code;
        att.outcome.message = o.message;
      }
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
    att.separated = true;
    ++counters_.separated_solves;
    return att;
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
  // binding, brings the rows near active into the selection and NLopt runs again from u.
  SolverOutcome solve_rounds(NloptSolver& solver,
                             std::vector<double>& u,
                             VecX& x,
                             const std::vector<double>& lower,
                             const std::vector<double>& upper,
                             Clock::time_point deadline) {
    SolverOutcome out;
    int evaluations = 0;
    for (int round = 0;; ++round) {
      out = solver.solve(view_, u, lower, upper, seconds_until(deadline));
      evaluations += out.evaluations;
      view_.to_x(u.data(), xv_);
      if (!xv_.allFinite()) break;
      x = xv_;
      make_admissible(p_, x);
      if (!o_.strategy.screening || is_broken(out.status) || round + 1 >= kScreeningRounds ||
          seconds_until(deadline) <= kMinRunS) {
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
  const ControllerOptions& o_;
  StrategyCounters& counters_;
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
