// Example 04: both PR2 arms in one shared workspace, with an obstacle (paper sections 5.2-5.4).
//
// Task: from q_init, each camera must reach the pose where its own square target is seen at S*,
// while the arms keep d >= d_min = 0.1 m from each other and from a point obstacle (a branch).
// Every link of one arm is kept away from every link of the other, and from the obstacle, at
// every predicted configuration of the horizon (eq. 16); joints stay inside their limits
// (eq. 14) and features inside the image (eq. 15).
// Usage: 04_two_arm_vpc_pr2 [models_dir] [--reproducible]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

int main(int argc, char** argv) {
  bool reproducible = false;
  std::string models = VPC_MODELS_DIR;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--reproducible") == 0) {
      reproducible = true;
    } else {
      models = argv[i];
    }
  }
  const vpc::VecX q_star = vpc::paper_to_urdf(vpc::pr2_paper_q_star_5_2());
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::ArmModel<double>> arms;
  for (int a = 0; a < 2; ++a) {
    auto arm = vpc::ArmModel<double>::from_urdf_file(
        models + "/pr2_arms.urdf", "torso_lift_link",
        std::string(a == 0 ? "r" : "l") + "_camera_optical_frame");
    vpc::ArmData<double> goal(arm);
    vpc::forward_kinematics(arm, q_star.segment(7 * a, 7), goal);
    const vpc::SquareTarget t = vpc::square_target(goal.base_T_tip, 1.0, 0.1);
    tasks.push_back({arm, t.s_star, t.z_star});
    targets.push_back({t.base_points, {}});
    arms.push_back(arm);
  }
  // A branch above the right arm's path, 0.2 m from it at the start.
  const std::vector<vpc::Obstacle> obstacles = {
      vpc::Obstacle::sphere(vpc::Vec3(0.55, -0.3, 0.2), 0.0, "branch")};

  // The defaults (the paper's figures, a budget of 40 evaluations and a 20 ms deadline per step),
  // with the paper's link segments (Fig. 1); with --reproducible (as ctest runs it) the deadline
  // is out of reach and the budget alone ends every step: the same run on any machine, under any
  // load.
  vpc::VpcOptions options;
  options.collision_model = vpc::CollisionModel::PaperSegments;
  vpc::ControllerOptions controller_options;
  if (reproducible) controller_options.max_time_s = 1.0;
  vpc::VpcController controller(tasks, obstacles, options, controller_options);
  // Reproducible: the deadline read on the thread's CPU time, which other work on the machine
  // does not advance.
  if (reproducible) controller.set_clock(vpc::thread_cpu_seconds);
  vpc::Simulator sim(arms, targets);
  sim.reset({vpc::VecX::Zero(7), vpc::VecX::Zero(7)});
  vpc::ClosedLoopOptions loop;
  loop.duration = 12.0;
  double d_arms = 1e9, d_obstacle = 1e9;
  const auto result = vpc::run_closed_loop(controller, sim, loop, [&](const vpc::LoopRecord& r) {
    d_arms = std::min(d_arms, r.min_d_arms);
    d_obstacle = std::min(d_obstacle, r.min_d_obstacle);
    if (static_cast<int>(r.t * 20 + 0.5) % 20 == 0) {
      std::printf("t = %5.2f s  feature error %.2e  d_arms %.3f m  d_obstacle %.3f m  %.2f ms\n",
                  r.t, r.feature_error, r.min_d_arms, r.min_d_obstacle, 1e3 * r.solve_time_s);
    }
  });
  std::printf("converged: %s at t = %.2f s; smallest distances: arms %.3f m, obstacle %.3f m\n",
              result.converged ? "yes" : "no", result.time_to_converge, d_arms, d_obstacle);
  return result.converged && d_arms >= 0.1 - 1e-6 && d_obstacle >= 0.1 - 1e-6 ? 0 : 1;
}
