// The arms solved one by one while they are apart (SolverStrategy::arms = ArmSplit::WhileApart):
// as good as the coupled solve, sent to it when a row coupling the arms is violated at the joined
// point, and held coupled after a solution near such a row. (The arms in turn near such a row,
// ArmSplit::InTurn: test_controller_in_turn.cpp.)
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
using vpc::test::screened_options;
using vpc::test::section5_options;
using vpc::test::TwoPr2Arms;

// Far from each other, the arms are solved one by one on their own rows (ArmSplit::WhileApart): the
// cost is a sum of the arms' shares and no row couples them, so the joined point solves the
// whole problem. Steps of section 5.2 from the same states and warm starts: every one separated,
// feasible, and its cost that of the coupled solve.
TEST(ControllerSeparated, ArmsApartAreSolvedOneByOneAsWellAsTogether) {
  TwoPr2Arms s;
  const vpc::VpcOptions o = section5_options();
  vpc::ControllerOptions together = screened_options(60);
  const vpc::ControllerOptions apart = screened_options(60);
  together.strategy.arms = vpc::ArmSplit::Never;
  vpc::VpcController c_together(s.tasks, {}, o, together), c_apart(s.tasks, {}, o, apart);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  int steps = 0, both_solved = 0;
  for (int k = 0; k < 60; ++k) {  // 3 s: the approach
    const auto m = s.measure(sim);
    const vpc::StepResult a = c_together.step(m, sim.time());
    const vpc::StepResult b = c_apart.step(m, sim.time());
    ASSERT_EQ(a.source, vpc::CommandSource::Solution) << a.message;
    ASSERT_EQ(b.source, vpc::CommandSource::Solution) << b.message;
    expect_safe_command(b, o);
    if (a.status == vpc::StepStatus::Solved && b.status == vpc::StepStatus::Solved) {
      ++both_solved;
      EXPECT_NEAR(b.cost, a.cost, 1e-3 * a.cost + 1e-9) << "t = " << sim.time();
    }
    ++steps;
    sim.step(a.command, o.dt);
    c_apart.set_warm_start(a.plan);
  }
  EXPECT_EQ(c_together.counters().separated_solves, 0);
  EXPECT_GE(c_apart.counters().separated_solves, steps);
  EXPECT_EQ(c_apart.counters().separated_fallbacks, 0);
  EXPECT_GT(both_solved, steps / 2);
}

// Section 5.3 drives the arms towards each other. While they are apart each step is separated;
// when the arms' plans, each solved alone, come closer than d_min at the joined point, the
// controller (ArmSplit::WhileApart) solves the whole problem instead, and every applied plan keeps
// every row.
TEST(ControllerSeparated, ACouplingRowViolatedAtTheJoinedPointSendsTheStepToTheCoupledSolve) {
  TwoPr2Arms s(vpc::pr2_paper_q_star_5_3());
  s.without_velocity_limits();  // the later inputs at 5 rad/s take the arms across d_min
  const vpc::VpcOptions o = section5_options();
  vpc::ControllerOptions co = screened_options(60);
  co.strategy.arms = vpc::ArmSplit::WhileApart;
  vpc::VpcController c(s.tasks, {}, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  double closest = 1e9;
  for (int k = 0; k < 30 && c.counters().separated_fallbacks == 0; ++k) {
    const vpc::StepResult r = c.step(s.measure(sim), sim.time());
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    expect_safe_command(r, o);
    const vpc::Evaluation& e = c.evaluate(r.plan);
    for (vpc::Index row = 0; row < c.problem().rows(); ++row) {
      if (c.problem().row(row).kind == vpc::RowKind::Distance) {
        closest = std::min(closest, -e.c(row));
      }
    }
    sim.step(r.command, o.dt);
  }
  EXPECT_GT(c.counters().separated_solves, 0);
  EXPECT_GT(c.counters().separated_fallbacks, 0) << "the arms' plans never came within d_min";
  EXPECT_GE(closest, -1e-6);
}

// Largest scaled value of the rows coupling two arms (arm-arm distances) at plan x.
double coupling_max_scaled(vpc::VpcController& c, const vpc::VecX& x) {
  const vpc::VpcProblem& p = c.problem();
  const vpc::Evaluation& e = c.evaluate(x);
  double worst = -std::numeric_limits<double>::infinity();
  for (vpc::Index r = 0; r < p.rows(); ++r) {
    const vpc::RowInfo& info = p.row(r);
    if (info.kind == vpc::RowKind::Distance &&
        p.distance_set().pair(info.index).kind == vpc::DistancePairKind::ArmArm) {
      worst = std::max(worst, info.scale * e.c(r));
    }
  }
  return worst;
}

// Section 5.3 again: once the coupled solve ends with a coupling row near active, the arms solved
// alone at the next step would cross it, so that step solves the whole problem at once. The flag
// says so (StepResult::coupled) exactly when the step's plan came from the coupled solve and has
// such a row within the screening margin; the next step then makes no arm-by-arm attempt. A
// second controller given each plan and its flag (set_warm_start) replays every step exactly,
// and given the plan alone it takes the other path at some held step.
TEST(ControllerSeparated, ACoupledSolutionNearACouplingRowHoldsTheNextStepCoupled) {
  TwoPr2Arms s(vpc::pr2_paper_q_star_5_3());
  s.without_velocity_limits();  // the later inputs at 5 rad/s take the arms across d_min
  const vpc::VpcOptions o = section5_options();
  vpc::ControllerOptions co = screened_options(60);
  co.strategy.arms = vpc::ArmSplit::WhileApart;
  vpc::VpcController c(s.tasks, {}, o, co), replay(s.tasks, {}, o, co),
      unflagged(s.tasks, {}, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::StepResult last;
  int flagged = 0, unflagged_differs = 0;
  for (int k = 0; k < 24; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const auto m = s.measure(sim);
    const long solves = c.counters().separated_solves, fallbacks = c.counters().separated_fallbacks,
               holds = c.counters().coupled_holds;
    const vpc::StepResult r = c.step(m, sim.time());
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    expect_safe_command(r, o);
    const bool separated = c.counters().separated_solves > solves;
    if (last.coupled) {
      EXPECT_EQ(c.counters().separated_solves, solves);
      EXPECT_EQ(c.counters().separated_fallbacks, fallbacks);
    } else {
      EXPECT_EQ(c.counters().coupled_holds, holds);
    }
    const double near = coupling_max_scaled(c, r.plan);
    EXPECT_EQ(r.coupled, !separated && near >= -co.strategy.screening->margin)
        << "largest " << near;
    flagged += r.coupled ? 1 : 0;
    if (k > 0) {
      replay.set_warm_start(last.plan, last.coupled);
      const vpc::StepResult a = replay.step(m, sim.time());
      EXPECT_EQ(a.evaluations, r.evaluations);
      EXPECT_EQ(a.coupled, r.coupled);
      EXPECT_LE((a.plan - r.plan).cwiseAbs().maxCoeff(), 1e-12);
      if (last.coupled) {
        unflagged.set_warm_start(last.plan);
        const vpc::StepResult b = unflagged.step(m, sim.time());
        EXPECT_EQ(b.source, vpc::CommandSource::Solution) << b.message;
        unflagged_differs += b.evaluations != r.evaluations ? 1 : 0;
      }
    }
    sim.step(r.command, o.dt);
    last = r;
  }
  EXPECT_GT(flagged, 0) << "no coupled solution came near a coupling row";
  EXPECT_GT(c.counters().coupled_holds, 0);
  EXPECT_GT(unflagged_differs, 0);
}

}  // namespace
