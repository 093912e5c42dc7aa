/// @file
/// @brief The definitions of <vpc/solver/step_result.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/step_result.hpp>

namespace vpc {

VPC_INLINE const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Solved:
      return "solved";
    case StepStatus::TerminalInfeasible:
      return "terminal infeasible";
    case StepStatus::TimeBudgetHit:
      return "time budget hit";
    case StepStatus::Infeasible:
      return "infeasible";
    case StepStatus::InvalidInput:
      return "invalid input";
    case StepStatus::StateInfeasible:
      return "state infeasible";
    case StepStatus::SolverFailure:
      return "solver failure";
    case StepStatus::TargetLost:
      return "target lost";
  }
  return "unknown";
}

VPC_INLINE const char* to_string(CommandSource s) {
  switch (s) {
    case CommandSource::Solution:
      return "solution";
    case CommandSource::PreviousPlan:
      return "previous plan";
    case CommandSource::Zero:
      return "zero";
  }
  return "unknown";
}

}  // namespace vpc
