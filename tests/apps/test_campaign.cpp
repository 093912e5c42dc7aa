// Tests of apps/campaign.hpp (vpc_campaign): the scenario generator is a pure function of
// (seed, index) and every start and goal it returns satisfies the constraints, the ground-truth
// violation counters count, runs and campaigns are reproducible, and the command line is checked.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/simulation/simulator.hpp>

#include "campaign.hpp"
#include "scenario.hpp"

namespace {

namespace vc = vpc::campaign;

// The campaign runs the controller of the paper's files: the same added cost terms, evaluation
// cap, time budget and screening as section 5.5's file.
TEST(CampaignSettings, AreThoseOfThePaperFiles) {
  const vpc::app::Scenario sc =
      vpc::app::load_scenario(std::string(VPC_SCENARIOS_DIR) + "/5.5-auto-external-collision.yaml");
  const vpc::VpcOptions o = vc::paper_vpc_options();
  const vpc::ControllerOptions c = vc::paper_controller_options();
  EXPECT_DOUBLE_EQ(o.input_weight, sc.controller.input_weight);
  EXPECT_DOUBLE_EQ(o.input_rate_weight, sc.controller.input_rate_weight);
  EXPECT_EQ(o.horizon, sc.controller.horizon);
  EXPECT_EQ(c.solver.max_evaluations, sc.solver.solver.max_evaluations);
  EXPECT_DOUBLE_EQ(c.solver.max_time_s, sc.solver.solver.max_time_s);
  EXPECT_EQ(c.screening, sc.solver.screening);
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
  const vpc::VpcOptions o = vc::paper_vpc_options();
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
        EXPECT_GE(vc::joint_margin(model, sc.q_start[a]), 0.0);
        configs[a].push_back(sc.q_start[a]);
        ASSERT_GE(static_cast<int>(sc.targets[a].size()), g.min_targets);
        ASSERT_LE(static_cast<int>(sc.targets[a].size()), g.max_targets);
        VecX q_from = sc.q_start[a];
        for (const vc::TargetSpec& t : sc.targets[a]) {
          ++targets;
          EXPECT_GE(vc::joint_margin(model, t.q_goal), 0.0);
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
      const vc::GroundTruth gt(robot().arms, sc.obstacles, o);
      for (const VecX& q0 : configs[0]) {
        for (const VecX& q1 : configs[1]) {
          const vc::TrueState s = gt.measure(simulator_at(q0, q1));
          EXPECT_GE(s.d.arms, clear);
          EXPECT_GE(s.d.min_obstacle(), clear);
          vc::Violations v;
          EXPECT_EQ(gt.check_state(s, 0.0, &v), 0);
          EXPECT_EQ(v.total(), 0);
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
  const vpc::VpcOptions o = vc::paper_vpc_options();
  const VecX q0 = VecX::Zero(7), q1 = VecX::Zero(7);
  {
    // Safe: the paper's q_init, a far obstacle, a command at the bound.
    const vc::GroundTruth gt(robot().arms, {vpc::Obstacle::sphere(Vec3(2, 0, 0), 0.0)}, o);
    vc::Violations v;
    EXPECT_EQ(gt.check_state(gt.measure(simulator_at(q0, q1)), 0.0, &v), 0);
    EXPECT_EQ(gt.check_command({VecX::Constant(7, 0.2), VecX::Constant(7, -0.2)}, 0.0, &v), 0);
    EXPECT_EQ(v.total(), 0);
    EXPECT_TRUE(v.first.empty());
  }
  {
    // The arms cross.
    const vc::GroundTruth gt(robot().arms, {}, o);
    vc::Violations v;
    const vc::TrueState s = gt.measure(simulator_at(crossing(0), crossing(1)));
    EXPECT_LT(s.d.arms, o.d_min);
    EXPECT_EQ(gt.check_state(s, 1.5, &v), 1);
    EXPECT_EQ(v.d_min_arms, 1);
    EXPECT_EQ(v.d_min(), 1);
    EXPECT_EQ(v.total(), 1);
    EXPECT_NE(v.first.find("inter-arm"), std::string::npos);
  }
  {
    // An obstacle 5 cm from the right camera, a joint 1e-6 rad beyond its limit, a command
    // 1e-6 rad/s above the bound.
    vpc::Simulator sim = simulator_at(q0, q1);
    const Vec3 cam = sim.data(0).base_T_tip.translation();
    const vc::GroundTruth gt(robot().arms, {vpc::Obstacle::sphere(cam + Vec3(0.05, 0, 0), 0.0)}, o);
    VecX beyond = q1;
    beyond(3) = robot().arms[1].upper_limits()(3) + 1e-6;
    vc::Violations v;
    EXPECT_EQ(gt.check_state(gt.measure(simulator_at(q0, beyond)), 0.0, &v), 2);
    EXPECT_EQ(v.d_min_obstacle, 1);
    EXPECT_EQ(v.joint_limits, 1);
    EXPECT_EQ(gt.check_command({VecX::Zero(7), VecX::Constant(7, 0.2 + 1e-6)}, 0.0, &v), 1);
    EXPECT_EQ(v.velocity_bound, 1);
    EXPECT_EQ(v.total(), 3);
    // Within the tolerances: not counted.
    beyond(3) = robot().arms[1].upper_limits()(3) + 1e-12;
    vc::Violations w;
    const vc::GroundTruth far(robot().arms, {}, o);
    EXPECT_EQ(far.check_state(far.measure(simulator_at(q0, beyond)), 0.0, &w), 0);
    EXPECT_EQ(far.check_command({VecX::Constant(7, 0.2 + 1e-12), VecX::Zero(7)}, 0.0, &w), 0);
    EXPECT_EQ(w.total(), 0);
  }
}

// A run that starts in collision reports it: the counters sit on the run's path, not beside it.
TEST(CampaignRun, ReportsAViolationOfTheGroundTruth) {
  vc::Scenario sc = vc::generate_scenario(robot(), 1, 0);
  sc.q_start = {crossing(0), crossing(1)};
  vc::RunOptions ro;
  ro.duration = 0.1;
  const vc::RunResult r = vc::run_scenario(robot(), sc, ro);
  ASSERT_TRUE(r.ok);
  EXPECT_GT(r.violations.d_min_arms, 0);
  EXPECT_GT(r.violations.total(), 0);
  EXPECT_LT(r.min_d_arms, ro.vpc.d_min);
  const vc::Summary s = vc::summarize({r});
  EXPECT_EQ(s.violations.total(), r.violations.total());
  EXPECT_EQ(s.runs_with_violations, 1);
  const std::string json = vc::campaign_json(s, vc::CampaignConfig{}, 1.0);
  EXPECT_NE(json.find("\"total\": " + std::to_string(r.violations.total())), std::string::npos);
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
    EXPECT_EQ(one[i].min_d_arms, two[i].min_d_arms);
    EXPECT_EQ(one[i].min_joint_margin, two[i].min_joint_margin);
    EXPECT_EQ(one[i].status_counts, two[i].status_counts);
    ASSERT_EQ(one[i].targets.size(), two[i].targets.size());
    for (std::size_t k = 0; k < one[i].targets.size(); ++k) {
      EXPECT_EQ(one[i].targets[k].final_error, two[i].targets[k].final_error);
      EXPECT_EQ(one[i].targets[k].reached, two[i].targets[k].reached);
    }
    EXPECT_EQ(one[i].violations.total(), 0);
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

// --- Command line --------------------------------------------------------------------------------

bool parse(const std::vector<std::string>& args, vc::CliOptions* o, std::string* error) {
  *o = vc::CliOptions{};
  error->clear();
  return vc::parse_cli(args, o, error);
}

TEST(CampaignCli, ReadsEveryOption) {
  vc::CliOptions o;
  std::string error;
  ASSERT_TRUE(parse({"--n", "12", "--seed", "18446744073709551615", "--jobs", "3", "--out", "d",
                     "--duration", "2.5", "--only", "4", "--model", "m.urdf", "--quiet"},
                    &o, &error))
      << error;
  EXPECT_EQ(o.n, 12);
  EXPECT_EQ(o.seed, 18446744073709551615ull);
  EXPECT_EQ(o.jobs, 3);
  EXPECT_EQ(o.out, "d");
  EXPECT_EQ(o.duration, 2.5);
  EXPECT_EQ(o.only, 4);
  EXPECT_EQ(o.model, "m.urdf");
  EXPECT_TRUE(o.quiet);
  ASSERT_TRUE(parse({}, &o, &error));
  EXPECT_EQ(o.n, 1000);
  EXPECT_EQ(o.out, "results/campaign");
  EXPECT_EQ(o.only, -1);
}

TEST(CampaignCli, RejectsBadArgumentsWithOneClearLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--n", "0"}, "--n: expected an integer >= 1, got '0'"},
      {{"--n", "abc"}, "--n: expected an integer >= 1, got 'abc'"},
      {{"--n", "5x"}, "--n: expected an integer >= 1"},
      {{"--n"}, "--n needs a value"},
      {{"--jobs", "0"}, "--jobs: expected an integer in [1, 4096]"},
      {{"--seed", "-1"}, "--seed: expected an integer in [0, 2^64)"},
      {{"--seed", "99999999999999999999"}, "--seed: expected an integer"},
      {{"--duration", "0"}, "--duration: expected seconds per target in (0, 600]"},
      {{"--duration", "nan"}, "--duration: expected seconds"},
      {{"--only", "-2"}, "--only: expected a run index >= 0"},
      {{"--out", "--quiet"}, "--out: expected a path"},
      {{"--frobnicate"}, "unknown option '--frobnicate'"},
      {{"extra"}, "unknown option 'extra'"},
  };
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(args[0]);
    vc::CliOptions o;
    std::string error;
    EXPECT_FALSE(parse(args, &o, &error));
    EXPECT_NE(error.find(expected), std::string::npos) << error;
    EXPECT_EQ(error.rfind("vpc_campaign: ", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

}  // namespace
