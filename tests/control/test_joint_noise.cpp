// Noisy joint measurements (VpcOptions::joint_noise_std): the rows keep a margin inside the joint
// limits and above d_min, the check of the measured state allows as much beyond, and a closed
// loop pressed against a joint limit keeps the true joints inside it while the measured ones
// are noisy; the same loop planned without the margin breaks the limit.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"

namespace {
namespace joint_noise {  // the test files share one unity build: names of their own

using ::testing::HasSubstr;
using vpc::Index;
using vpc::VecX;

constexpr double kSigma = 1e-4;  // rad, about one count of a 16-bit encoder

vpc::VpcOptions noisy(double sigma) {
  vpc::VpcOptions o;
  o.joint_noise_std = sigma;
  return o;
}

// The measured state of the scene at joints q: every arm's true features and depths there.
void set_state(vpc::VpcProblem& p, const vpc::test::ArmScene& s, const std::vector<VecX>& q) {
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(q);
  std::vector<VecX> qs, ss, zs;
  for (Index a = 0; a < sim.arms(); ++a) {
    const vpc::CameraMeasurement cm = sim.measure(a);
    qs.push_back(q[static_cast<std::size_t>(a)]);
    ss.push_back(cm.s);
    zs.push_back(cm.z);
  }
  p.set_state(qs, ss, zs, 0.0);
}

// The arms of §5.3 halfway to their crossing goals: close to each other, so that every distance
// row has a gradient in both arms' joints.
vpc::test::TwoPr2Arms crossing_arms() { return vpc::test::TwoPr2Arms(vpc::pr2_paper_q_star_5_3()); }
std::vector<VecX> halfway() {
  std::vector<VecX> q;
  for (int a = 0; a < 2; ++a) {
    q.push_back(0.5 * vpc::test::pr2_urdf(vpc::pr2_paper_q_star_5_3(), a));
  }
  return q;
}

TEST(JointNoise, TheRowsKeepTheMarginsInsideTheLimitsAndAboveDmin) {
  const vpc::test::TwoPr2Arms s = crossing_arms();
  const std::vector<VecX> q = halfway();
  vpc::VpcProblem exact(s.tasks, {}, noisy(0.0)), margin(s.tasks, {}, noisy(kSigma));
  set_state(exact, s, q);
  set_state(margin, s, q);
  EXPECT_DOUBLE_EQ(exact.joint_margin(), 0.0);
  EXPECT_DOUBLE_EQ(margin.joint_margin(), vpc::detail::kNoiseSigmas * kSigma);
  EXPECT_TRUE(exact.distance_margins().isZero(0.0));

  // The distance of each pair as a function of the measured joints: at x = 0 every predicted
  // state is the measured one, and the first step's distance rows are d_min - d(q).
  const Index nd = exact.distance_set().size();
  ASSERT_GT(nd, 0);
  Index first_distance = -1;
  for (Index r = 0; r < exact.rows() && first_distance < 0; ++r) {
    if (exact.row(r).kind == vpc::RowKind::Distance) first_distance = r;
  }
  const VecX x0 = VecX::Zero(exact.variables());
  const auto distances = [&](const VecX& q14) {
    vpc::VpcProblem p(s.tasks, {}, noisy(0.0));
    set_state(p, s, {q14.head(7), q14.tail(7)});
    return VecX(p.options().d_min - p.evaluate(x0, false).c.segment(first_distance, nd).array());
  };
  VecX q14(14);
  q14 << q[0], q[1];
  const vpc::MatX dd_dq = vpc::test::numerical_jacobian(distances, q14, 1e-6);
  const VecX expected = vpc::detail::kNoiseSigmas * kSigma * dd_dq.rowwise().norm();
  const VecX& got = margin.distance_margins();
  ASSERT_EQ(got.size(), nd);
  for (Index p = 0; p < nd; ++p) {
    EXPECT_NEAR(got(p), expected(p), 1e-6 * expected(p) + 1e-12) << exact.distance_set().label(p);
    EXPECT_GT(got(p), 0.0) << exact.distance_set().label(p);
  }

  // Every joint row is the margin tighter, every distance row its pair's margin; the gradients
  // do not change (the margins are constants of the step).
  const VecX x = VecX::Constant(exact.variables(), 0.01);
  const vpc::Evaluation e = exact.evaluate(x, true);
  const vpc::Evaluation& m = margin.evaluate(x, true);
  for (Index r = 0; r < exact.rows(); ++r) {
    const vpc::RowInfo& info = exact.row(r);
    double shift = 0.0;
    if (info.kind == vpc::RowKind::JointUpper || info.kind == vpc::RowKind::JointLower) {
      shift = margin.joint_margin();
    } else if (info.kind == vpc::RowKind::Distance) {
      shift = got(info.index);
    }
    EXPECT_NEAR(m.c(r) - e.c(r), shift, 1e-12) << exact.row_label(r);
  }
  EXPECT_EQ((m.J - e.J).cwiseAbs().maxCoeff(), 0.0);
}

TEST(JointNoise, TheStateCheckAllowsTheMarginBeyondALimitAndNoMore) {
  vpc::test::ArmScene s;
  const VecX q_star = vpc::test::pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0);
  s.add_arm(vpc::test::pr2_arm("r"), q_star, q_star);
  const double upper = s.models[0].upper_limits()(3);  // the elbow flex
  const double tol = 1e-6, band = vpc::detail::kNoiseSigmas * kSigma;
  vpc::VpcProblem exact(s.tasks, {}, noisy(0.0)), margin(s.tasks, {}, noisy(kSigma));
  VecX q = q_star;
  std::string why;
  q(3) = upper + 0.8 * band;
  set_state(exact, s, {q});
  set_state(margin, s, {q});
  EXPECT_TRUE(margin.state_inside(tol, &why)) << why;
  EXPECT_FALSE(exact.state_inside(tol, &why));
  EXPECT_THAT(why, HasSubstr("r_elbow_flex_joint"));
  q(3) = upper + 1.2 * band;
  set_state(margin, s, {q});
  ASSERT_FALSE(margin.state_inside(tol, &why));
  EXPECT_THAT(why, HasSubstr("r_elbow_flex_joint"));
  EXPECT_THAT(why, HasSubstr("by more than"));
}

TEST(JointNoise, ANegativeOrNonFiniteNoiseIsRefusedByName) {
  const vpc::test::TwoPr2Arms s;
  for (const double bad :
       {-1e-4, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      vpc::VpcProblem p(s.tasks, {}, noisy(bad));
      ADD_FAILURE() << "accepted joint_noise_std = " << bad;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_THAT(e.what(), HasSubstr("joint_noise_std"));
      EXPECT_THAT(e.what(), HasSubstr(">= 0 rad"));
    }
  }
}

TEST(JointNoise, ANoiseWhoseMarginsLeaveNoRoomInsideAJointIsRefusedNamingTheJoint) {
  const vpc::test::TwoPr2Arms s;
  try {  // 5 x 0.5 rad inside each limit: more than the shoulder pan's range of 3 rad allows
    vpc::VpcProblem p(s.tasks, {}, noisy(0.5));
    ADD_FAILURE() << "accepted joint_noise_std = 0.5";
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("arm 1: joint_noise_std = 0.5"));
    EXPECT_THAT(e.what(), HasSubstr("r_shoulder_pan_joint"));
    EXPECT_THAT(e.what(), HasSubstr("expected a noise below 0.3 rad"));
  }
  vpc::VpcOptions o = noisy(0.5);
  o.joint_limits = false;  // no joint rows: no margin to fit
  EXPECT_NO_THROW(vpc::VpcProblem(s.tasks, {}, o));
}

// What a loop pressed against a joint limit did, in the simulator's ground truth.
struct PressedRun {
  double min_true_margin = std::numeric_limits<double>::infinity();  // rad, every joint
  int state_infeasible = 0;
  double final_error = 0.0;
  double start_error = 0.0;
};

// The right arm of §5.2, its shoulder pan's upper limit narrowed to 0.05 rad short of the goal
// (the rest as the URDF has it), so that the pan ends pressed against it while the other joints
// bring the image error down as far as they can; its measured joints carry Gaussian noise of
// kSigma. The controller plans for `planned` (VpcOptions::joint_noise_std).
PressedRun pressed_against_the_pan_limit(double planned) {
  const VecX q_star = vpc::test::pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0);
  vpc::ChainDescription chain = vpc::test::pr2_arm("r").chain();
  chain.joints[0].upper = q_star(0) - 0.05;
  const vpc::ArmModel<double> model(chain);
  VecX q_start = q_star;
  q_start(0) -= 0.25;
  vpc::test::ArmScene s;
  s.add_arm(model, q_start, q_star);
  const vpc::VpcOptions o = noisy(planned);
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;  // an evaluation cap, not the clock: the same path on any machine
  co.solver.max_evaluations = 60;
  vpc::VpcController controller(s.tasks, {}, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::FaultOptions f;
  f.joint_noise_std = kSigma;
  vpc::FaultInjector noise(f, {4}, 11);
  std::vector<vpc::ArmMeasurement> m;
  PressedRun run;
  for (int k = 0; k < 160; ++k) {  // 8 s: about 1.5 s to the limit, the rest pressed on it
    for (Index i = 0; i < model.dof(); ++i) {
      if (model.is_continuous(i)) continue;
      run.min_true_margin = std::min({run.min_true_margin, sim.q(0)(i) - model.lower_limits()(i),
                                      model.upper_limits()(i) - sim.q(0)(i)});
    }
    const double error = (sim.measure(0).s - s.tasks[0].s_star).cwiseAbs().maxCoeff();
    if (k == 0) run.start_error = error;
    run.final_error = error;
    noise.measure(sim, m);
    const vpc::StepResult r = controller.step(m, sim.time());
    if (r.status == vpc::StepStatus::StateInfeasible) ++run.state_infeasible;
    EXPECT_LE(r.command[0].cwiseAbs().maxCoeff(), o.velocity_bound_first + 1e-12);
    sim.step(r.command, o.dt);
  }
  return run;
}

TEST(JointNoise, AnArmPressedAgainstALimitKeepsItsTrueJointsInsideWithTheMargin) {
  const PressedRun told = pressed_against_the_pan_limit(kSigma);
  EXPECT_GE(told.min_true_margin, -1e-9);
  EXPECT_EQ(told.state_infeasible, 0);
  EXPECT_LT(told.final_error, 0.2 * told.start_error);  // it went as far as the limit allows

  // Planned as exact, the same noise takes the true elbow beyond its limit and a measured state
  // beyond it stops the arm.
  const PressedRun untold = pressed_against_the_pan_limit(0.0);
  EXPECT_LT(untold.min_true_margin, -kSigma);
  EXPECT_GT(untold.state_infeasible, 0);
}

}  // namespace joint_noise
}  // namespace
