// The arms in turn near a row coupling them (SolverStrategy::arms = ArmSplit::InTurn, the
// default): each arm's solve keeps the arm-arm rows against the other arm's latest inputs, so
// every joined plan meets every row; a plan whose cost stalls, or that has an arm idle at its goal
// near the other, sends the next step to the whole problem; section 5.3's loop, where the arms
// end pressed at d_min, converges as it does with the whole problem solved there; and an arm
// waiting at its goal gives way to the other.
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::test::expect_safe_command;
using vpc::test::expect_safe_loop;
using vpc::test::screened_options;
using vpc::test::section5_options;
using vpc::test::TwoPr2Arms;

// Section 5.3 from the paper's start: the arms meet within the first seconds and stay at d_min.
TwoPr2Arms crossing_arms() {
  return TwoPr2Arms(vpc::pr2_paper_q_star_5_3(), vpc::pr2_paper_q_init());
}

// The default strategy with the arms in turn near each other, capped as screened_options(60).
vpc::ControllerOptions in_turn_options() {
  vpc::ControllerOptions co = screened_options(60);
  co.strategy.arms = vpc::ArmSplit::InTurn;
  return co;
}

// Whether one arm's cost at plan x is under 1 % of the other's (an arm idle at its goal).
bool one_arm_idle(vpc::VpcController& c, const vpc::VecX& x) {
  const vpc::VecX& share = c.evaluate(x).arm_cost;
  return share.minCoeff() < 0.01 * share.maxCoeff();
}

// Section 5.3's loop to convergence (25 s at most) with the arms split as given, from q_init.
vpc::ClosedLoopResult run_5_3(vpc::ArmSplit arms,
                              const vpc::VecX& q_init,
                              long* in_turn = nullptr) {
  TwoPr2Arms s(vpc::pr2_paper_q_star_5_3(), q_init);
  vpc::ControllerOptions co = screened_options(60);
  co.strategy.arms = arms;
  vpc::VpcController c(s.tasks, {}, section5_options(), co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::ClosedLoopOptions lo;
  lo.duration = 25.0;
  vpc::ClosedLoopResult r = vpc::run_closed_loop(c, sim, lo);
  if (in_turn != nullptr) *in_turn = c.counters().in_turn_solves;
  return r;
}

// Largest scaled value of the arm-arm distance rows at plan x.
double arm_arm_largest(vpc::VpcController& c, const vpc::VecX& x) {
  const vpc::VpcProblem& p = c.problem();
  const vpc::Evaluation& e = c.evaluate(x);
  double worst = -std::numeric_limits<double>::infinity();
  for (vpc::Index r = 0; r < p.rows(); ++r) {
    if (p.row(r).arm < 0) worst = std::max(worst, p.row(r).scale * e.c(r));
  }
  return worst;
}

// Near each other the arms take turns, and each joined plan meets the arm-arm rows: the second
// arm's solve kept them against the first arm's new inputs.
TEST(ControllerInTurn, ArmsNearEachOtherTakeTurnsAndEveryJoinedPlanMeetsEveryRow) {
  TwoPr2Arms s = crossing_arms();
  const vpc::VpcOptions o = section5_options();
  vpc::VpcController c(s.tasks, {}, o, in_turn_options());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  int turns = 0, near = 0;
  for (int k = 0; k < 80; ++k) {  // 4 s
    SCOPED_TRACE("step " + std::to_string(k));
    const long before = c.counters().in_turn_solves;
    const vpc::StepResult r = c.step(s.measure(sim), sim.time());
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    expect_safe_command(r, o);
    const double largest = arm_arm_largest(c, r.plan);
    EXPECT_LE(largest, 1e-5);  // scaled by 1 / d_min: 1e-6 m
    near += largest >= -c.options().strategy.screening->margin ? 1 : 0;
    turns += c.counters().in_turn_solves > before ? 1 : 0;
    sim.step(r.command, o.dt);
  }
  EXPECT_GT(near, 40) << "the arms never came near each other";
  EXPECT_GT(turns, near / 2);
}

// StepResult::stalled is set exactly when the arms took turns (or each solved alone) and the plan
// costs not less than 99 % of the last step's, or the whole problem was solved near the other arm
// (a coupled hold) and the plan costs less than 99 % of it, or the plan is coupled with one arm's
// cost under 1 % of the other's; the next step then solves the whole problem where the arms are
// near each other, and takes turns there otherwise. A
// controller given each plan with its two flags (set_warm_start) replays every step. Steps of
// section 5.3 to convergence.
TEST(ControllerInTurn, AStalledPlanSendsTheNextStepNearTheOtherArmToTheWholeProblem) {
  TwoPr2Arms s = crossing_arms();
  const vpc::VpcOptions o = section5_options();
  const vpc::ControllerOptions co = in_turn_options();
  vpc::VpcController c(s.tasks, {}, o, co), replay(s.tasks, {}, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::StepResult last;
  int stalled = 0, holds_after_stall = 0, turns = 0;
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const auto m = s.measure(sim);
    double error = 0.0;
    for (std::size_t a = 0; a < m.size(); ++a) {
      error = std::max(error, (m[a].s - s.tasks[a].s_star).cwiseAbs().maxCoeff());
    }
    if (error <= 1e-4) break;
    const long holds = c.counters().coupled_holds, in_turn = c.counters().in_turn_solves;
    const vpc::StepResult r = c.step(m, sim.time());
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    expect_safe_command(r, o);
    const bool held = c.counters().coupled_holds > holds;
    const bool took_turns = c.counters().in_turn_solves > in_turn;
    const bool idle = r.coupled && one_arm_idle(c, r.plan);
    const bool fell = k > 0 && r.cost < 0.99 * last.cost;
    EXPECT_EQ(r.stalled, (held ? fell : k > 0 && !fell) || idle) << r.cost << " " << last.cost;
    EXPECT_FALSE(held && took_turns);
    if (k > 0) {
      EXPECT_FALSE(last.stalled ? took_turns : held);
    }
    holds_after_stall += held ? 1 : 0;
    turns += took_turns ? 1 : 0;
    stalled += r.stalled ? 1 : 0;
    if (k > 0) {
      replay.set_warm_start(last.plan, last.coupled, last.stalled);
      const vpc::StepResult a = replay.step(m, sim.time());
      EXPECT_EQ(a.evaluations, r.evaluations);
      EXPECT_LE((a.plan - r.plan).cwiseAbs().maxCoeff(), 1e-12);
    }
    sim.step(r.command, o.dt);
    last = r;
  }
  EXPECT_GT(stalled, 0);
  EXPECT_GT(holds_after_stall, 0);
  EXPECT_GT(turns, holds_after_stall);
}

// Where the arms end pressed against each other, each alone can stall short of its target; the
// whole solve after a stalled plan moves both. Section 5.3's loop converges, with every true
// distance and joint limit kept, no later than with the whole problem at every step near the
// other arm (ArmSplit::WhileApart) plus half a second.
TEST(ControllerInTurn, SectionFiveThreeConvergesAsWithTheWholeProblemNearTheOtherArm) {
  const vpc::ClosedLoopResult in_turn = run_5_3(vpc::ArmSplit::InTurn, vpc::pr2_paper_q_init());
  const vpc::ClosedLoopResult whole = run_5_3(vpc::ArmSplit::WhileApart, vpc::pr2_paper_q_init());
  expect_safe_loop(in_turn, section5_options());
  ASSERT_TRUE(whole.converged) << "final feature error " << whole.final_feature_error;
  EXPECT_TRUE(in_turn.converged) << "final feature error " << in_turn.final_feature_error;
  EXPECT_LE(in_turn.time_to_converge, whole.time_to_converge + 0.5);
}

// The left arm starts at its goal of section 5.3, where the right arm's path to its own passes
// it at d_min. The left arm's own solve never moves it (its cost is already near zero), so the
// arms in turn alone leave the right arm short of its target after 25 s; the idle rule sends
// those steps to the whole problem, which moves the left arm out of the way and back. The loop
// converges, safely, within a second of the whole problem solved at every step near the other arm,
// having taken turns too.
TEST(ControllerInTurn, AnArmIdleAtItsGoalGivesWayToTheOther) {
  vpc::VecX q_init = vpc::pr2_paper_q_init();
  q_init.tail(7) = vpc::pr2_paper_q_star_5_3().tail(7);  // the left arm, in the paper's order
  long turns = 0;
  const vpc::ClosedLoopResult in_turn = run_5_3(vpc::ArmSplit::InTurn, q_init, &turns);
  const vpc::ClosedLoopResult whole = run_5_3(vpc::ArmSplit::WhileApart, q_init);
  expect_safe_loop(in_turn, section5_options());
  const long stalled = std::count_if(in_turn.records.begin(), in_turn.records.end(),
                                     [](const vpc::LoopRecord& r) { return r.stalled; });
  ASSERT_TRUE(whole.converged) << "final feature error " << whole.final_feature_error;
  EXPECT_TRUE(in_turn.converged) << "final feature error " << in_turn.final_feature_error;
  EXPECT_LE(in_turn.time_to_converge, whole.time_to_converge + 1.0);
  EXPECT_GT(stalled, 0);
  EXPECT_GT(turns, 0);
}

}  // namespace
