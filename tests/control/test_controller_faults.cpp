// The controller under faults and bad input: each forced fault gives a status and a safe command
// (zero, or the remainder of a plan that is re-checked feasible), never a throw or an unsafe
// command; bad options throw naming the field, bad measurements are a status naming it. (Row
// screening: test_controller_screening.cpp; arms solved one by one:
// test_controller_separated.cpp; allocations: test_controller_allocation.cpp.)
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/cut_clock.hpp"
#include "support/pr2_setup.hpp"

namespace {

using ::testing::HasSubstr;
using vpc::test::capped;
using vpc::test::expect_safe_command;
using vpc::test::TwoPr2Arms;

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

// The deadline passed as the step starts (a clock that jumps at the step's second read, before
// any NLopt run): TimeBudgetHit, the start applied, a safe command; the same on any machine.
TEST(ControllerFaults, ADeadlinePassedGivesTimeBudgetHitAndASafeCommand) {
  TwoPr2Arms s;
  vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, capped(100000));
  vpc::test::CutClock cut(1, 2);
  controller.set_clock(cut.clock(), vpc::test::still_clock());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::StepResult r = controller.step(s.measure(sim), 0.0);
  EXPECT_EQ(cut.cuts(), 1);
  EXPECT_EQ(r.status, vpc::StepStatus::TimeBudgetHit) << r.message;
  EXPECT_EQ(r.solver_status, vpc::SolverStatus::MaxTime);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_EQ(r.source, vpc::CommandSource::Solution);  // the cold start, re-checked feasible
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
  EXPECT_THAT(r.message, HasSubstr("below its clearance d_min = 0.1"));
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
  bad_co.max_step_evaluations = 0;
  expect_throw(o, bad_co, "max_step_evaluations = 0; expected >= 1 evaluations per step");
  bad_co = co;
  bad_co.stall_escape->window = 0;
  expect_throw(o, bad_co, "stall_escape.window = 0; expected >= 1 periods");
  bad_co = co;
  bad_co.stall_escape->min_decrease = 1.0;
  expect_throw(o, bad_co, "stall_escape.min_decrease = 1; expected a fraction in (0, 1)");
  bad_co = co;
  bad_co.stall_escape->release = 0.0;
  expect_throw(o, bad_co, "stall_escape.release = 0; expected a fraction in (0, 1)");
  bad_co = co;
  bad_co.stall_escape->max_periods = 0;
  expect_throw(o, bad_co, "stall_escape.max_periods = 0; expected >= 1 periods");
  bad_co = co;
  bad_co.stall_escape->push_weight = -1e-5;
  expect_throw(o, bad_co, "stall_escape.push_weight = -1e-05; expected a finite weight > 0");
  bad_co = co;
  bad_co.stall_escape->push_margin = std::numeric_limits<double>::infinity();
  expect_throw(o, bad_co, "stall_escape.push_margin = inf; expected a finite margin > 0");
  bad_co = co;
  bad_co.stall_escape->yield_periods = -1;
  expect_throw(o, bad_co, "stall_escape.yield_periods = -1; expected >= 0 periods");
  bad_co = co;
  bad_co.stall_escape->yield_weight = 1.5;
  expect_throw(o, bad_co, "stall_escape.yield_weight = 1.5; expected a weight in (0, 1]");
  bad_co = co;
  bad_co.feasibility_tolerance = -1e-6;
  expect_throw(o, bad_co, "feasibility_tolerance = -1e-06");
  // Combinations in which one lever has no effect, or cannot work, are refused too.
  bad_co = co;
  bad_co.strategy.screening.reset();
  expect_throw(o, bad_co, "strategy.arms = InTurn needs strategy.precondition and");
  bad_co.strategy.arms = vpc::ArmSplit::WhileApart;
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
  m[1].z.resize(0);  // a camera that measures no depth, with the default policy
  expect_invalid(m, 0.0,
                 "arm 2: z has 0 values; expected 4 depths, one per point (DepthPolicy::Real, "
                 "the default; a camera that measures no depth sets VpcOptions::depth = "
                 "DepthPolicy::Desired)");
  m = good;
  m[1].s.resize(6);
  expect_invalid(m, 0.0, "arm 2: s has 6 values; expected 8");
  m = good;
  m.pop_back();
  expect_invalid(m, 0.0, "expected one per arm (2), got 1");
  expect_invalid(good, std::nan(""), "t = nan; expected a finite time");
  // Depth at the desired policy is not read: a bad z is not an error there.
  vpc::VpcOptions desired_depth;
  desired_depth.depth = vpc::DepthPolicy::Desired;
  vpc::VpcController desired(s.tasks, {}, desired_depth, capped(30));
  m = good;
  m[0].z(1) = -0.2;
  EXPECT_NE(desired.step(m, 0.0).status, vpc::StepStatus::InvalidInput);
}

}  // namespace
