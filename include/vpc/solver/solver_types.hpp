/// @file
/// @brief The solver's options, statuses and outcome, without NLopt: what the controller's options
/// and StepResult need. The NLopt adapter that uses them is solver/nlopt_solver.hpp.
#pragma once

#include <string>

#include <vpc/core/compiled.hpp>

namespace vpc {

/// Outcome of one NLopt run, one enumerator per family of NLopt return codes.
enum class SolverStatus {
  Converged,  ///< NLOPT_SUCCESS, FTOL/XTOL/STOPVAL reached: a local optimum (check feasibility).
  MaxEvaluations,    ///< NLOPT_MAXEVAL_REACHED: the evaluation cap stopped the run.
  MaxTime,           ///< the time budget stopped the run (its clock passed the run's end).
  RoundoffLimited,   ///< NLOPT_ROUNDOFF_LIMITED: no further progress in floating point; SLSQP
                     ///< gives it for singular subproblems, e.g. incompatible linearised
                     ///< constraints.
  CallbackError,     ///< a callback threw or produced a non-finite value; the run was stopped.
  InvalidArguments,  ///< NLOPT_INVALID_ARGS (e.g. x0 outside the bounds, reversed bounds).
  OutOfMemory,       ///< NLOPT_OUT_OF_MEMORY.
  Failure,           ///< NLOPT_FAILURE or NLOPT_FORCED_STOP without a callback error.
};

/// Human-readable name of a SolverStatus.
VPC_INLINE const char* to_string(SolverStatus s);

/// The gradient-based NLopt algorithms that accept inequality constraints.
enum class SolverAlgorithm {
  Slsqp,  ///< NLOPT_LD_SLSQP, sequential quadratic programming (the paper's, the default).
  Mma,    ///< NLOPT_LD_MMA, the method of moving asymptotes.
  Ccsaq,  ///< NLOPT_LD_CCSAQ, conservative convex separable approximations.
};

/// The algorithm's name as NLopt writes it ("LD_SLSQP", ...).
VPC_INLINE const char* to_string(SolverAlgorithm a);

/// Options of one NLopt run. Tolerances are on the problem's own (scaled) quantities; the time
/// budget of a run and a lower cap on its evaluations are arguments of NloptSolver::solve().
struct SolverOptions {
  SolverAlgorithm algorithm = SolverAlgorithm::Slsqp;  ///< the NLopt algorithm.
  int max_evaluations = 60;            ///< cap on objective evaluations of a run (> 0).
  double ftol_rel = 1e-6;              ///< relative tolerance on f.
  double ftol_abs = 1e-14;             ///< absolute tolerance on f.
  double xtol_rel = 1e-6;              ///< relative tolerance on x.
  double xtol_abs = 0.0;               ///< absolute tolerance on every x_i (0: off).
  double constraint_tolerance = 1e-9;  ///< NLopt tolerance on each scaled row.
};

/// What one run returned.
struct SolverOutcome {
  SolverStatus status = SolverStatus::Failure;  ///< mapped return code.
  int nlopt_code = 0;                           ///< raw nlopt_result.
  double f = 0.0;                               ///< objective at the returned x (as NLopt saw it).
  int evaluations = 0;                          ///< objective evaluations of this run.
  double time_s = 0.0;                          ///< wall time of the run.
  std::string message;                          ///< callback error text, if any.
};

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

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/solver/solver_types.hxx>
#endif
