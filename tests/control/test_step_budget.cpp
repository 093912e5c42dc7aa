// A reproducible step budget (issue 35; ControllerOptions::max_step_evaluations): no step spends
// more evaluations than its budget, a loop ended by the budget takes the same path whatever its
// clock says, and a clock that jumps past the deadline (support/cut_clock.hpp) cuts exactly the
// step it chooses, which still ends with a safe command.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/cut_clock.hpp"
#include "support/pr2_setup.hpp"

namespace {
namespace step_budget {

using vpc::test::expect_safe_command;
using vpc::test::TwoPr2Arms;

TwoPr2Arms budget_arms() {
  return TwoPr2Arms(vpc::pr2_paper_q_star_5_3(), vpc::pr2_paper_q_init());
}

// Every step of section 5.3's first 4 s, the arms meeting at d_min, spends at most its budget,
// and the budget is what ends some of them.
TEST(StepBudget, NoStepSpendsMoreThanItsBudget) {
  TwoPr2Arms s = budget_arms();
  vpc::ControllerOptions co;
  co.max_step_evaluations = 12;
  vpc::VpcController c(s.tasks, {}, vpc::VpcOptions{}, co);
  c.set_clock(vpc::test::still_clock(), vpc::test::still_clock());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  int capped = 0;
  for (int k = 0; k < 80; ++k) {
    const vpc::StepResult r = c.step(s.measure(sim), sim.time());
    EXPECT_LE(r.evaluations, co.max_step_evaluations) << "step " << k;
    expect_safe_command(r, vpc::VpcOptions{});
    capped += r.status == vpc::StepStatus::TimeBudgetHit ? 1 : 0;
    sim.step(r.command, 0.05);
  }
  EXPECT_GT(capped, 5);
}

// A controller whose clock stands still and one whose clock runs 1 ms per read (a step of many
// reads takes much longer than on this machine, yet never reaches a deadline of 30 s) take the
// same path, bit for bit: the budget, not the clock, ends their steps.
TEST(StepBudget, ALoopEndedByItsBudgetTakesTheSamePathWhateverItsClock) {
  TwoPr2Arms s = budget_arms();
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;
  vpc::VpcController still(s.tasks, {}, vpc::VpcOptions{}, co);
  vpc::VpcController running(s.tasks, {}, vpc::VpcOptions{}, co);
  still.set_clock([] { return 0.0; });
  double t = 0.0;
  running.set_clock([&t] { return t += 1e-3; });
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  for (int k = 0; k < 100; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const auto m = s.measure(sim);
    const vpc::StepResult a = still.step(m, sim.time());
    const vpc::StepResult b = running.step(m, sim.time());
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.evaluations, b.evaluations);
    ASSERT_EQ(a.plan, b.plan);
    EXPECT_EQ(a.solve_time_s, 0.0);
    EXPECT_GT(b.solve_time_s, 0.0);  // the step's time, on its clock
    sim.step(a.command, 0.05);
  }
}

// The injected clock cuts step 10 at its second read (before any NLopt run) and step 20 in its
// solve: those two steps, and only they, are budget hits of the deadline with a safe command; the
// steps before the first cut are those of a controller whose clock never jumps.
TEST(StepBudget, AnInjectedClockCutsExactlyTheStepsItChooses) {
  TwoPr2Arms s = budget_arms();
  for (const int reads : {2, 10}) {
    SCOPED_TRACE("cut at read " + std::to_string(reads));
    vpc::test::CutClock cut(10, reads);
    vpc::VpcController c(s.tasks, {}, vpc::VpcOptions{}), twin(s.tasks, {}, vpc::VpcOptions{});
    c.set_clock(cut.clock(), vpc::test::still_clock());
    twin.set_clock(vpc::test::still_clock(), vpc::test::still_clock());
    vpc::Simulator sim(s.models, s.targets);
    sim.reset(s.q0);
    for (int k = 0; k < 30; ++k) {
      SCOPED_TRACE("step " + std::to_string(k));
      const auto m = s.measure(sim);
      const vpc::StepResult r = c.step(m, sim.time());
      cut.next_step();
      expect_safe_command(r, vpc::VpcOptions{});
      EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
      if (cut.cuts_step(k)) {
        EXPECT_EQ(r.status, vpc::StepStatus::TimeBudgetHit) << r.message;
        EXPECT_EQ(r.solver_status, vpc::SolverStatus::MaxTime);
        EXPECT_EQ(r.evaluations == 0, reads == 2);
      } else {
        EXPECT_NE(r.solver_status, vpc::SolverStatus::MaxTime);
      }
      if (k < 9) {
        const vpc::StepResult u = twin.step(m, sim.time());
        EXPECT_EQ(u.plan, r.plan);
      }
      sim.step(r.command, 0.05);
    }
    EXPECT_EQ(cut.cuts(), 3);
  }
}

}  // namespace step_budget
}  // namespace
