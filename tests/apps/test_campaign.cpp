// Tests of the campaign of vpc_campaign (apps/campaign/campaign.hpp) and of the ground-truth checker it
// shares with vpc_run (apps/common/ground_truth.hpp): the scenario generator is a pure function of
// (seed, index) and every start and goal it returns satisfies the constraints, the ground-truth
// violation counters count and agree with the closed loop's records, and runs and campaigns are
// reproducible. The command line is tested through the program (tests/apps/CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/simulator.hpp>

#include "campaign.hpp"
#include "scenario.hpp"

namespace {

namespace vc = vpc::campaign;
namespace app = vpc::app;

// The campaign runs the controller of the paper's files, the library's defaults as section 5.5's
// file takes them, with a deadline of 1 s so that the step budget ends every step and the runs
// repeat on any machine.
TEST(CampaignSettings, AreThoseOfThePaperFiles) {
  const vpc::app::Scenario sc =
      vpc::app::load_scenario(std::string(VPC_SCENARIOS_DIR) + "/5.5-auto-external-collision.yaml");
  const vpc::VpcOptions o = vpc::VpcOptions{};
  const vpc::ControllerOptions c = app::campaign_controller_options();
  EXPECT_DOUBLE_EQ(o.input_weight, sc.controller.input_weight);
  EXPECT_DOUBLE_EQ(o.input_rate_weight, sc.controller.input_rate_weight);
  EXPECT_EQ(o.horizon, sc.controller.horizon);
  EXPECT_EQ(c.solver.max_evaluations, sc.solver.solver.max_evaluations);
  EXPECT_DOUBLE_EQ(c.max_time_s, 1.0);
  EXPECT_DOUBLE_EQ(sc.solver.max_time_s, vpc::ControllerOptions().max_time_s);
  EXPECT_EQ(c.strategy.screening.has_value(), sc.solver.strategy.screening.has_value());
  EXPECT_EQ(c.strategy.arms, sc.solver.strategy.arms);
  EXPECT_EQ(c.max_step_evaluations, sc.solver.max_step_evaluations);
  EXPECT_EQ(c.target_motion.has_value(), sc.solver.target_motion.has_value());
  EXPECT_EQ(c.stall_escape.has_value(), sc.solver.stall_escape.has_value());
}
using vpc::Index;
using vpc::Vec2;
using vpc::Vec3;
using vpc::VecX;

const vc::Robot& robot() {
  static const vc::Robot r = vc::load_pr2(std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf");
  return r;
}

/// A simulator of the two arms with the given targets (or none: a dummy point), at q0 and q1.
vpc::Simulator simulator_at(const VecX& q0,
                            const VecX& q1,
                            std::vector<vpc::SimulatedTarget> targets = {}) {
  if (targets.empty()) targets.assign(2, vpc::SimulatedTarget{{Vec3(2.0, 0.0, 0.0)}, {}});
  vpc::Simulator sim(robot().arms, targets);
  sim.reset({q0, q1});
  return sim;
}

// The arms pan towards each other until they cross (both pans near their inner limit).
VecX crossing(int arm) {
  VecX q = VecX::Zero(7);
  q(0) = arm == 0 ? 0.7 : -0.7;
  q(3) = -0.01;
  q(5) = -0.01;
  return q;
}

// --- Generator -----------------------------------------------------------------------------------

TEST(CampaignGenerator, IsAPureFunctionOfSeedAndIndex) {
  const std::string a = vc::scenario_json(vc::generate_scenario(robot(), 7, 3));
  // Other scenarios drawn in between change nothing.
  for (int i = 0; i < 5; ++i) vc::generate_scenario(robot(), 7, i);
  const std::string b = vc::scenario_json(vc::generate_scenario(robot(), 7, 3));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, vc::scenario_json(vc::generate_scenario(robot(), 7, 4)));
  EXPECT_NE(a, vc::scenario_json(vc::generate_scenario(robot(), 8, 3)));
}

TEST(CampaignGenerator, RandomStreamIsPlatformIndependent) {
  // The uniform numbers come from the raw mt19937_64 output seeded by std::seed_seq, both fully
  // specified by the standard: the first values are fixed.
  vc::Random r1(1, 0), r2(1, 0), r3(1, 1);
  const double u = r1.uniform();
  EXPECT_EQ(u, r2.uniform());
  EXPECT_NE(u, r3.uniform());
  for (int k = 0; k < 1000; ++k) {
    const double v = r1.uniform(-2.0, 3.0);
    EXPECT_GE(v, -2.0);
    EXPECT_LT(v, 3.0);
    const int i = r1.integer(1, 3);
    EXPECT_GE(i, 1);
    EXPECT_LE(i, 3);
    EXPECT_NEAR(r1.unit_vector().norm(), 1.0, 1e-12);
  }
}

// Every generated start and goal satisfies the constraints, checked through the simulator and the
// ground-truth distance set (not the generator's own geometry), and every parameter is in range.
TEST(CampaignGenerator, StartsAndGoalsSatisfyTheConstraints) {
  const vc::GeneratorOptions g;
  const vpc::VpcOptions o = vpc::VpcOptions{};
  const double clear = o.d_min + g.margin - 1e-9;
  int moving = 0, obstacles = 0, targets = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    for (int i = 0; i < 40; ++i) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " scenario " + std::to_string(i));
      const vc::Scenario sc = vc::generate_scenario(robot(), seed, i);
      ASSERT_EQ(sc.q_start.size(), 2u);
      ASSERT_EQ(sc.targets.size(), 2u);
      EXPECT_GE(sc.noise_std, 0.0);
      EXPECT_LE(sc.noise_std, g.noise_max);
      EXPECT_LE(static_cast<int>(sc.obstacles.size()), g.max_obstacles);
      obstacles += static_cast<int>(sc.obstacles.size());
      std::vector<std::vector<VecX>> configs(2);
      for (std::size_t a = 0; a < 2; ++a) {
        const auto& model = robot().arms[a];
        EXPECT_GE(app::joint_margin(model, sc.q_start[a]), 0.0);
        configs[a].push_back(sc.q_start[a]);
        ASSERT_GE(static_cast<int>(sc.targets[a].size()), g.min_targets);
        ASSERT_LE(static_cast<int>(sc.targets[a].size()), g.max_targets);
        VecX q_from = sc.q_start[a];
        for (const vc::TargetSpec& t : sc.targets[a]) {
          ++targets;
          EXPECT_GE(app::joint_margin(model, t.q_goal), 0.0);
          EXPECT_LE((t.q_goal - q_from).cwiseAbs().maxCoeff(), g.max_joint_travel + 1e-12);
          EXPECT_GE(t.side, g.side_min);
          EXPECT_LE(t.side, g.side_max);
          EXPECT_GE(t.depth, g.depth_min);
          EXPECT_LE(t.depth, g.depth_max);
          EXPECT_LE(std::abs(t.depth_error), g.depth_error);
          EXPECT_TRUE((t.z_star().array() > 0).all());
          if (t.moving) {
            ++moving;
            EXPECT_GE(t.amplitude, g.amplitude_min);
            EXPECT_LE(t.amplitude, g.amplitude_max);
            EXPECT_GE(t.frequency, g.frequency_min);
            EXPECT_LE(t.frequency, g.frequency_max);
          }
          // At its goal the camera sees the target (at rest) at S*: S* is reachable.
          std::vector<vpc::SimulatedTarget> ts(2, vpc::SimulatedTarget{t.points, {}});
          VecX other = sc.q_start[1 - a];
          vpc::Simulator at_goal =
              a == 0 ? simulator_at(t.q_goal, other, ts) : simulator_at(other, t.q_goal, ts);
          const vpc::CameraMeasurement m = at_goal.measure(static_cast<Index>(a));
          ASSERT_EQ(m.status, vpc::ProjectionStatus::Ok);
          EXPECT_LE((m.s - t.s_star).cwiseAbs().maxCoeff(), 1e-9);
          // The goal camera is in the shared zone, looking forward.
          const Vec3 p = at_goal.data(static_cast<Index>(a)).base_T_tip.translation();
          EXPECT_TRUE((p.array() >= g.zone_min.array()).all() &&
                      (p.array() <= g.zone_max.array()).all());
          // From where it is approached, every point is in view, well inside the image bounds.
          vpc::Simulator at_from =
              a == 0 ? simulator_at(q_from, other, ts) : simulator_at(other, q_from, ts);
          const vpc::CameraMeasurement f = at_from.measure(static_cast<Index>(a));
          ASSERT_EQ(f.status, vpc::ProjectionStatus::Ok);
          EXPECT_LE(f.s.cwiseAbs().maxCoeff(), g.image_limit + 1e-12);
          EXPECT_GE(f.z.minCoeff(), g.min_point_depth);
          configs[a].push_back(t.q_goal);
          q_from = t.q_goal;
        }
      }
      // Every start/goal of one arm against every start/goal of the other, and the obstacles.
      const app::GroundTruth gt(robot().arms, sc.obstacles, o);
      for (const VecX& q0 : configs[0]) {
        for (const VecX& q1 : configs[1]) {
          const app::TrueState s = gt.measure(simulator_at(q0, q1));
          EXPECT_GE(s.d.arms, clear);
          EXPECT_GE(s.d.min_obstacle(), clear);
          EXPECT_EQ(gt.check_state(s).total(), 0);
        }
      }
    }
  }
  // Every feature of the generator shows up.
  EXPECT_GT(moving, 0);
  EXPECT_GT(obstacles, 0);
  EXPECT_GT(targets, 80);
}

// --- Ground truth --------------------------------------------------------------------------------

TEST(CampaignGroundTruth, CountsEveryKindOfViolation) {
  const vpc::VpcOptions o = vpc::VpcOptions{};
  const VecX q0 = VecX::Zero(7), q1 = VecX::Zero(7);
  {
    // Safe: the paper's q_init, a far obstacle, a command at the bound.
    const app::GroundTruth gt(robot().arms, {vpc::Obstacle::sphere(Vec3(2, 0, 0), 0.0)}, o);
    const app::Violations v = gt.check_state(gt.measure(simulator_at(q0, q1)));
    const app::CommandCheck c =
        gt.check_command({VecX::Constant(7, 0.2), VecX::Constant(7, -0.2)}, 0.0);
    EXPECT_EQ(v.total(), 0);
    EXPECT_EQ(c.violations.total(), 0);
    EXPECT_DOUBLE_EQ(c.max_abs_dq, 0.2);
    EXPECT_FALSE(v.first.has_value());
  }
  {
    // The arms cross.
    const app::GroundTruth gt(robot().arms, {}, o);
    vpc::Simulator sim = simulator_at(crossing(0), crossing(1));
    const app::TrueState s = gt.measure(sim);
    EXPECT_LT(s.d.arms, o.d_min);
    EXPECT_EQ(s.t, sim.time());
    const app::Violations v = gt.check_state(s);
    EXPECT_EQ(v.d_min_arms, 1);
    EXPECT_EQ(v.d_min(), 1);
    EXPECT_EQ(v.total(), 1);
    ASSERT_TRUE(v.first.has_value());
    EXPECT_EQ(v.first->kind, app::ViolationKind::ArmDistance);
    EXPECT_EQ(v.first->value, s.d.arms);
    EXPECT_NE(app::describe(*v.first).find("inter-arm distance"), std::string::npos);
  }
  {
    // An obstacle 5 cm from the right camera, a joint 1e-6 rad beyond its limit, a command
    // 1e-6 rad/s above the bound.
    vpc::Simulator sim = simulator_at(q0, q1);
    const Vec3 cam = sim.data(0).base_T_tip.translation();
    const app::GroundTruth gt(robot().arms, {vpc::Obstacle::sphere(cam + Vec3(0.05, 0, 0), 0.0)},
                              o);
    VecX beyond = q1;
    beyond(3) = robot().arms[1].upper_limits()(3) + 1e-6;
    const app::TrueState s = gt.measure(simulator_at(q0, beyond));
    ASSERT_EQ(s.d.obstacle.size(), 2u);
    EXPECT_LT(s.d.obstacle[0], o.d_min);
    EXPECT_NEAR(s.joint_margin[1], -1e-6, 1e-12);
    app::Violations v = gt.check_state(s);
    EXPECT_EQ(v.d_min_obstacle, 1);
    EXPECT_EQ(v.joint_limits, 1);
    EXPECT_EQ(v.total(), 2);
    EXPECT_EQ(v.first->kind, app::ViolationKind::ObstacleDistance);  // the first checked
    const app::CommandCheck c =
        gt.check_command({VecX::Zero(7), VecX::Constant(7, 0.2 + 1e-6)}, 0.0);
    EXPECT_EQ(c.violations.velocity_bound, 1);
    v += c.violations;
    EXPECT_EQ(v.total(), 3);
    EXPECT_EQ(v.first->kind, app::ViolationKind::ObstacleDistance);
    // Within the tolerances: not counted.
    beyond(3) = robot().arms[1].upper_limits()(3) + 1e-12;
    const app::GroundTruth far(robot().arms, {}, o);
    EXPECT_EQ(far.check_state(far.measure(simulator_at(q0, beyond))).total(), 0);
    EXPECT_EQ(
        far.check_command({VecX::Constant(7, 0.2 + 1e-12), VecX::Zero(7)}, 0.0).violations.total(),
        0);
  }
}

// A command counts once for vpc_campaign (total) and once per arm beyond the bound for vpc_run
// (total_per_arm); a command that is not finite is beyond any bound.
TEST(CampaignGroundTruth, CountsCommandsAndArms) {
  const vpc::VpcOptions o = vpc::VpcOptions{};
  const app::GroundTruth gt(robot().arms, {}, o);
  const app::CommandCheck both =
      gt.check_command({VecX::Constant(7, 0.3), VecX::Constant(7, -0.25)}, 2.5);
  EXPECT_EQ(both.violations.velocity_bound, 1);
  EXPECT_EQ(both.violations.velocity_bound_arms, 2);
  EXPECT_EQ(both.violations.total(), 1);
  EXPECT_EQ(both.violations.total_per_arm(), 2);
  EXPECT_DOUBLE_EQ(both.max_abs_dq, 0.3);
  ASSERT_TRUE(both.violations.first.has_value());
  EXPECT_EQ(both.violations.first->kind, app::ViolationKind::VelocityBound);
  EXPECT_EQ(both.violations.first->t, 2.5);
  EXPECT_EQ(app::describe(*both.violations.first),
            "applied |dq| = 0.300000 rad/s > velocity_bound_first at t = 2.500000 s");
  VecX nan = VecX::Zero(7);
  nan(2) = std::numeric_limits<double>::quiet_NaN();
  const app::CommandCheck bad = gt.check_command({nan, VecX::Zero(7)}, 0.0);
  EXPECT_EQ(bad.violations.velocity_bound, 1);
  EXPECT_TRUE(std::isinf(bad.max_abs_dq));
  // A record adds states, commands and runs: counts add up, extremes stay extremes.
  app::GroundTruthRecord run;
  const app::TrueState s = gt.measure(simulator_at(crossing(0), crossing(1)));
  run.add(s, gt.check_state(s));
  run.add(both);
  EXPECT_EQ(run.violations.total(), 2);
  EXPECT_EQ(run.violations.first->kind, app::ViolationKind::ArmDistance);
  EXPECT_EQ(run.min_d_arms, s.d.arms);
  EXPECT_EQ(run.max_abs_dq, 0.3);
  app::GroundTruthRecord campaign;
  campaign += run;
  campaign += run;
  EXPECT_EQ(campaign.violations.total(), 4);
  EXPECT_EQ(campaign.min_d_arms, s.d.arms);
  EXPECT_EQ(campaign.min_joint_margin, s.min_joint_margin());
}

// The checker measures what the closed loop records as the truth (the same distance pairs, the
// same joint margins), so vpc_run's summary is the records' extremes.
TEST(CampaignGroundTruth, AgreesWithTheClosedLoopRecords) {
  const vpc::app::Scenario sc =
      vpc::app::load_scenario(std::string(VPC_SCENARIOS_DIR) + "/5.4-external-collision.yaml");
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::ArmModel<double>> models;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<VecX> q0;
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    tasks.push_back({*arm.model, arm.target.s_star, arm.target.z_star});
    models.push_back(*arm.model);
    targets.push_back({arm.target.points, {}});
    q0.push_back(arm.q_init);
  }
  vpc::VpcController controller(tasks, sc.obstacles, sc.controller, sc.solver);
  vpc::Simulator sim(models, targets);
  sim.reset(q0);
  const app::GroundTruth gt(models, sc.obstacles, sc.controller);
  vpc::ClosedLoopOptions lo;
  lo.duration = 0.5;
  int records = 0;
  vpc::run_closed_loop(controller, sim, lo, [&](const vpc::LoopRecord& r) {
    const app::TrueState s = gt.measure(sim);
    EXPECT_EQ(s.t, r.t);
    EXPECT_EQ(s.d.arms, r.min_d_arms) << "t = " << r.t;
    EXPECT_EQ(s.d.min_obstacle(), r.min_d_obstacle) << "t = " << r.t;
    EXPECT_EQ(s.min_joint_margin(), r.min_joint_margin) << "t = " << r.t;
    ++records;
  });
  EXPECT_EQ(records, 11);
}

// A run that starts in collision reports it: the counters sit on the run's path, not beside it.
TEST(CampaignRun, ReportsAViolationOfTheGroundTruth) {
  vc::Scenario sc = vc::generate_scenario(robot(), 1, 0);
  sc.q_start = {crossing(0), crossing(1)};
  vc::RunOptions ro;
  ro.duration = 0.1;
  const vc::RunResult r = vc::run_scenario(robot(), sc, ro);
  ASSERT_TRUE(r.ok);
  EXPECT_GT(r.truth.violations.d_min_arms, 0);
  EXPECT_GT(r.truth.violations.total(), 0);
  EXPECT_LT(r.truth.min_d_arms, ro.vpc.d_min);
  const vc::Summary s = vc::summarize({r});
  EXPECT_EQ(s.truth.violations.total(), r.truth.violations.total());
  EXPECT_EQ(s.runs_with_violations, 1);
  const std::string json = vc::campaign_json(s, vc::CampaignConfig{}, 1.0);
  EXPECT_NE(json.find("\"total\": " + std::to_string(r.truth.violations.total())),
            std::string::npos);
  EXPECT_NE(json.find("\"first\": \"inter-arm distance "), std::string::npos);
}

// Runs are reproducible (an evaluation cap bounds each solve) and a campaign does not depend on
// its number of threads.
TEST(CampaignRun, IsReproducibleAndIndependentOfTheThreads) {
  vc::CampaignConfig c;
  c.n = 2;
  c.seed = 1;
  c.run.duration = 0.4;
  c.jobs = 1;
  const std::vector<vc::RunResult> one = vc::run_campaign(robot(), c);
  c.jobs = 2;
  const std::vector<vc::RunResult> two = vc::run_campaign(robot(), c);
  ASSERT_EQ(one.size(), 2u);
  ASSERT_EQ(two.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(one[i].ok) << one[i].error;
    EXPECT_EQ(one[i].index, static_cast<int>(i));
    EXPECT_EQ(two[i].index, static_cast<int>(i));
    EXPECT_GT(one[i].steps, 0);
    EXPECT_EQ(one[i].steps, two[i].steps);
    EXPECT_EQ(one[i].truth.min_d_arms, two[i].truth.min_d_arms);
    EXPECT_EQ(one[i].truth.min_joint_margin, two[i].truth.min_joint_margin);
    EXPECT_EQ(one[i].status_counts, two[i].status_counts);
    ASSERT_EQ(one[i].targets.size(), two[i].targets.size());
    for (std::size_t k = 0; k < one[i].targets.size(); ++k) {
      EXPECT_EQ(one[i].targets[k].final_error, two[i].targets[k].final_error);
      EXPECT_EQ(one[i].targets[k].reached, two[i].targets[k].reached);
    }
    EXPECT_EQ(one[i].truth.violations.total(), 0);
  }
  // Every target is accounted for: reached, or given up with a cause.
  const vc::Summary s = vc::summarize(one);
  EXPECT_EQ(s.runs, 2);
  int causes = 0;
  for (const auto& kv : s.failure_causes) causes += kv.second;
  EXPECT_EQ(s.targets_reached + causes, s.targets);
  const std::string json = vc::campaign_json(s, c, 1.0);
  for (const char* key :
       {"\"runs\"", "\"steps\"", "\"targets\"", "\"violations\"", "\"d_min\"", "\"joint_limits\"",
        "\"velocity_bound\"", "\"success_rate\"", "\"runs_succeeded\"", "\"time_to_converge\"",
        "\"status_counts\"", "\"source_counts\"", "\"step_time_ms\"", "\"failure_causes\"",
        "\"seed\"", "\"n\"", "\"wall_time_s\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // Every status and source the library names is reported, zeros included.
  const auto statuses = vc::known_values<vpc::StepStatus>();
  EXPECT_NE(std::find(statuses.begin(), statuses.end(), vpc::StepStatus::SolverFailure),
            statuses.end());
  for (vpc::StepStatus k : statuses) {
    EXPECT_NE(json.find(std::string("\"") + vpc::to_string(k) + "\": "), std::string::npos);
  }
  EXPECT_EQ(vc::known_values<vpc::CommandSource>().size(), 3u);
  const std::string csv = vc::runs_csv(one);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + one line per run
}

}  // namespace
