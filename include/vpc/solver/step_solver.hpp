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

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/admissible.hpp>
#include <vpc/solver/nlopt_solver.hpp>
#include <vpc/solver/preconditioner.hpp>
#include <vpc/solver/solver_view.hpp>
#include <vpc/solver/step_clock.hpp>
#include <vpc/solver/strategy.hpp>
#include <vpc/solver/working_set.hpp>

namespace vpc {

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
VPC_INLINE bool coupling_near_active(const VpcProblem& p, const Evaluation& e, double margin);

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

/// What the step solver takes of the controller's options (ControllerOptions): the levers, the
/// NLopt settings of each run, and the violation the re-check accepts.
struct StepSolverOptions {
  SolverStrategy strategy;              ///< ControllerOptions::strategy.
  SolverOptions solver;                 ///< ControllerOptions::solver.
  double feasibility_tolerance = 1e-6;  ///< ControllerOptions::feasibility_tolerance.
};

/// @brief Runs the strategy's solves. State: the solvers (one for the whole problem, one per arm
/// when the arms may be split), the working set, preconditioner and view, work space, the
/// options it was built with and the counters. With two arms or more the route is: Apart while
/// no arm-arm row is near active; else, or where the joined point breaks one, InTurn
/// (ArmSplit::InTurn) unless the last plan stalled; else Whole. The route never depends on the
/// time: a step cut by its deadline does not judge the stall (VpcController keeps the last uncut
/// step's verdict and cost), so it leaves the next step's route as it would have been.
///
/// Invariant: `p` outlives the solver and stays at its address (VpcController holds it on the
/// heap). The view keeps a reference to the working set beside it, so a StepSolver is neither
/// copied nor moved.
class StepSolver {
 public:
  StepSolver(VpcProblem& p, const StepSolverOptions& o);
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
  SolveAttempt solve(VecX& x, bool warm, RouteHint hint, StepBudget& budget);

 private:
  static constexpr int kScreeningRounds = 3;
  static constexpr double kGuardSlack = 0.1;  // guard within 10 % of the margin (or 1e-6): binds

  // One iteration of the whole problem estimated from the arms' solvers: the longest of their
  // measured iterations scaled by the cube of the variables (SLSQP's dense algebra); 0 before
  // any has one.
  double whole_guess_s() const;

  static unsigned max_rows(const VpcProblem& p) {
    return static_cast<unsigned>(p.rows() + 2 * p.variables() + 1);
  }

  // The view from x (P, arm) and its working set: every row, or the screened rows at x.
  void start(const Eigen::Ref<const VecX>& x, const MatX* P, Index arm, bool box);

  // Each arm alone (its block of P, its own rows) from x, each with an equal share of the time
  // left; then the arms' points joined and the arm-arm rows checked there. Where none is violated
  // (beyond the feasibility tolerance) the joined point meets every row, and where the arms'
  // solves converged with no arm-arm row active it solves the whole problem (the multipliers of
  // the arm-arm rows are zero): x becomes it. Otherwise x is untouched. Each arm's SLSQP runs in
  // dof * Nc variables instead of the whole problem's, and its dense algebra costs about the cube.
  SolveAttempt solve_split(VecX& x, const MatX* P, StepBudget& budget);

  // The arms one after the other from x (block Gauss-Seidel), each with an equal share of the
  // time left: arm a on its block of P, its own rows and the arm-arm rows, the other arms held
  // at their latest inputs; x takes each arm's point. Every solve meets the arm-arm rows against
  // the others' latest inputs, so the joined point meets every row (to the solver's tolerance;
  // the step re-checks it). Where the arms press against each other each may be unable to
  // progress alone; the controller then solves the whole problem (RouteHint::stalled).
  SolveAttempt solve_in_turn(VecX& x, const MatX* P, StepBudget& budget);

  // Arm a alone from x, as arm a of the arms solved one after the other: its block of P, its own
  // rows (the selection kept, restricted to arm a) and, with `coupling`, the arm-arm rows against
  // the other arms' inputs in x; an equal share of the time and of the evaluations left among it
  // and the arms after it (what it leaves goes to them). Its point goes to arm_x_ (x outside arm
  // a's inputs).
  SolverOutcome solve_arm(const VecX& x, const MatX* P, Index a, bool coupling, StepBudget& b);

  // Adds one arm's run to the outcome of a split solve, which reports the worst status.
  static void merge(const SolverOutcome& o, SolverOutcome& into);

  // Which of two arms' outcomes the joined solve reports: the worse one.
  static int severity(SolverStatus s);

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
                             long& evaluations_left);

  VpcProblem& p_;
  StepSolverOptions o_;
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

#ifndef VPC_COMPILED
#include <vpc/solver/step_solver.hxx>
#endif
