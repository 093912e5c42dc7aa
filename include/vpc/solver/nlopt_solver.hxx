/// @file
/// @brief The definitions of <vpc/solver/nlopt_solver.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/nlopt_solver.hpp>

namespace vpc {

VPC_INLINE NloptSolver::NloptSolver(unsigned n, unsigned m, const SolverOptions& options)
    : n_(n), m_(m), iteration_(n) {
  VPC_CHECK(n > 0, "NloptSolver", "number of variables: expected > 0, got 0");
  VPC_CHECK(options.max_evaluations > 0, "NloptSolver",
            "max_evaluations = " + std::to_string(options.max_evaluations) + "; expected > 0");
  opt_ = nlopt_create(to_nlopt(options.algorithm), n);
  VPC_CHECK(opt_ != nullptr, "NloptSolver", "nlopt_create failed for this algorithm");
  options_ = options;
  tol_.assign(m, options.constraint_tolerance);
  lower_.assign(n, -HUGE_VAL);
  upper_.assign(n, HUGE_VAL);
}

VPC_INLINE nlopt_result NloptSolver::configure(const std::vector<double>& lower,
                                               const std::vector<double>& upper,
                                               int max_evaluations) {
  nlopt_result rc = NLOPT_SUCCESS;
  auto chain = [&rc](nlopt_result r) {
    if (rc > 0) rc = r;
  };
  chain(nlopt_set_lower_bounds(opt_, lower.data()));
  chain(nlopt_set_upper_bounds(opt_, upper.data()));
  chain(nlopt_set_maxtime(opt_, 0.0));
  chain(nlopt_set_maxeval(opt_, max_evaluations));
  chain(nlopt_set_ftol_rel(opt_, options_.ftol_rel));
  chain(nlopt_set_ftol_abs(opt_, options_.ftol_abs));
  chain(nlopt_set_xtol_rel(opt_, options_.xtol_rel));
  chain(nlopt_set_xtol_abs1(opt_, options_.xtol_abs));
  return rc;
}

VPC_INLINE SolverStatus NloptSolver::map(nlopt_result rc, bool callback_error) {
  if (callback_error) return SolverStatus::CallbackError;
  switch (rc) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      return SolverStatus::Converged;
    case NLOPT_MAXEVAL_REACHED:
      return SolverStatus::MaxEvaluations;
    case NLOPT_MAXTIME_REACHED:
      return SolverStatus::MaxTime;
    case NLOPT_ROUNDOFF_LIMITED:
      return SolverStatus::RoundoffLimited;
    case NLOPT_INVALID_ARGS:
      return SolverStatus::InvalidArguments;
    case NLOPT_OUT_OF_MEMORY:
      return SolverStatus::OutOfMemory;
    default:  // NLOPT_FAILURE, NLOPT_FORCED_STOP
      return SolverStatus::Failure;
  }
}

VPC_INLINE nlopt_algorithm to_nlopt(SolverAlgorithm a) {
  switch (a) {
    case SolverAlgorithm::Mma:
      return NLOPT_LD_MMA;
    case SolverAlgorithm::Ccsaq:
      return NLOPT_LD_CCSAQ;
    case SolverAlgorithm::Slsqp:
      break;
  }
  return NLOPT_LD_SLSQP;
}

}  // namespace vpc
