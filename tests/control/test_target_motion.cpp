// A swaying target (a fruit on a branch): with ControllerOptions::target_motion the controller
// estimates the target's own image velocity and its predictions carry it, so the camera tracks
// the target with a smaller error than with the static model, and every constraint still holds.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace {

constexpr double kSwayAmplitude = 0.03;  // m, across the optical axis
constexpr double kSwayHz = 0.3;

// RMS and largest max|s - s*| of the right PR2 arm tracking a square that sways 3 cm at 0.3 Hz,
// from the goal pose, over t in [2 s, 8 s] (after the start-up transient).
struct TrackingError {
  double rms = 0.0;
  double worst = 0.0;
  double min_joint_margin = 0.0;
  double max_dq = 0.0;
};

TrackingError track_swaying_target(bool estimate_motion) {
  const vpc::ArmModel<double> arm = vpc::test::pr2_arm("r");
  const vpc::VecX q_goal = vpc::test::pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0);
  const vpc::SquareTarget t = vpc::test::target_at(arm, q_goal);
  vpc::ArmData<double> goal(arm);
  vpc::forward_kinematics(arm, q_goal, goal);
  const vpc::Vec3 across = goal.base_T_tip.linear().col(0);  // the camera's x axis in F_b
  vpc::SimulatedTarget target{t.base_points, [across](double time) {
                                vpc::Pose p = vpc::Pose::Identity();
                                p.translation() =
                                    kSwayAmplitude * std::sin(2 * M_PI * kSwayHz * time) * across;
                                return p;
                              }};
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;  // an evaluation cap, not wall time: the same run on any machine
  co.solver.max_evaluations = 60;
  if (estimate_motion) co.target_motion = vpc::TargetMotion{};
  vpc::VpcController controller({{arm, t.s_star, t.z_star}}, {}, vpc::VpcOptions{}, co);
  vpc::Simulator sim({arm}, {target});
  sim.reset({q_goal});
  vpc::ClosedLoopOptions lo;
  lo.duration = 8.0;
  lo.stop_when_converged = false;
  const vpc::ClosedLoopResult r = vpc::run_closed_loop(controller, sim, lo);
  TrackingError e;
  e.min_joint_margin = INFINITY;
  int n = 0;
  for (const vpc::LoopRecord& rec : r.records) {
    e.min_joint_margin = std::min(e.min_joint_margin, rec.min_joint_margin);
    for (const vpc::VecX& dq : rec.dq) e.max_dq = std::max(e.max_dq, dq.cwiseAbs().maxCoeff());
    if (rec.t < 2.0) continue;
    e.rms += rec.feature_error * rec.feature_error;
    e.worst = std::max(e.worst, rec.feature_error);
    ++n;
  }
  EXPECT_GT(n, 100);
  e.rms = std::sqrt(e.rms / std::max(n, 1));
  return e;
}

TEST(TargetMotion, TrackingErrorOfASwayingTargetFallsAgainstTheStaticModel) {
  const TrackingError fixed = track_swaying_target(false);
  const TrackingError moving = track_swaying_target(true);
  std::printf(
      "[ sway     ] tracking error over 2-8 s: static model RMS %.2e (worst %.2e), "
      "target motion RMS %.2e (worst %.2e)\n",
      fixed.rms, fixed.worst, moving.rms, moving.worst);
  // The sway moves the image by about 3e-2: both track it, the estimate with a smaller lag.
  EXPECT_LT(fixed.rms, 3e-2);
  EXPECT_LT(moving.rms, 0.7 * fixed.rms);
  EXPECT_LT(moving.worst, fixed.worst);
  for (const TrackingError& e : {fixed, moving}) {
    EXPECT_GE(e.min_joint_margin, -1e-9);
    EXPECT_LE(e.max_dq, vpc::VpcOptions{}.velocity_bound_first + 1e-9);
  }
}

}  // namespace
