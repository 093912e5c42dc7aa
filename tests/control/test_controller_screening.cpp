// Row screening (ControllerStrategy::screening): the solver is given the rows near active and a
// guard row for the others, every row is checked at the returned point, and a row left out that
// binds or is crossed joins and the step solves again; the box rows left out change nothing far
// from the box.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::test::capped;
using vpc::test::expect_safe_command;
using vpc::test::pr2_arm;
using vpc::test::pr2_urdf;
using vpc::test::screened_options;
using vpc::test::section5_options;
using vpc::test::target_at;
using vpc::test::TwoPr2Arms;

// Screening gives the solver only the rows near active and a guard row for the others; at the
// returned point every row is checked. The screened steps are feasible and as good as the steps
// given every row (within the evaluation cap both are truncated solves, so their points differ),
// even with a margin so small that nearly every row is behind the guard.
TEST(ControllerScreening, FeasibleAsGoodAndResolvesWhenADroppedRowIsViolated) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  // The paper's point obstacle near the right arm's path (sections 5.4/5.5).
  const std::vector<vpc::Obstacle> obstacles = {
      vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")};
  vpc::ControllerOptions all = capped(60), screened = screened_options(60),
                         tiny = screened_options(60);
  tiny.strategy.screening->margin = 1e-9;
  vpc::VpcController c_all(s.tasks, obstacles, o, all), c_scr(s.tasks, obstacles, o, screened),
      c_tiny(s.tasks, obstacles, o, tiny);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  double cost_all = 0, cost_scr = 0;
  for (int k = 0; k < 5; ++k) {
    const auto m = s.measure(sim);
    const vpc::StepResult a = c_all.step(m, sim.time());
    const vpc::StepResult b = c_scr.step(m, sim.time());
    const vpc::StepResult c = c_tiny.step(m, sim.time());
    for (const vpc::StepResult* r : {&a, &b, &c}) {
      ASSERT_EQ(r->source, vpc::CommandSource::Solution) << r->message;
      EXPECT_LE(r->max_violation, 1e-6);
    }
    cost_all += a.cost;
    cost_scr += b.cost;
    sim.step(a.command, o.dt);
    c_scr.set_warm_start(a.plan);
    c_tiny.set_warm_start(a.plan);
  }
  EXPECT_LE(cost_scr, 1.1 * cost_all);
  EXPECT_EQ(c_all.counters().screening_resolves, 0);
}

// A point obstacle where the plan of a cold step without obstacles takes the camera at the end
// of the horizon: at the start every distance row is beyond the screening margin (left out,
// behind the guard), and the step's plan, pulled towards the goal, reaches d_min within the
// horizon. The guard binds (comes within 10 % of the margin), the controller adds the rows near
// active and solves again, and the plan it applies keeps d_min.
TEST(ControllerScreening, GuardBindingAddsTheRowsNearActiveAndSolvesAgain) {
  vpc::ArmModel<double> m = pr2_arm("r");
  const vpc::SquareTarget t = target_at(m, pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0));
  const std::vector<vpc::ArmTask> tasks = {{m, t.s_star, t.z_star}};
  vpc::Simulator sim({m}, {{t.base_points, {}}});
  sim.reset({vpc::VecX::Zero(7)});
  const vpc::CameraMeasurement cm = sim.measure(0);
  const std::vector<vpc::ArmMeasurement> start = {{sim.q(0), cm.s, cm.z}};
  vpc::VpcOptions o;
  vpc::Vec3 end;
  {
    vpc::VpcController free(tasks, {}, o, capped(60));
    const vpc::StepResult r = free.step(start, 0.0);
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    free.evaluate(r.plan);
    vpc::ArmData<double> data(m);
    vpc::forward_kinematics(m, vpc::VecX(free.problem().predicted_joints(0).tail(7)), data);
    end = data.base_T_tip.translation();
  }
  const std::vector<vpc::Obstacle> obstacles = {vpc::Obstacle::sphere(end, 0.0, "branch")};
  vpc::ArmData<double> data(m);
  vpc::forward_kinematics(m, sim.q(0), data);
  vpc::DistanceSet set({&m}, obstacles);
  vpc::VecX d(set.size());
  vpc::MatX J(set.size(), 7);
  set.compute({&data}, 0.0, d, J);
  // Every distance row at the start is beyond the margin: behind the guard.
  const double margin = 0.5 * (d.minCoeff() - o.d_min) / o.d_min;
  ASSERT_GT(margin, 0.05) << "the obstacle is too close to the arm at the start";
  vpc::ControllerOptions co = screened_options(60);
  co.strategy.screening->margin = margin;
  vpc::VpcController c(tasks, obstacles, o, co);
  const vpc::StepResult r = c.step(start, 0.0);
  ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_GT(c.counters().screening_resolves, 0) << "margin " << margin;
  // The applied plan keeps d_min at every step of the horizon, and comes near it.
  const vpc::Evaluation& e = c.evaluate(r.plan);
  double closest = 1e9;
  for (vpc::Index row = 0; row < c.problem().rows(); ++row) {
    if (c.problem().row(row).kind == vpc::RowKind::Distance) closest = std::min(closest, -e.c(row));
  }
  EXPECT_GE(closest, -1e-6);
  EXPECT_LT(closest, 0.05);
}

// From a warm start of zero velocities every input is far from the box, so the box rows are left
// out; far from the goal the solution runs to the first input's bound (0.2 rad/s) and beyond.
// The crossing is caught, the bound rows near it join, the solve runs again, and the command and
// the plan are inside the box. Without screening_box the same step leaves nothing out.
TEST(ControllerScreening, BoxRowsLeftOutAndCrossedJoinAndTheStepSolvesAgain) {
  TwoPr2Arms s;
  const vpc::VpcOptions o = section5_options();
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const auto m = s.measure(sim);
  for (const bool box : {true, false}) {
    vpc::ControllerOptions co = screened_options(60);
    co.strategy.screening->box = box;
    vpc::VpcController c(s.tasks, {}, o, co);
    c.set_warm_start(vpc::VecX::Zero(c.problem().variables()));
    const vpc::StepResult r = c.step(m, 0.0);
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    expect_safe_command(r, o);
    for (vpc::Index i = 0; i < r.plan.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      EXPECT_LE(r.plan(i), c.problem().upper_bounds()[k]) << i;
      EXPECT_GE(r.plan(i), c.problem().lower_bounds()[k]) << i;
    }
    EXPECT_NEAR(r.command[0].cwiseAbs().maxCoeff(), o.velocity_bound_first, 1e-9);
    EXPECT_EQ(c.counters().box_screened_solves, box ? 1 : 0);
    if (box) {
      EXPECT_GT(c.counters().screening_resolves, 0);
    }
  }
}

// Near the goal the box is far from every input: with the box rows left out the solves take the
// same path (no QP of SLSQP makes a box row active), so the loop's evaluations are the same.
TEST(ControllerScreening, BoxRowsLeftOutFarFromTheBoxChangeNothingButTheRows) {
  TwoPr2Arms s;
  const vpc::VpcOptions o = section5_options();
  long evaluations[2] = {0, 0}, screened[2] = {0, 0};
  vpc::VecX last[2];
  for (const int box : {0, 1}) {
    vpc::ControllerOptions co = screened_options(60);
    co.strategy.screening->box = box == 1;
    vpc::VpcController c(s.tasks, {}, o, co);
    vpc::Simulator sim(s.models, s.targets);
    sim.reset(s.q0);
    for (int k = 0; k < 200; ++k) {  // 10 s: the approach (about 4 s) and the final approach
      const vpc::StepResult r = c.step(s.measure(sim), sim.time());
      ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
      expect_safe_command(r, o);
      evaluations[box] += r.evaluations;
      last[box] = r.plan;
      sim.step(r.command, o.dt);
    }
    screened[box] = c.counters().box_screened_solves;
  }
  EXPECT_EQ(screened[0], 0);
  EXPECT_GT(screened[1], 20) << "of 200 steps";
  EXPECT_EQ(evaluations[1], evaluations[0]);
  EXPECT_LE((last[1] - last[0]).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
