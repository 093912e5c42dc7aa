/// @file
/// @brief Controller options and the check of a step's command shared by the controller tests
/// (tests/control/test_controller_*.cpp): evaluation caps with a deadline no step comes near, so
/// that a step takes the same path on any machine.
#pragma once

#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

namespace vpc::test {

/// The default strategy with an evaluation cap and a deadline no step comes near, so that a step
/// takes the same path on any machine.
inline ControllerOptions screened_options(int evaluations) {
  ControllerOptions co;
  co.max_time_s = 30.0;
  co.solver.max_evaluations = evaluations;
  return co;
}

/// screened_options(evaluations) with every row given to the solver and the arms solved together.
inline ControllerOptions capped(int evaluations) {
  ControllerOptions co = screened_options(evaluations);
  co.strategy.screening.reset();
  co.strategy.arms = ArmSplit::Never;
  return co;
}

/// The cost of the §5.2-5.5 files: the defaults, with the input terms.
inline VpcOptions rate_options() { return VpcOptions{}; }

/// The command is safe: within the first-step bound and, if it comes from a plan, re-checked
/// feasible by the controller (max_violation within tolerance) or zero.
inline void expect_safe_command(const StepResult& r, const VpcOptions& o) {
  for (const VecX& dq : r.command) {
    ASSERT_TRUE(dq.allFinite());
    EXPECT_LE(dq.cwiseAbs().maxCoeff(), o.velocity_bound_first + 1e-12);
    if (r.source == CommandSource::Zero) {
      EXPECT_EQ(dq.norm(), 0.0);
    }
  }
  if (r.source == CommandSource::Solution) {
    EXPECT_LE(r.max_violation, 1e-6);
  }
}

}  // namespace vpc::test
