/// @file
/// @brief The definitions of <vpc/solver/solver_types.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/solver_types.hpp>

namespace vpc {

VPC_INLINE const char* to_string(SolverStatus s) {
  switch (s) {
    case SolverStatus::Converged:
      return "converged";
    case SolverStatus::MaxEvaluations:
      return "evaluation cap reached";
    case SolverStatus::MaxTime:
      return "time budget reached";
    case SolverStatus::RoundoffLimited:
      return "roundoff limited";
    case SolverStatus::CallbackError:
      return "callback error";
    case SolverStatus::InvalidArguments:
      return "invalid arguments";
    case SolverStatus::OutOfMemory:
      return "out of memory";
    case SolverStatus::Failure:
      return "solver failure";
  }
  return "unknown";
}

VPC_INLINE const char* to_string(SolverAlgorithm a) {
  switch (a) {
    case SolverAlgorithm::Mma:
      return "LD_MMA";
    case SolverAlgorithm::Ccsaq:
      return "LD_CCSAQ";
    case SolverAlgorithm::Slsqp:
      break;
  }
  return "LD_SLSQP";
}

}  // namespace vpc
