// The classical IBVS baseline (control/ibvs_controller.hpp): its command is the resolved rate cut
// to the first input's bound, it converges where nothing is in the way, and it handles no
// constraint: on the paper's section 5.4 it passes the branch closer than d_min, where VPC does
// not.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace {

using vpc::test::TwoPr2Arms;

// What a closed loop of a controller (VPC or IBVS) did, in the simulator's ground truth.
struct Outcome {
  double closest_obstacle = 1e9;  // smallest arm-obstacle distance, m
  double joint_margin = 1e9;      // smallest distance of a joint inside its limits (< 0: beyond)
  double error = 1e9;             // last feature error
};

template <typename Controller>
Outcome run(Controller& c,
            const TwoPr2Arms& s,
            const std::vector<vpc::VecX>& q0,
            const vpc::Obstacle& branch,
            double seconds) {
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(q0);
  const vpc::DistanceSet set({&s.models[0], &s.models[1]}, {branch});
  Outcome o;
  for (double t = 0.0; t < seconds; t += 0.05) {
    const std::vector<vpc::ArmMeasurement> m = s.measure(sim);
    o.error = 0.0;
    for (std::size_t a = 0; a < 2; ++a) {
      o.error = std::max(o.error, (m[a].s - s.tasks[a].s_star).cwiseAbs().maxCoeff());
    }
    if (o.error <= 1e-4) break;
    const vpc::StepResult r = c.step(m, sim.time());
    EXPECT_EQ(r.source, vpc::CommandSource::Solution) << r.message;
    for (const vpc::VecX& dq : r.command) EXPECT_LE(dq.cwiseAbs().maxCoeff(), 0.2 + 1e-12);
    sim.step(r.command, 0.05);
    vpc::VecX d(set.size());
    vpc::MatX J(set.size(), 14);
    set.compute({&sim.data(0), &sim.data(1)}, sim.time(), d, J);
    o.closest_obstacle = std::min(o.closest_obstacle, d.tail(8).minCoeff());  // arm-obstacle
    for (vpc::Index a = 0; a < 2; ++a) {
      const vpc::ArmModel<double>& arm = s.models[std::size_t(a)];
      for (vpc::Index i = 0; i < 7; ++i) {
        if (arm.is_continuous(i)) continue;
        o.joint_margin = std::min({o.joint_margin, sim.q(a)(i) - arm.lower_limits()(i),
                                   arm.upper_limits()(i) - sim.q(a)(i)});
      }
    }
  }
  return o;
}

// Section 5.5: IBVS (on the file's z*, as scripts/main.sh runs it) leaves the joint limits and
// passes the branch within d_min, and stalls; VPC with the defaults converges with every
// constraint held.
TEST(IbvsController, HandlesNoConstraintWhereVpcHoldsThemAll) {
  const TwoPr2Arms s(vpc::pr2_paper_q_star_5_5(), vpc::pr2_paper_q_init_5_5());
  const vpc::Obstacle branch = vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0);
  vpc::IbvsController ibvs(s.tasks, vpc::test::section5_options());
  const Outcome i = run(ibvs, s, s.q0, branch, 20.0);
  EXPECT_LT(i.joint_margin, -0.1);
  EXPECT_LT(i.closest_obstacle, 0.1);
  EXPECT_GT(i.error, 1e-2);
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;
  vpc::VpcController vpc_controller(s.tasks, {branch}, vpc::VpcOptions{}, co);
  const Outcome v = run(vpc_controller, s, s.q0, branch, 20.0);
  EXPECT_LE(v.error, 1e-4);
  EXPECT_GE(v.closest_obstacle, 0.1 - 1e-6);
  EXPECT_GE(v.joint_margin, -1e-9);
  RecordProperty("ibvs_closest_obstacle_mm", static_cast<int>(1e3 * i.closest_obstacle));
  RecordProperty("ibvs_joint_margin_mrad", static_cast<int>(1e3 * i.joint_margin));
}

// Started near its goal, with nothing in the way, IBVS on z* converges. (On the measured depth
// it is slower here: the left arm's error falls from 0.29 to 0.17 in 15 s.)
TEST(IbvsController, ConvergesNearItsGoal) {
  const vpc::VecX q_star = vpc::paper_to_urdf(vpc::pr2_paper_q_star_5_2());
  const TwoPr2Arms s;
  const std::vector<vpc::VecX> q0 = {q_star.head(7) + vpc::VecX::Constant(7, -0.05),
                                     q_star.tail(7) + vpc::VecX::Constant(7, -0.05)};
  vpc::IbvsController ibvs(s.tasks, vpc::test::section5_options());
  const Outcome i = run(ibvs, s, q0, vpc::Obstacle::sphere(vpc::Vec3(3, 0, 0), 0.0), 15.0);
  EXPECT_LE(i.error, 1e-4);
}

TEST(IbvsController, ItsCommandIsTheResolvedRateAndABadMeasurementIsAStatus) {
  const TwoPr2Arms s;
  vpc::IbvsOptions io;
  io.gain = 2.0;
  vpc::IbvsController ibvs(s.tasks, vpc::VpcOptions{}, io);  // the measured depth
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  const vpc::StepResult r = ibvs.step(m, 0.0);
  vpc::ResolvedRate rr(s.models[1], 4);
  EXPECT_EQ(r.command[1], rr.command(m[1].q, m[1].s, m[1].z, s.tasks[1].s_star, 2.0, 0.2));
  EXPECT_EQ(r.status, vpc::StepStatus::Solved);
  m[0].s(2) = NAN;
  const vpc::StepResult bad = ibvs.step(m, 0.0);
  EXPECT_EQ(bad.status, vpc::StepStatus::InvalidInput);
  EXPECT_NE(bad.message.find("arm 1: s[2] = nan"), std::string::npos) << bad.message;
  EXPECT_EQ(bad.command[0].norm() + bad.command[1].norm(), 0.0);
  io.gain = 0.0;
  EXPECT_THROW(vpc::IbvsController(s.tasks, vpc::VpcOptions{}, io), vpc::InvalidArgument);
  // Live targets, as VpcController's.
  ibvs.set_target(0, s.tasks[1].s_star, s.tasks[1].z_star);
  EXPECT_EQ(ibvs.task(0).s_star, s.tasks[1].s_star);
  EXPECT_THROW(ibvs.set_target(0, vpc::VecX::Zero(6), vpc::VecX::Ones(3)), vpc::InvalidArgument);
}

}  // namespace
