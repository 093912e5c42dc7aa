// Example 03: visual predictive control of one PR2 arm (paper section 4, one camera).
//
// Task: the right arm starts straight forward (the paper's q_init) and must bring its camera to
// the pose where a 0.1 m square target, 1 m away, is seen at the desired image points S*.
// Notation: q joints (URDF convention), S features (normalised), Np horizon, T_s period.
// The controller predicts with the local RK4 model and the desired depth z* (paper section 5),
// and only the first input of each optimal sequence is applied (receding horizon).
// Usage: 03_single_arm_vpc [models_dir] [--reproducible]
#include <cstdio>
#include <cstring>
#include <string>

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
  auto arm = vpc::ArmModel<double>::from_urdf_file(models + "/pr2_arms.urdf", "torso_lift_link",
                                                   "r_camera_optical_frame");
  // Goal: the right arm of the paper's section 5.2 q*, read in the URDF convention.
  const vpc::VecX q_star = vpc::paper_to_urdf(vpc::pr2_paper_q_star_5_2()).head(7);
  vpc::ArmData<double> goal(arm);
  vpc::forward_kinematics(arm, q_star, goal);
  const vpc::SquareTarget target = vpc::square_target(goal.base_T_tip, 1.0, 0.1);

  // The defaults: the paper's Np = 5, T_s = 50 ms, 0.2 then 5 rad/s, image +-4, and the
  // library's fast, convergent strategy; each step ends at its budget of 40 evaluations or its
  // 20 ms deadline. With --reproducible (as ctest runs it) the deadline is out of reach: the
  // budget alone ends every step, and the run is the same on any machine, under any load.
  vpc::ControllerOptions options;
  if (reproducible) options.max_time_s = 1.0;
  vpc::VpcController controller({{arm, target.s_star, target.z_star}}, {}, {}, options);
  // Reproducible: the deadline read on the thread's CPU time, which other work on the machine
  // does not advance.
  if (reproducible) controller.set_clock(vpc::thread_cpu_seconds);
  vpc::Simulator sim({arm}, {{target.base_points, {}}});
  sim.reset({vpc::VecX::Zero(7)});

  vpc::ClosedLoopOptions loop;
  loop.duration = 12.0;
  const auto result = vpc::run_closed_loop(controller, sim, loop, [](const vpc::LoopRecord& r) {
    if (static_cast<int>(r.t * 20 + 0.5) % 20 == 0) {
      std::printf("t = %5.2f s  feature error %.2e  cost %.3e  step %.2f ms  %s\n", r.t,
                  r.feature_error, r.cost, 1e3 * r.solve_time_s, vpc::to_string(r.status));
    }
  });
  std::printf("converged: %s at t = %.2f s, final feature error %.2e\n",
              result.converged ? "yes" : "no", result.time_to_converge, result.final_feature_error);
  return result.converged ? 0 : 1;
}
