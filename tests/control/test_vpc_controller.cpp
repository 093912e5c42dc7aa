// The receding-horizon controller in closed loop against the ground-truth simulator: it
// converges, and every constraint holds in the simulator's truth at every applied step.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::test::ArmScene;
using vpc::test::expect_safe_loop;
using vpc::test::pr2_arm;
using vpc::test::pr2_urdf;
using vpc::test::target_at;
using vpc::test::TwoPr2Arms;

// Deterministic solver budget: an evaluation cap, not wall time, so that the runs do not depend
// on the machine's speed (sanitizers, a loaded CI machine).
vpc::ControllerOptions deterministic() {
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;
  co.solver.max_evaluations = 60;
  return co;
}

vpc::ClosedLoopResult run(const ArmScene& s,
                          const std::vector<vpc::Obstacle>& obstacles,
                          const vpc::VpcOptions& o,
                          double duration,
                          vpc::ControllerOptions co = deterministic()) {
  vpc::VpcController controller(s.tasks, obstacles, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::ClosedLoopOptions lo;
  lo.duration = duration;
  return vpc::run_closed_loop(controller, sim, lo);
}

TEST(VpcController, OneArmConvergesFromADistantPose) {
  ArmScene s;
  s.add_arm(pr2_arm("r"), vpc::VecX::Zero(7), pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0));
  vpc::VpcOptions o;
  const auto r = run(s, {}, o, 8.0);
  EXPECT_TRUE(r.converged) << "final feature error " << r.final_feature_error;
  EXPECT_LE(r.final_feature_error, 1e-4);
  expect_safe_loop(r, o);
}

TEST(VpcController, TwoPr2ArmsConvergeSafelyInSection52) {
  const TwoPr2Arms s;
  vpc::VpcOptions o;
  const auto r = run(s, {}, o, 12.0);
  EXPECT_TRUE(r.converged) << "final feature error " << r.final_feature_error;
  expect_safe_loop(r, o);
}

// While the arms catch up with their plans (first input 0.2 rad/s, later ones 5 rad/s), the
// shifted plan's new first input is cut to 0.2 rad/s and its prediction is far off, so the
// previous plan unshifted is the better start: the loop takes it, solves the approach in fewer
// evaluations (an evaluation cap, so the counts do not depend on the machine) and stays safe.
TEST(VpcController, UnshiftedWarmStartShortensTheApproachSolves) {
  const TwoPr2Arms s;
  vpc::VpcOptions o;
  o.input_rate_weight = 1e-4;
  const auto approach = [&](bool unshifted, long* starts) {
    vpc::ControllerOptions co = deterministic();
    co.strategy.warm_start =
        unshifted ? vpc::WarmStart::ShiftedOrUnshifted : vpc::WarmStart::Shifted;
    vpc::VpcController controller(s.tasks, {}, o, co);
    vpc::Simulator sim(s.models, s.targets);
    sim.reset(s.q0);
    vpc::ClosedLoopOptions lo;
    lo.duration = 1.0;
    const vpc::ClosedLoopResult r = vpc::run_closed_loop(controller, sim, lo);
    expect_safe_loop(r, o);
    *starts = controller.counters().unshifted_starts;
    long evaluations = 0;
    for (const vpc::LoopRecord& rec : r.records) evaluations += rec.evaluations;
    return evaluations;
  };
  long starts_on = 0, starts_off = 0;
  const long on = approach(true, &starts_on);
  const long off = approach(false, &starts_off);
  RecordProperty("evaluations_unshifted", static_cast<int>(on));
  RecordProperty("evaluations_shifted", static_cast<int>(off));
  RecordProperty("unshifted_starts", static_cast<int>(starts_on));
  EXPECT_GT(starts_on, 10);  // 20 steps, the first cold
  EXPECT_EQ(starts_off, 0);
  EXPECT_LT(on, off * 3 / 4) << "evaluations with the unshifted start " << on << ", without "
                             << off;
}

// The paper's point obstacle lies under the straight path of the section 5.1 goal (the right
// arm swings over it 8 cm above): it is gone around with d >= d_min.
TEST(VpcController, GoesAroundAnObstacleOnThePath) {
  ArmScene s;
  const vpc::VecX q_star = pr2_urdf(vpc::pr2_paper_q_star_5_1(), 0);
  s.add_arm(pr2_arm("r"), vpc::VecX::Zero(7), q_star);
  const std::vector<vpc::Obstacle> obstacles = {
      vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")};
  vpc::VpcOptions o;
  // Precondition: the straight joint path would violate d_min.
  {
    const vpc::ArmModel<double>& model = s.models[0];
    vpc::DistanceSet set({&model}, obstacles);
    vpc::ArmData<double> data(model);
    vpc::VecX d(set.size());
    vpc::MatX J(set.size(), 7);
    double closest = 1e9;
    for (double a = 0; a <= 1.0; a += 0.01) {
      vpc::forward_kinematics(model, vpc::VecX(a * q_star), data);
      set.compute({&data}, 0.0, d, J);
      closest = std::min(closest, d.minCoeff());
    }
    ASSERT_LT(closest, o.d_min);
  }
  const auto r = run(s, obstacles, o, 10.0);
  EXPECT_TRUE(r.converged) << "final feature error " << r.final_feature_error;
  expect_safe_loop(r, o);
}

// With the later steps bounded like the first one, the terminal constraint cannot be met from
// far away: the controller says so, and its command is still safe.
TEST(VpcController, UnreachableTerminalConstraintIsReported) {
  ArmScene s;
  s.add_arm(pr2_arm("r"), vpc::VecX::Zero(7), pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0));
  vpc::VpcOptions o;
  o.velocity_bound_later = 0.2;
  o.terminal_tolerance = 1e-3;
  vpc::VpcController controller(s.tasks, {}, o, deterministic());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::ClosedLoopOptions lo;
  lo.duration = 0.5;
  const auto r = vpc::run_closed_loop(controller, sim, lo);
  int terminal_infeasible = 0;
  for (std::size_t k = 0; k + 1 < r.records.size(); ++k) {
    terminal_infeasible += r.records[k].status == vpc::StepStatus::TerminalInfeasible;
  }
  EXPECT_EQ(terminal_infeasible, static_cast<int>(r.records.size()) - 1);
  expect_safe_loop(r, o);
  // The arm still makes progress towards its goal.
  EXPECT_LT(r.records.back().feature_error, r.records.front().feature_error);
}

TEST(VpcController, InvalidMeasurementGivesStatusAndZeroCommand) {
  ArmScene s;
  s.add_arm(pr2_arm("r"), vpc::VecX::Zero(7), pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0));
  vpc::VpcController controller(s.tasks, {}, vpc::VpcOptions{});
  std::vector<vpc::ArmMeasurement> m(1);
  m[0].q = vpc::VecX::Zero(6);
  m[0].s = s.tasks[0].s_star;
  auto r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_EQ(r.source, vpc::CommandSource::Zero);
  EXPECT_NE(r.message.find("expected 7"), std::string::npos) << r.message;
  EXPECT_EQ(r.command[0].norm(), 0.0);
  m[0].q = vpc::VecX::Zero(7);
  m[0].s(3) = std::nan("");
  r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_EQ(r.command[0].norm(), 0.0);
  r = controller.step({}, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
}

// A state that already violates a joint limit: no prediction can repair it safely; the step
// says which joint and stops the arms.
TEST(VpcController, InfeasibleStateGivesZeroCommand) {
  ArmScene s;
  s.add_arm(pr2_arm("r"), vpc::VecX::Zero(7), pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0));
  vpc::VpcController controller(s.tasks, {}, vpc::VpcOptions{}, deterministic());
  vpc::Simulator sim(s.models, s.targets);
  vpc::VecX q = vpc::VecX::Zero(7);
  q(3) = 0.05;  // elbow flex 0.05 rad beyond its upper limit; one period moves 0.01 rad
  sim.reset({q});
  const vpc::CameraMeasurement m = sim.measure(0);
  const vpc::StepResult r = controller.step({{q, m.s, m.z}}, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::StateInfeasible) << vpc::to_string(r.status);
  EXPECT_EQ(r.source, vpc::CommandSource::Zero);
  EXPECT_EQ(r.command[0].norm(), 0.0);
  EXPECT_NE(r.message.find("r_elbow_flex_joint"), std::string::npos) << r.message;
}

// The applied command is the first input: q0 + T_s u0 must be inside the joint limits, not only
// to the solver's feasibility tolerance. A state on the tolerance band beyond the elbow's upper
// limit (accepted by the state check) and a solver stopped at its first point: the command moves
// the joint back onto its limit, and stays inside the velocity box.
TEST(VpcController, FirstInputKeepsTheNextJointStateInsideItsLimits) {
  for (const int evaluations : {1, 60}) {
    SCOPED_TRACE("max_evaluations = " + std::to_string(evaluations));
    ArmScene s;
    s.add_arm(pr2_arm("r"), vpc::VecX::Zero(7), pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0));
    vpc::ControllerOptions co = deterministic();
    co.solver.max_evaluations = evaluations;
    const vpc::VpcOptions o;
    vpc::VpcController controller(s.tasks, {}, o, co);
    const vpc::ArmModel<double>& model = s.models[0];
    vpc::VecX q = vpc::VecX::Zero(7);
    q(3) = model.upper_limits()(3) + 0.5 * co.feasibility_tolerance;
    vpc::Simulator sim(s.models, s.targets);
    sim.reset({q});
    const vpc::CameraMeasurement m = sim.measure(0);
    const vpc::StepResult r = controller.step({{q, m.s, m.z}}, 0.0);
    ASSERT_NE(r.source, vpc::CommandSource::Zero) << vpc::to_string(r.status) << ": " << r.message;
    const vpc::VecX q1 = q + o.dt * r.command[0];
    for (vpc::Index i = 0; i < model.dof(); ++i) {
      if (model.is_continuous(i)) continue;
      EXPECT_LE(q1(i), model.upper_limits()(i) + 1e-15) << model.joint_name(i);
      EXPECT_GE(q1(i), model.lower_limits()(i) - 1e-15) << model.joint_name(i);
    }
    EXPECT_LE(r.command[0].cwiseAbs().maxCoeff(), o.velocity_bound_first);
  }
}

// A goal the arm reaches only with the elbow beyond its upper limit: the loop presses the joint
// against the limit for many periods, and the ground truth never crosses it by more than
// rounding (the solver alone leaves it up to 1e-12 rad beyond, and up to its tolerance).
TEST(VpcController, PressingAgainstAJointLimitNeverCrossesIt) {
  ArmScene s;
  const vpc::ArmModel<double> model = pr2_arm("r");
  vpc::VecX q_star = pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0);
  q_star(3) = model.upper_limits()(3) + 0.3;
  vpc::VecX q0 = q_star;
  q0(3) = model.upper_limits()(3) - 0.02;
  s.add_arm(model, q0, q_star);
  const vpc::ClosedLoopResult r = run(s, {}, vpc::VpcOptions{}, 1.5);
  int pressing = 0;
  for (const vpc::LoopRecord& rec : r.records) {
    EXPECT_GE(rec.min_joint_margin, -1e-14) << "t=" << rec.t;
    if (rec.min_joint_margin < 1e-9) ++pressing;
  }
  EXPECT_GE(pressing, 5) << "the elbow should work against its limit; " << r.records.size()
                         << " periods";
}

// Any number of arms: the two PR2 arms and a third, smaller arm above them.
TEST(VpcController, ThreeArmsShareTheWorkspace) {
  TwoPr2Arms s;
  auto third = vpc::ArmModel<double>::from_urdf_file(vpc::test::models_dir() + "/third_arm.urdf",
                                                     "torso_lift_link", "c_camera_optical_frame");
  s.add_arm(third, vpc::VecX::Zero(3), vpc::Vec3(0.2, 0.2, -0.3));
  vpc::VpcOptions o;
  const auto r = run(s, {}, o, 12.0);
  EXPECT_TRUE(r.converged) << "final feature error " << r.final_feature_error;
  expect_safe_loop(r, o);
}

// The cold start: the first step of each section 5.2-5.5 loop starts from the resolved-rate
// command held over the horizon (both arms), which meets every row there; from it and from zero
// the first step is feasible and safe. The evaluations of both are recorded (docs/benchmarks.md
// compares them): far from the goal, SLSQP's iterations, not the start, set the cost.
TEST(VpcController, TheFirstStepStartsFromTheResolvedRateCommand) {
  struct Case {
    const char* name;
    vpc::VecX q_init, q_star;
    bool obstacle;
  };
  const Case cases[] = {{"5.2", vpc::pr2_paper_q_init(), vpc::pr2_paper_q_star_5_2(), false},
                        {"5.3", vpc::pr2_paper_q_init(), vpc::pr2_paper_q_star_5_3(), false},
                        {"5.4", vpc::pr2_paper_q_init(), vpc::pr2_paper_q_star_5_4(), true},
                        {"5.5", vpc::pr2_paper_q_init_5_5(), vpc::pr2_paper_q_star_5_5(), true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const TwoPr2Arms s(c.q_star, c.q_init);
    std::vector<vpc::Obstacle> obstacles;
    if (c.obstacle) obstacles.push_back(vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0));
    for (const auto cold : {vpc::ColdStart::ResolvedRate, vpc::ColdStart::Zero}) {
      const bool rate = cold == vpc::ColdStart::ResolvedRate;
      vpc::ControllerOptions co = deterministic();
      co.strategy.cold_start = cold;
      vpc::VpcController controller(s.tasks, obstacles, vpc::VpcOptions{}, co);
      vpc::Simulator sim(s.models, s.targets);
      sim.reset(s.q0);
      const std::vector<vpc::ArmMeasurement> m = s.measure(sim);
      const vpc::StepResult r = controller.step(m, 0.0);
      EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
      EXPECT_LE(r.max_violation, 1e-6);
      for (const vpc::VecX& dq : r.command) EXPECT_LE(dq.cwiseAbs().maxCoeff(), 0.2 + 1e-12);
      EXPECT_EQ(controller.counters().resolved_rate_starts, rate ? 2 : 0);
      RecordProperty(std::string(c.name) + (rate ? "_resolved_rate" : "_zero"), r.evaluations);
      // The start itself: an IBVS command, so the first input points the features at the goal.
      if (rate) {
        vpc::ResolvedRate rr(s.models[0], 4);
        const vpc::VecX& dq =
            rr.command(m[0].q, m[0].s, s.tasks[0].z_star, s.tasks[0].s_star, 4.0, 0.2);
        EXPECT_NEAR(dq.cwiseAbs().maxCoeff(), 0.2, 1e-12);  // far away: cut to the bound
      }
    }
  }
}

// Pick after pick: one controller, whose targets change between steps (set_target), reaches
// fruit after fruit; the other arm keeps its warm start, and the step after each switch costs no
// more evaluations than a cold step of a new controller from the same state.
TEST(VpcController, LiveTargetsArePickedOneAfterAnotherWithoutRebuilding) {
  const TwoPr2Arms s;
  const vpc::VecX q_star = pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0);
  std::vector<vpc::SquareTarget> fruit;  // the right arm's sequence: three goals near q*
  for (const double shift : {0.0, 0.15, -0.15}) {
    vpc::VecX q = q_star;
    q(0) += shift;
    q(2) -= shift;
    fruit.push_back(target_at(s.models[0], q));
  }
  const vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, deterministic());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::size_t next = 1;
  int reached = 1, switch_steps = 0;
  double t_switch = 0.0;
  for (int k = 0; k < 400 && next <= fruit.size(); ++k) {
    std::vector<vpc::ArmMeasurement> m = s.measure(sim);
    double error = 0.0;
    for (vpc::Index a = 0; a < 2; ++a) {
      const vpc::VecX& s_a = m[static_cast<std::size_t>(a)].s;
      error = std::max(error, (s_a - controller.problem().task(a).s_star).cwiseAbs().maxCoeff());
    }
    bool switched = false;
    if (error <= 1e-3 && sim.time() > t_switch + 0.2) {
      if (next == fruit.size()) break;
      controller.set_target(0, fruit[next].s_star, fruit[next].z_star);
      sim.set_target(0, {fruit[next].base_points, {}});
      for (vpc::Index a = 0; a < 2; ++a) m[static_cast<std::size_t>(a)].s = sim.measure(a).s;
      ++next;
      ++reached;
      switched = true;
      t_switch = sim.time();
    }
    const vpc::StepResult r = controller.step(m, sim.time());
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << "t = " << sim.time() << ": " << r.message;
    EXPECT_LE(r.max_violation, 1e-6);
    EXPECT_LE(r.command[0].cwiseAbs().maxCoeff(), o.velocity_bound_first + 1e-12);
    if (switched) {
      ++switch_steps;
      std::vector<vpc::ArmTask> tasks = s.tasks;
      tasks[0].s_star = fruit[next - 1].s_star;
      tasks[0].z_star = fruit[next - 1].z_star;
      vpc::VpcController cold(tasks, {}, o, deterministic());
      const vpc::StepResult c = cold.step(m, sim.time());
      EXPECT_LE(r.evaluations, c.evaluations) << "switch at t = " << sim.time();
    }
    sim.step(r.command, o.dt);
  }
  EXPECT_EQ(reached, 3);
  EXPECT_EQ(switch_steps, 2);
  EXPECT_GE(controller.counters().resolved_rate_starts, 2 + 2);  // the first step, each switch
}

// Live obstacles: a branch appears between two steps; the controller keeps its plan as the
// warm start, and every row of the new obstacle holds from the next step on.
TEST(VpcController, AnObstacleAddedBetweenStepsKeepsTheWarmStartAndIsAvoided) {
  const TwoPr2Arms s;
  const vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, deterministic());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  const vpc::Obstacle branch = vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "branch");
  const vpc::DistanceSet set({&s.models[0], &s.models[1]}, {branch});
  double closest = 1e9;
  for (int k = 0; k < 100; ++k) {
    if (k == 10) {
      ASSERT_TRUE(controller.has_plan());
      controller.set_obstacles({branch});
      EXPECT_TRUE(controller.has_plan());
    }
    const std::vector<vpc::ArmMeasurement> m = s.measure(sim);
    const long unshifted = controller.counters().unshifted_starts;
    const vpc::StepResult r = controller.step(m, sim.time());
    ASSERT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    if (k == 10) {
      // A warm start: the plan was kept (the unshifted one or the shifted one started the step).
      EXPECT_EQ(controller.counters().resolved_rate_starts, 2);
      (void)unshifted;
    }
    sim.step(r.command, o.dt);
    if (k >= 10) {
      std::vector<const vpc::ArmData<double>*> data = {&sim.data(0), &sim.data(1)};
      vpc::VecX d(set.size());
      vpc::MatX J(set.size(), 14);
      set.compute(data, sim.time(), d, J);
      closest = std::min(closest, d.minCoeff());
    }
  }
  EXPECT_GE(closest, o.d_min - 1e-6);
  EXPECT_LT(closest, o.d_min + 0.05);  // the branch is on the right arm's path
}

// The paper's literal problem is one call away: its cost alone, every row, every input free.
TEST(VpcController, ThePaperExactPresetSolvesTheLiteralProblem) {
  const TwoPr2Arms s;
  vpc::VpcConfiguration paper = vpc::paper_exact();
  EXPECT_EQ(paper.problem.input_weight, 0.0);
  EXPECT_EQ(paper.problem.input_rate_weight, 0.0);
  EXPECT_FALSE(paper.controller.strategy.screening.has_value());
  paper.controller.max_time_s = 30.0;
  vpc::VpcController controller(s.tasks, {}, paper);
  EXPECT_EQ(controller.problem().variables(), 2 * 7 * 5);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::ClosedLoopOptions lo;
  lo.duration = 1.0;
  const auto r = vpc::run_closed_loop(controller, sim, lo);
  expect_safe_loop(r, paper.problem);
  EXPECT_LT(r.records.back().feature_error, 0.5 * r.records.front().feature_error);
  EXPECT_EQ(controller.counters().separated_solves, 0);
  EXPECT_EQ(controller.counters().box_screened_solves, 0);
}

// The closed loop's pick after pick: each arm takes the targets of its sequence in order, moving
// on after it held one for the dwell time; the run converges only once every arm holds its last
// target (not at the switch to it), and every reach time is recorded, in order.
TEST(ClosedLoop, TargetSequencesArePickedInOrderAfterTheDwell) {
  const TwoPr2Arms s;
  const vpc::VecX q_star = vpc::pr2_paper_q_star_5_2();
  std::vector<std::vector<vpc::SequenceTarget>> sequences(2);
  for (int a = 0; a < 2; ++a) {
    for (const double shift : {0.1, -0.1}) {
      vpc::VecX q = pr2_urdf(q_star, a);
      q(0) += shift;
      const vpc::SquareTarget t = target_at(s.models[std::size_t(a)], q);
      sequences[std::size_t(a)].push_back({{t.base_points, {}}, t.s_star, t.z_star});
    }
  }
  vpc::VpcController controller(s.tasks, {}, vpc::VpcOptions{}, deterministic());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::ClosedLoopOptions lo;
  lo.duration = 30.0;
  lo.convergence_tolerance = 1e-3;
  lo.dwell_s = 0.3;
  const vpc::ClosedLoopResult r = vpc::run_closed_loop(controller, sim, lo, {}, sequences);
  ASSERT_TRUE(r.converged) << "final feature error " << r.final_feature_error;
  EXPECT_LE(r.final_feature_error, 1e-3);
  ASSERT_EQ(r.reach_times.size(), 2u);
  for (std::size_t a = 0; a < 2; ++a) {
    ASSERT_EQ(r.reach_times[a].size(), 3u);
    for (std::size_t j = 0; j < 3; ++j) EXPECT_TRUE(std::isfinite(r.reach_times[a][j])) << a << j;
    // The next target is reached only after the dwell on the one before.
    EXPECT_GE(r.reach_times[a][1], r.reach_times[a][0] + lo.dwell_s - 1e-9);
    EXPECT_GE(r.reach_times[a][2], r.reach_times[a][1] + lo.dwell_s - 1e-9);
  }
  EXPECT_EQ(r.records.back().target, (std::vector<int>{2, 2}));
  EXPECT_GE(r.time_to_converge, std::max(r.reach_times[0][2], r.reach_times[1][2]) - 1e-9);
  // The target index only ever steps up by one, and every step of the run was safe.
  for (std::size_t k = 1; k < r.records.size(); ++k) {
    for (std::size_t a = 0; a < 2; ++a) {
      const int d = r.records[k].target[a] - r.records[k - 1].target[a];
      EXPECT_TRUE(d == 0 || d == 1) << "t = " << r.records[k].t;
    }
  }
  expect_safe_loop(r, vpc::VpcOptions{});
  EXPECT_THROW(vpc::run_closed_loop(controller, sim, lo, {},
                                    std::vector<std::vector<vpc::SequenceTarget>>(3)),
               vpc::InvalidArgument);
}

}  // namespace
