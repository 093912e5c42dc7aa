// The controller under faults and bad input: each forced fault gives a status and a safe command
// (zero, or the remainder of a plan that is re-checked feasible), never a throw or an unsafe
// command; a step after the first allocates nothing; screening drops no row that matters.

// clang-format off
#include "support/allocation_counter.hpp"  // first: it configures Eigen
// clang-format on

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace {

using ::testing::HasSubstr;
using vpc::test::pr2_arm;
using vpc::test::pr2_urdf;
using vpc::test::target_at;
using vpc::test::TwoPr2Arms;

// The default strategy with an evaluation cap and a deadline no step comes near, so that a step
// takes the same path on any machine.
vpc::ControllerOptions screened_options(int evaluations) {
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;
  co.solver.max_evaluations = evaluations;
  return co;
}

// screened_options(evaluations) with every row given to the solver and the arms solved together.
vpc::ControllerOptions capped(int evaluations) {
  vpc::ControllerOptions co = screened_options(evaluations);
  co.strategy.screening.reset();
  co.strategy.arms = vpc::ArmSplit::Never;
  return co;
}

// The cost of the §5.2-5.5 files: the defaults, with the input terms.
vpc::VpcOptions rate_options() { return vpc::VpcOptions{}; }

// The command is safe: within the first-step bound and, if it comes from a plan, re-checked
// feasible by the controller (max_violation within tolerance) or zero.
void expect_safe_command(const vpc::StepResult& r, const vpc::VpcOptions& o) {
  for (const vpc::VecX& dq : r.command) {
    ASSERT_TRUE(dq.allFinite());
    EXPECT_LE(dq.cwiseAbs().maxCoeff(), o.velocity_bound_first + 1e-12);
    if (r.source == vpc::CommandSource::Zero) {
      EXPECT_EQ(dq.norm(), 0.0);
    }
  }
  if (r.source == vpc::CommandSource::Solution) {
    EXPECT_LE(r.max_violation, 1e-6);
  }
}

TEST(ControllerFaults, TinyEvaluationBudgetGivesTimeBudgetHitAndASafeCommand) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, capped(1));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::TimeBudgetHit) << r.message;
  EXPECT_EQ(r.solver_status, vpc::SolverStatus::MaxEvaluations);
  EXPECT_LE(r.evaluations, 3);  // one per NLopt run: with and without the terminal rows
  expect_safe_command(r, o);
}

TEST(ControllerFaults, TinyTimeBudgetGivesTimeBudgetHitAndASafeCommand) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  vpc::ControllerOptions co = capped(100000);
  co.max_time_s = 1e-6;
  vpc::VpcController controller(s.tasks, {}, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_TRUE(r.status == vpc::StepStatus::TimeBudgetHit ||
              r.status == vpc::StepStatus::SolverFailure)
      << vpc::to_string(r.status) << ": " << r.message;
  EXPECT_NE(r.status, vpc::StepStatus::Solved);
  expect_safe_command(r, o);
}

// An obstacle whose motion function throws inside the distance rows: the solver is stopped, the
// step reports a solver failure with the exception's text, and the command is zero (no plan yet)
// and then the remainder of the last plan while it stays feasible.
TEST(ControllerFaults, ExceptionInsideACallbackGivesSolverFailureAndASafeCommand) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  bool poison = false;
  const vpc::Obstacle far =
      vpc::Obstacle::sphere(vpc::Vec3(3.0, 0.0, 0.0), 0.05, "poisoned").with_motion([&](double) {
        if (poison) throw std::runtime_error("motion sensor lost");
        return vpc::Pose(Eigen::Translation3d(3.0, 0.0, 0.0));
      });
  vpc::VpcController controller(s.tasks, {far}, o, capped(30));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult first = controller.step(s.measure(sim), 0.0);
  ASSERT_EQ(first.source, vpc::CommandSource::Solution) << first.message;
  sim.step(first.command, o.dt);
  poison = true;
  const vpc::StepResult r = controller.step(s.measure(sim), o.dt);
  EXPECT_EQ(r.status, vpc::StepStatus::SolverFailure);
  EXPECT_THAT(r.message, HasSubstr("motion sensor lost"));
  // The fallback plan cannot be re-checked either (the rows throw): the command is zero.
  EXPECT_EQ(r.source, vpc::CommandSource::Zero);
  expect_safe_command(r, o);
}

// The same obstacle returning NaN: Obstacle::pose_at() rejects it inside the callback.
TEST(ControllerFaults, NanInsideACallbackGivesSolverFailureAndZeroCommand) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  const vpc::Obstacle nan_obstacle =
      vpc::Obstacle::sphere(vpc::Vec3(3.0, 0.0, 0.0), 0.05, "nan").with_motion([](double) {
        return vpc::Pose(Eigen::Translation3d(std::nan(""), 0.0, 0.0));
      });
  vpc::VpcController controller(s.tasks, {nan_obstacle}, o, capped(30));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_TRUE(r.status == vpc::StepStatus::SolverFailure ||
              r.status == vpc::StepStatus::StateInfeasible)
      << vpc::to_string(r.status);
  EXPECT_THAT(r.message, HasSubstr("not finite"));
  EXPECT_EQ(r.source, vpc::CommandSource::Zero);
  expect_safe_command(r, o);
}

// Contradictory constraints: the terminal constraint demands the goal within the horizon
// (delta_tc = 0) from far away: the linearised rows cannot all hold. The step says so and still
// applies a safe input found without the terminal rows.
TEST(ControllerFaults, ContradictoryConstraintsGiveAStatusAndASafeCommand) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  o.terminal_tolerance = 0.0;
  vpc::VpcController controller(s.tasks, {}, o, capped(60));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_NE(r.status, vpc::StepStatus::Solved);
  EXPECT_GT(r.terminal_violation, 1e-3);
  expect_safe_command(r, o);
}

// Long horizons let the solver try inputs of 5 rad/s over many steps, whose prediction can
// overflow: such trial points are rejected (penalised), not reported as a callback fault.
TEST(ControllerFaults, PredictionOverflowAtLongHorizonsIsRejectedNotAFault) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  o.horizon = 20;
  vpc::VpcController controller(s.tasks, {}, o, capped(8));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_NE(r.solver_status, vpc::SolverStatus::CallbackError) << r.message;
  EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
  expect_safe_command(r, o);
}

TEST(ControllerFaults, StateBeyondAJointLimitGivesStateInfeasibleAndZero) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, capped(30));
  vpc::Simulator sim(s.models, s.targets);
  std::vector<vpc::VecX> q = s.q0;
  q[1](3) = 0.05;  // left elbow flex beyond its upper limit (0)
  sim.reset(q);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::StateInfeasible);
  EXPECT_EQ(r.source, vpc::CommandSource::Zero);
  EXPECT_THAT(r.message, HasSubstr("arm 2: joint l_elbow_flex_joint = 0.05"));
  EXPECT_THAT(r.message, HasSubstr("outside its limits"));
  expect_safe_command(r, o);
}

TEST(ControllerFaults, StateInsideDminGivesStateInfeasibleAndZero) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  // An obstacle 5 cm from the right arm's tool at q = 0.
  vpc::ArmData<double> d(s.models[0]);
  vpc::forward_kinematics(s.models[0], s.q0[0], d);
  const vpc::Vec3 p = d.base_T_tip.translation() + vpc::Vec3(0.0, 0.0, 0.05);
  vpc::VpcController controller(s.tasks, {vpc::Obstacle::sphere(p, 0.0, "branch")}, o, capped(30));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::StateInfeasible);
  EXPECT_THAT(r.message, HasSubstr("branch"));
  EXPECT_THAT(r.message, HasSubstr("below d_min = 0.1"));
  EXPECT_EQ(r.source, vpc::CommandSource::Zero);
}

TEST(ControllerFaults, FeatureOutsideTheImageGivesStateInfeasibleAndZero) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, capped(30));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  m[0].s(3) = 4.5;  // Y of point 2 beyond S_max = 4
  const vpc::StepResult r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::StateInfeasible);
  EXPECT_THAT(r.message, HasSubstr("measured feature 3 (Y) = 4.5"));
  EXPECT_THAT(r.message, HasSubstr("image bounds [-4"));
}

TEST(ControllerFaults, BadOptionsThrowNamingTheField) {
  TwoPr2Arms s;
  const auto expect_throw = [&](vpc::VpcOptions o, vpc::ControllerOptions co, const char* field) {
    try {
      vpc::VpcController c(s.tasks, {}, o, co);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_THAT(e.what(), HasSubstr(field));
    }
  };
  vpc::VpcOptions o;
  vpc::ControllerOptions co;
  vpc::VpcOptions bad = o;
  bad.horizon = 0;
  expect_throw(bad, co, "horizon = 0; expected >= 1");
  bad = o;
  bad.dt = 0.0;
  expect_throw(bad, co, "dt = 0");
  bad = o;
  bad.d_min = -0.1;
  expect_throw(bad, co, "d_min = -0.1");
  bad = o;
  bad.image_min = vpc::Vec2(1, 1);
  bad.image_max = vpc::Vec2(-1, -1);
  expect_throw(bad, co, "image_min < image_max");
  bad = o;
  bad.terminal_tolerance = -1;
  expect_throw(bad, co, "terminal_tolerance = -1");
  bad = o;
  bad.velocity_bound_first = std::numeric_limits<double>::infinity();
  expect_throw(bad, co, "velocity_bound_first = inf");
  vpc::ControllerOptions bad_co = co;
  bad_co.strategy.screening->margin = 0.0;
  expect_throw(o, bad_co, "strategy.screening.margin = 0");
  bad_co = co;
  bad_co.strategy.precondition->damping = -0.5;
  expect_throw(o, bad_co, "strategy.precondition.damping = -0.5; expected a finite value >= 0");
  bad_co = co;
  bad_co.strategy.precondition->damping = std::numeric_limits<double>::quiet_NaN();
  expect_throw(o, bad_co, "strategy.precondition.damping = nan");
  bad_co = co;
  bad_co.strategy.precondition->regularization = 0.0;
  expect_throw(o, bad_co, "strategy.precondition.regularization = 0");
  bad_co = co;
  bad_co.solver.max_evaluations = 0;
  expect_throw(o, bad_co, "solver.max_evaluations = 0");
  bad_co = co;
  bad_co.max_time_s = 0.0;
  expect_throw(o, bad_co, "max_time_s = 0; expected a finite deadline > 0 s");
  bad_co = co;
  bad_co.feasibility_tolerance = -1e-6;
  expect_throw(o, bad_co, "feasibility_tolerance = -1e-06");
  // Combinations in which one lever has no effect, or cannot work, are refused too.
  bad_co = co;
  bad_co.strategy.screening.reset();
  expect_throw(o, bad_co, "strategy.arms = WhileApart needs strategy.precondition and");
  bad_co = co;
  bad_co.strategy.precondition.reset();
  expect_throw(o, bad_co, "strategy.screening.box = true has no effect without");
  bad_co = co;
  bad_co.strategy.warm_start = vpc::WarmStart::None;
  expect_throw(o, bad_co, "has no effect with strategy.warm_start = None");
  bad_co.strategy.screening->box = false;
  EXPECT_NO_THROW(vpc::VpcController(s.tasks, {}, o, bad_co));
  bad = o;
  bad.control_horizon = 7;
  expect_throw(bad, co, "control_horizon = 7; expected 1 .. horizon (5)");
  // An unreachable target: desired features outside the image bounds.
  std::vector<vpc::ArmTask> tasks = s.tasks;
  tasks[0].s_star(0) = 5.0;
  try {
    vpc::VpcController c(tasks, {}, o, co);
    ADD_FAILURE() << "no exception for s_star outside the image";
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("s_star[0] = 5"));
    EXPECT_THAT(e.what(), HasSubstr("can never be reached"));
  }
  vpc::VpcController c(s.tasks, {}, o, co);
  EXPECT_THROW(c.set_warm_start(vpc::VecX::Zero(3)), vpc::InvalidArgument);
  EXPECT_THROW(c.set_warm_start(vpc::VecX::Constant(70, std::nan(""))), vpc::InvalidArgument);
}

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
  const vpc::VpcOptions o = rate_options();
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
  const vpc::VpcOptions o = rate_options();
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

TEST(ControllerFaults, BadMeasurementsNameTheFieldTheValueAndTheRange) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  o.depth = vpc::DepthPolicy::Real;
  vpc::VpcController controller(s.tasks, {}, o, capped(30));
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const std::vector<vpc::ArmMeasurement> good = s.measure(sim);
  const auto expect_invalid = [&](std::vector<vpc::ArmMeasurement> m, double t, const char* text) {
    const vpc::StepResult r = controller.step(m, t);
    EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput) << text;
    EXPECT_EQ(r.source, vpc::CommandSource::Zero);
    EXPECT_THAT(r.message, HasSubstr(text));
    for (const vpc::VecX& dq : r.command) EXPECT_EQ(dq.norm(), 0.0);
  };
  auto m = good;
  m[1].q(2) = std::numeric_limits<double>::infinity();
  expect_invalid(m, 0.0, "arm 2: q[2] = inf; expected a finite joint value");
  m = good;
  m[0].s(5) = std::nan("");
  expect_invalid(m, 0.0, "arm 1: s[5] = nan; expected a finite normalised coordinate");
  m = good;
  m[0].z(1) = -0.2;
  expect_invalid(m, 0.0, "arm 1: z[1] = -0.2");
  m = good;
  m[0].z(1) = 0.0;
  expect_invalid(m, 0.0, "expected a finite depth > 0 m");
  m = good;
  m[1].s.resize(6);
  expect_invalid(m, 0.0, "arm 2: s has 6 values; expected 8");
  m = good;
  m.pop_back();
  expect_invalid(m, 0.0, "expected one per arm (2), got 1");
  expect_invalid(good, std::nan(""), "t = nan; expected a finite time");
  // Depth at the desired policy is not read: a bad z is not an error there.
  vpc::VpcController desired(s.tasks, {}, vpc::VpcOptions{}, capped(30));
  m = good;
  m[0].z(1) = -0.2;
  EXPECT_NE(desired.step(m, 0.0).status, vpc::StepStatus::InvalidInput);
}

// After the first step, a step writes into the caller's StepResult without any allocation in
// vpc: no operator new, no Eigen heap allocation (EIGEN_RUNTIME_NO_MALLOC makes one throw inside
// the callbacks, which would show as a callback error). NLopt's C core allocates its own work
// arrays with malloc, which this counter does not see (docs/benchmarks.md).
// Far from each other, the arms are solved one by one on their own rows (ArmSplit::WhileApart): the
// cost is a sum of the arms' shares and no row couples them, so the joined point solves the
// whole problem. Steps of section 5.2 from the same states and warm starts: every one separated,
// feasible, and its cost that of the coupled solve.
TEST(ControllerSeparated, ArmsApartAreSolvedOneByOneAsWellAsTogether) {
  TwoPr2Arms s;
  const vpc::VpcOptions o = rate_options();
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
// controller solves the whole problem instead, and every applied plan keeps every row.
TEST(ControllerSeparated, ACouplingRowViolatedAtTheJoinedPointSendsTheStepToTheCoupledSolve) {
  TwoPr2Arms s(vpc::pr2_paper_q_star_5_3());
  const vpc::VpcOptions o = rate_options();
  const vpc::ControllerOptions co = screened_options(60);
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
  const vpc::VpcOptions o = rate_options();
  const vpc::ControllerOptions co = screened_options(60);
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

// Every row given to the solver, and the §5.2-5.5 setting: screening, the box rows left out, the
// arms solved one by one.
TEST(ControllerAllocation, AStepAfterTheFirstAllocatesNothing) {
  TwoPr2Arms s;
  const std::vector<vpc::Obstacle> obstacles = {
      vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")};
  for (const bool screened : {false, true}) {
    SCOPED_TRACE(screened ? "screened, arms separated" : "every row");
    const vpc::VpcOptions o = screened ? rate_options() : vpc::VpcOptions{};
    const vpc::ControllerOptions co = screened ? screened_options(40) : capped(40);
    vpc::VpcController controller(s.tasks, obstacles, o, co);
    vpc::Simulator sim(s.models, s.targets);
    sim.reset(s.q0);
    std::vector<vpc::ArmMeasurement> m = s.measure(sim);
    vpc::StepResult r;
    for (int k = 0; k < 6; ++k) {
      for (vpc::Index a = 0; a < sim.arms(); ++a) {
        const vpc::CameraMeasurement cm = sim.measure(a);
        m[static_cast<std::size_t>(a)].q = sim.q(a);  // same sizes: no allocation
        m[static_cast<std::size_t>(a)].s = cm.s;
        m[static_cast<std::size_t>(a)].z = cm.z;
      }
      const auto step = [&] { controller.step(m, sim.time(), r); };
      if (k < 2) {
        step();
      } else {
        const long news = count_allocations(step);
        EXPECT_EQ(news, 0) << "step " << k << ": " << r.message;
        EXPECT_NE(r.solver_status, vpc::SolverStatus::CallbackError) << r.message;
        EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
      }
      sim.step(r.command, o.dt);
    }
    if (screened) {
      EXPECT_GE(controller.counters().separated_solves, 6);
    }
  }
}

// Points taken from the prediction (one unseen, the others through the outlier gate) add no
// allocation to a step.
TEST(ControllerAllocation, AStepOnPredictedPointsAllocatesNothing) {
  TwoPr2Arms s;
  vpc::ControllerOptions co = screened_options(40);
  co.outlier_gate = 0.05;
  vpc::VpcController controller(s.tasks, {}, rate_options(), co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  m[0].seen = {true, true, true, true};
  vpc::StepResult r;
  for (int k = 0; k < 6; ++k) {
    for (vpc::Index a = 0; a < sim.arms(); ++a) {
      const vpc::CameraMeasurement cm = sim.measure(a);
      m[static_cast<std::size_t>(a)].q = sim.q(a);
      m[static_cast<std::size_t>(a)].s = cm.s;
      m[static_cast<std::size_t>(a)].z = cm.z;
    }
    m[0].seen[1] = k == 0;  // point 2 of arm 1 hidden after the first step
    const auto step = [&] { controller.step(m, sim.time(), r); };
    if (k < 2) {
      step();
    } else {
      const long news = count_allocations(step);
      EXPECT_EQ(news, 0) << "step " << k << ": " << r.message;
      EXPECT_EQ(r.predicted_points, 1) << r.message;
      EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    }
    sim.step(r.command, rate_options().dt);
  }
}

}  // namespace
