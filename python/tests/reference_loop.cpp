// The C++ side of python/tests/test_same_as_cpp.py: the loop of section 5.2, 5.3, 5.4 or 5.5
// run for a number of steps in C++, printing every step's status and command to 17 digits, for
// the same loop run through the Python module to be compared with. Both use the same calls: the
// simulator's exact measurements, the default options with the paper's segments, the deadline
// out of reach on the thread's CPU time (reproducible).
// With `errors`, prints instead the library's message for each bad input of
// python/tests/test_errors.py, one "case<TAB>type<TAB>message" line each, for the messages the
// Python module raises to be compared with.
// Each line: the step, its StepStatus as an integer, the 14 command values.
// Usage: vpc_python_reference SECTION MODELS_DIR STEPS
//        vpc_python_reference errors MODELS_DIR SCENARIO_FILE
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "scenario.hpp"

namespace {

/// One line: the case, the class of the error `f` throws, and its message.
void expect_error(const char* name, const std::function<void()>& f) {
  try {
    f();
    std::printf("%s\tnone\t\n", name);
  } catch (const vpc::app::ScenarioError& e) {
    std::printf("%s\tScenarioError\t%s\n", name, e.what());
  } catch (const vpc::InvalidArgument& e) {
    std::printf("%s\tInvalidArgument\t%s\n", name, e.what());
  } catch (const vpc::ModelError& e) {
    std::printf("%s\tModelError\t%s\n", name, e.what());
  } catch (const vpc::Error& e) {
    std::printf("%s\tError\t%s\n", name, e.what());
  }
}

int errors(const std::string& models, const std::string& bad_scenario) {
  const std::string urdf = models + "/pr2_arms.urdf";
  const auto arm = [&] {
    return vpc::ArmModel<double>::from_urdf_file(urdf, "torso_lift_link", "r_camera_optical_frame");
  };
  const vpc::VecX s = vpc::VecX::Zero(8), z = vpc::VecX::Ones(4);
  expect_error("options_horizon", [] {
    vpc::VpcOptions o;
    o.horizon = 0;
    vpc::detail::validate(o);
  });
  expect_error("options_dt", [] {
    vpc::VpcOptions o;
    o.dt = -0.05;
    vpc::detail::validate(o);
  });
  expect_error("controller_budget", [] {
    vpc::ControllerOptions o;
    o.max_step_evaluations = 0;
    vpc::detail::validate(o);
  });
  expect_error("intrinsics_fx", [] { vpc::PixelIntrinsics<double>::make(0, 500, 320, 240); });
  expect_error("urdf_missing", [&] {
    vpc::ArmModel<double>::from_urdf_file(models + "/missing.urdf", "torso_lift_link",
                                          "r_camera_optical_frame");
  });
  expect_error("urdf_tip", [&] {
    vpc::ArmModel<double>::from_urdf_file(urdf, "torso_lift_link", "no_such_link");
  });
  expect_error("obstacle_radius",
               [] { vpc::Obstacle::sphere(vpc::Vec3(0.5, 0, 0), -1.0, "branch"); });
  expect_error("task_size", [&] { vpc::VpcController({{arm(), vpc::VecX::Zero(6), z}}, {}); });
  expect_error("set_target_arm", [&] {
    vpc::VpcController c({{arm(), s, z}}, {});
    c.set_target(3, s, z);
  });
  expect_error("simulator_reset", [&] {
    vpc::Simulator sim({arm()}, {{{vpc::Vec3(0, 0, 1)}, {}}});
    sim.reset({vpc::VecX::Zero(3)});
  });
  expect_error("scenario", [&] { vpc::app::load_scenario(bad_scenario, {}); });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr,
                 "usage: vpc_python_reference SECTION MODELS_DIR STEPS\n"
                 "       vpc_python_reference errors MODELS_DIR SCENARIO_FILE\n");
    return 2;
  }
  if (std::string(argv[1]) == "errors") return errors(argv[2], argv[3]);
  const std::string section = argv[1], models = argv[2];
  const int steps = std::atoi(argv[3]);
  vpc::VecX q_init = vpc::pr2_paper_q_init(), q_star = vpc::pr2_paper_q_star_5_2();
  if (section == "5.3") q_star = vpc::pr2_paper_q_star_5_3();
  if (section == "5.5") q_init = vpc::pr2_paper_q_init_5_5(), q_star = vpc::pr2_paper_q_star_5_5();
  q_init = vpc::paper_to_urdf(q_init);
  q_star = vpc::paper_to_urdf(q_star);
  std::vector<vpc::Obstacle> branch;
  if (section == "5.4" || section == "5.5") {
    branch.push_back(vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "branch"));
  }
  std::vector<vpc::ArmModel<double>> arms;
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::VecX> q0;
  for (int a = 0; a < 2; ++a) {
    arms.push_back(vpc::ArmModel<double>::from_urdf_file(
        models + "/pr2_arms.urdf", "torso_lift_link",
        std::string(a == 0 ? "r" : "l") + "_camera_optical_frame"));
    vpc::ArmData<double> goal(arms.back());
    vpc::forward_kinematics(arms.back(), q_star.segment(7 * a, 7), goal);
    const vpc::SquareTarget square = vpc::square_target(goal.base_T_tip, 1.0, 0.1);
    tasks.push_back({arms.back(), square.s_star, square.z_star});
    targets.push_back({square.base_points, {}});
    q0.push_back(q_init.segment(7 * a, 7));
  }
  vpc::VpcOptions options;
  options.collision_model = vpc::CollisionModel::PaperSegments;
  vpc::ControllerOptions controller_options;
  controller_options.max_time_s = 1.0;
  vpc::VpcController controller(tasks, branch, options, controller_options);
  controller.set_clock(vpc::thread_cpu_seconds);
  vpc::Simulator sim(arms, targets);
  sim.reset(q0);
  std::vector<vpc::ArmMeasurement> m(2);
  for (int k = 0; k < steps; ++k) {
    for (vpc::Index a = 0; a < 2; ++a) {
      const vpc::CameraMeasurement c = sim.measure(a);
      m[static_cast<std::size_t>(a)] = {sim.q(a), c.s, c.z};
    }
    const vpc::StepResult r = controller.step(m, sim.time());
    std::printf("%d %d", k, static_cast<int>(r.status));
    for (const vpc::VecX& dq : r.command) {
      for (vpc::Index i = 0; i < dq.size(); ++i) std::printf(" %.17g", dq(i));
    }
    std::printf("\n");
    sim.step(r.command, controller.dt());
  }
  return 0;
}
