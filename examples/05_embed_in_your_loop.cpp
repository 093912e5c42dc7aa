// Example 05: vpc inside your own control loop, with the library's default options.
//
// Task: two PR2 arms, each with a camera at its end effector, bring the four corners of a square
// target to where a reference image has them (the paper's section 5.2, 5.3, 5.4 or 5.5 setup),
// while the arms keep d >= 0.1 m from each other and from a branch, and every joint stays inside
// its limits. Each period your robot gives its joint angles, your camera gives the corners in
// pixels and their depths; the pixels are converted to normalised coordinates through the camera
// intrinsics, vpc returns joint velocities, and every status is handled. (A camera that measures
// no depth sets VpcOptions::depth = vpc::DepthPolicy::Desired: the target's z* stands in.) No vpc
// simulator is used: "your robot" and "your camera" are the two small structs below (joints
// integrated from the commands, the corners projected through pinhole intrinsics); replace them by
// your drivers.
//
// Usage: 05_embed_in_your_loop [5.2|5.3|5.4|5.5] [models_dir] [--reproducible]
// Prints the convergence time, the step times (median, slowest) and the constraint checks.
// With --reproducible (as ctest runs it) the deadline is out of reach, so that the step budget
// alone ends every step: the same run on any machine, under any load.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <vpc/vpc.hpp>

namespace {

const auto kCamera = vpc::PixelIntrinsics<double>::make(500, 500, 320, 240);  // 640 x 480

struct YourRobot {  // joint states in, velocity commands out
  std::vector<vpc::VecX> q;
  void apply(const std::vector<vpc::VecX>& dq, double dt) {
    for (std::size_t a = 0; a < q.size(); ++a) q[a] += dt * dq[a];
  }
};

struct YourCamera {  // a 0.1 m square 1 m in front of the camera at the goal, seen in pixels
  vpc::ArmModel<double> arm;
  std::vector<vpc::Vec3> corners;  // in the robot's base frame
  YourCamera(vpc::ArmModel<double> model, const vpc::VecX& q_goal) : arm(std::move(model)) {
    vpc::ArmData<double> goal(arm);
    vpc::forward_kinematics(arm, q_goal, goal);
    for (const auto& c : {vpc::Vec3(-0.05, -0.05, 1), vpc::Vec3(0.05, -0.05, 1),
                          vpc::Vec3(0.05, 0.05, 1), vpc::Vec3(-0.05, 0.05, 1)}) {
      corners.push_back(goal.base_T_tip * c);
    }
  }
  std::vector<vpc::Vec2> pixels(const vpc::VecX& q) const {
    vpc::ArmData<double> now(arm);
    vpc::forward_kinematics(arm, q, now);
    std::vector<vpc::Vec2> px(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) {
      kCamera.project_to_pixels(now.base_T_tip.inverse() * corners[i], &px[i]);
    }
    return px;
  }
  // The depth of each corner: a depth camera's, or an estimate from the square's known side.
  vpc::VecX depths(const vpc::VecX& q) const {
    vpc::ArmData<double> now(arm);
    vpc::forward_kinematics(arm, q, now);
    vpc::VecX z(static_cast<vpc::Index>(corners.size()));
    for (std::size_t i = 0; i < corners.size(); ++i) {
      z(static_cast<vpc::Index>(i)) = (now.base_T_tip.inverse() * corners[i]).z();
    }
    return z;
  }
};

vpc::VecX normalised(const std::vector<vpc::Vec2>& px) {
  vpc::VecX s(2 * static_cast<vpc::Index>(px.size()));
  for (std::size_t i = 0; i < px.size(); ++i) s.segment<2>(2 * i) = kCamera.to_normalized(px[i]);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  bool reproducible = false;
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--reproducible") == 0) {
      reproducible = true;
    } else {
      args.emplace_back(argv[i]);
    }
  }
  const std::string section = args.size() > 0 ? args[0] : "5.2";
  const std::string models = args.size() > 1 ? args[1] : VPC_MODELS_DIR;
  vpc::VecX q_init = vpc::pr2_paper_q_init(), q_star = vpc::pr2_paper_q_star_5_2();
  if (section == "5.3") q_star = vpc::pr2_paper_q_star_5_3();
  if (section == "5.5") q_init = vpc::pr2_paper_q_init_5_5(), q_star = vpc::pr2_paper_q_star_5_5();
  q_init = vpc::paper_to_urdf(q_init);
  q_star = vpc::paper_to_urdf(q_star);
  std::vector<vpc::Obstacle> branch;  // the paper's obstacle of sections 5.4 and 5.5
  if (section == "5.4" || section == "5.5") {
    branch.push_back(vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "branch"));
  }

  YourRobot robot;
  std::vector<YourCamera> cameras;
  std::vector<vpc::ArmTask> tasks;
  for (int a = 0; a < 2; ++a) {
    auto arm = vpc::ArmModel<double>::from_urdf_file(
        models + "/pr2_arms.urdf", "torso_lift_link",
        std::string(a == 0 ? "r" : "l") + "_camera_optical_frame");
    cameras.emplace_back(arm, q_star.segment(7 * a, 7));
    robot.q.push_back(q_init.segment(7 * a, 7));
    // The goal: the corners where the reference image has them, at 1 m.
    tasks.push_back({arm, normalised(cameras[a].pixels(q_star.segment(7 * a, 7))),
                     vpc::VecX::Constant(4, 1.0)});
  }

  // The default options, with the paper's link segments (Fig. 1: section 5's figures), as on a
  // robot: each step ends at its budget of 40 evaluations, or at its 20 ms deadline on a core
  // delayed by other work. A reproducible run puts the deadline out of reach, so that only the
  // budget ends a step.
  vpc::VpcOptions options;
  options.collision_model = vpc::CollisionModel::PaperSegments;
  vpc::ControllerOptions controller_options;
  if (reproducible) controller_options.max_time_s = 1.0;
  vpc::VpcController controller(tasks, branch, options, controller_options);
  // Reproducible: the deadline read on the thread's CPU time, which other work on the machine
  // does not advance.
  if (reproducible) controller.set_clock(vpc::thread_cpu_seconds);
  const double dt = controller.problem().options().dt;
  const vpc::DistanceSet check({&tasks[0].model, &tasks[1].model}, branch);
  std::vector<vpc::ArmMeasurement> m(2);
  vpc::StepResult r;  // reused: a step after the first allocates nothing
  std::vector<double> times;
  int violations = 0, late = 0, fallbacks = 0, held = 0;
  double t = 0.0, converged_at = -1.0;
  for (; t < 25.0; t += dt) {
    double error = 0.0;
    for (std::size_t a = 0; a < 2; ++a) {
      m[a].q = robot.q[a];
      m[a].s = normalised(cameras[a].pixels(robot.q[a]));
      m[a].z = cameras[a].depths(robot.q[a]);
      error = std::max(error, (m[a].s - tasks[a].s_star).cwiseAbs().maxCoeff());
    }
    if (error <= 1e-4) {
      converged_at = t;
      break;
    }
    controller.step(m, t, r);
    times.push_back(r.solve_time_s);
    switch (r.status) {
      case vpc::StepStatus::Solved:
      case vpc::StepStatus::TerminalInfeasible:  // safe; the goal is beyond this horizon
        break;
      case vpc::StepStatus::TimeBudgetHit:  // the deadline stopped the solver: still safe
        ++late;
        break;
      case vpc::StepStatus::Infeasible:
      case vpc::StepStatus::SolverFailure:  // r.source: the rest of the last plan, or zero
        ++fallbacks;
        break;
      case vpc::StepStatus::TargetLost:  // a target unseen too long: its arm holds, others go on
        ++held;
        break;
      case vpc::StepStatus::InvalidInput:     // a sensor fault: the command is zero
      case vpc::StepStatus::StateInfeasible:  // already outside a constraint: zero
        std::printf("stopped at t = %.2f s: %s\n", t, r.message.c_str());
        return 2;
    }
    robot.apply(r.command, dt);
    // Your own safety monitor: the true distances and joint limits after the move.
    std::vector<vpc::ArmData<double>> data;
    for (std::size_t a = 0; a < 2; ++a) {
      data.emplace_back(tasks[a].model);
      vpc::forward_kinematics(tasks[a].model, robot.q[a], data.back());
      const vpc::ArmModel<double>& arm = tasks[a].model;
      if ((robot.q[a].array() > arm.upper_limits().array() + 1e-9).any() ||
          (robot.q[a].array() < arm.lower_limits().array() - 1e-9).any()) {
        ++violations;
      }
    }
    vpc::VecX d(check.size());
    vpc::MatX J(check.size(), 14);
    check.compute({&data[0], &data[1]}, t + dt, d, J);
    if (d.size() > 0 && d.minCoeff() < 0.1 - 1e-6) ++violations;
  }
  std::sort(times.begin(), times.end());
  std::printf(
      "%s: %s at t = %.2f s; step median %.2f ms, slowest %.2f ms over %zu steps; "
      "%d deadline hits, %d fallbacks, %d holds, %d violations\n",
      section.c_str(), converged_at >= 0 ? "converged" : "not converged", t,
      1e3 * times[times.size() / 2], 1e3 * times.back(), times.size(), late, fallbacks, held,
      violations);
  return converged_at >= 0 && violations == 0 ? 0 : 1;
}
