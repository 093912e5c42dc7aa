/// @file
/// @brief Controller options, the check of a step's command and that of a closed loop's records,
/// shared by the controller tests (tests/control/test_controller_*.cpp): evaluation caps with a
/// deadline no step comes near, so that a step takes the same path on any machine.
#pragma once

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

namespace vpc::test {

/// The default strategy with an evaluation cap on each NLopt run and a deadline no step comes
/// near, so that a step takes the same path on any machine; the step budget is lifted, so that
/// the tests of a lever see its runs end by their own cap (tests/control/test_step_budget.cpp
/// and the loops of test_stall_escape.cpp and tests/apps/test_cut_steps.cpp run the default
/// budget), and the targets are static (no motion estimate), so that a step replayed from its
/// plan (VpcController::set_warm_start) is the loop's.
inline ControllerOptions screened_options(int evaluations) {
  ControllerOptions co;
  co.max_time_s = 30.0;
  co.max_step_evaluations = 1000000;
  co.target_motion.reset();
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

/// Every constraint of the options holds on the ground-truth records of a closed-loop run: the
/// first-input bound, the image bounds, the joint limits and d_min to the other arm and the
/// obstacles.
inline void expect_safe_loop(const ClosedLoopResult& r, const VpcOptions& o) {
  ASSERT_FALSE(r.records.empty());
  for (const LoopRecord& rec : r.records) {
    for (std::size_t a = 0; a < rec.dq.size(); ++a) {
      EXPECT_LE(rec.dq[a].cwiseAbs().maxCoeff(), o.velocity_bound_first + 1e-9) << "t=" << rec.t;
      EXPECT_GE(rec.s[a].minCoeff(), o.image_min.minCoeff()) << "t=" << rec.t;
      EXPECT_LE(rec.s[a].maxCoeff(), o.image_max.maxCoeff()) << "t=" << rec.t;
    }
    EXPECT_GE(rec.min_joint_margin, -1e-9) << "t=" << rec.t;
    EXPECT_GE(rec.min_d_arms, o.d_min - 1e-6) << "t=" << rec.t;
    EXPECT_GE(rec.min_d_obstacle, o.d_min - 1e-6) << "t=" << rec.t;
  }
}

}  // namespace vpc::test
