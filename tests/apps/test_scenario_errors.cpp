// Tests of the scenario reader's errors (apps/scenario/scenario.hpp): every malformed file, bad value and
// bad override gives one ScenarioError line naming the file, the key path and the problem; the
// levers, the preset and the controller kind resolve to the library's options.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenario_files.hpp"

namespace {

using namespace vpc_scenario_test;  // NOLINT: the shared helpers and fixture

// The base file itself is valid.
TEST_F(ScenarioFiles, BaseFileLoads) {
  const Scenario sc = load_scenario(write(base_yaml()));
  EXPECT_EQ(sc.name, "scenario");
  EXPECT_EQ(sc.arms.size(), 2u);
  // Unset sections keep the library's defaults.
  const vpc::ControllerOptions lib_solver;
  const vpc::SolverStrategy& st = sc.solver.strategy;
  EXPECT_EQ(sc.kind, vpc::app::ControllerKind::Vpc);
  EXPECT_EQ(sc.solver.solver.algorithm, lib_solver.solver.algorithm);
  EXPECT_DOUBLE_EQ(sc.solver.max_time_s, lib_solver.max_time_s);
  EXPECT_EQ(sc.solver.solver.max_evaluations, lib_solver.solver.max_evaluations);
  EXPECT_EQ(sc.solver.max_step_evaluations, lib_solver.max_step_evaluations);
  EXPECT_EQ(sc.solver.stall_escape.has_value(), lib_solver.stall_escape.has_value());
  EXPECT_EQ(st.cold_start, lib_solver.strategy.cold_start);
  EXPECT_EQ(st.warm_start, lib_solver.strategy.warm_start);
  ASSERT_TRUE(st.precondition && st.screening);
  EXPECT_EQ(st.screening->box, lib_solver.strategy.screening->box);
  EXPECT_EQ(st.arms, lib_solver.strategy.arms);
  EXPECT_DOUBLE_EQ(st.precondition->regularization,
                   lib_solver.strategy.precondition->regularization);
  EXPECT_DOUBLE_EQ(st.precondition->damping, lib_solver.strategy.precondition->damping);
  EXPECT_EQ(sc.solver.target_motion.has_value(), lib_solver.target_motion.has_value());
  EXPECT_DOUBLE_EQ(sc.controller.input_weight, vpc::VpcOptions().input_weight);
  EXPECT_DOUBLE_EQ(sc.controller.input_rate_weight, vpc::VpcOptions().input_rate_weight);
  const vpc::ClosedLoopOptions lib_loop;
  EXPECT_DOUBLE_EQ(sc.simulation.loop.convergence_tolerance, lib_loop.convergence_tolerance);
  EXPECT_EQ(sc.simulation.loop.stop_when_converged, lib_loop.stop_when_converged);
  EXPECT_DOUBLE_EQ(sc.simulation.feature_noise_std, 0.0);
  EXPECT_EQ(sc.simulation.seed, 1u);
}

// Every key of the controller, solver and simulation sections lands in the library's structs.
TEST_F(ScenarioFiles, EveryOptionIsRead) {
  const Scenario sc =
      load_scenario(write(edited("  duration: 2",
                                 "  duration: 2\n"
                                 "  convergence_tolerance: 1e-3\n"
                                 "  stop_when_converged: false\n"
                                 "  feature_noise_std: 0.001\n"
                                 "  seed: 42\n"
                                 "solver:\n"
                                 "  algorithm: mma\n"
                                 "  max_time_s: 2\n"
                                 "  max_step_evaluations: 77\n"
                                 "  stall_escape: false\n"
                                 "  max_evaluations: 30\n"
                                 "  ftol_rel: 1e-5\n"
                                 "  ftol_abs: 1e-12\n"
                                 "  xtol_rel: 1e-4\n"
                                 "  xtol_abs: 1e-8\n"
                                 "  constraint_tolerance: 1e-7\n"
                                 "  feasibility_tolerance: 1e-5\n"
                                 "  cold_start: zero\n"
                                 "  warm_start: shifted\n"
                                 "  precondition: true\n"
                                 "  precondition_regularization: 1e-3\n"
                                 "  precondition_damping: 0.5\n"
                                 "  screening: true\n"
                                 "  screening_margin: 0.25\n"
                                 "  screening_box: false\n"
                                 "  arms: never\n"
                                 "  target_motion: true\n"
                                 "  target_motion_gain: 0.3\n")),
                    {"controller.input_weight=0.01", "controller.link_radius=0.02",
                     "controller.input_rate_weight=0.003", "controller.control_horizon=2",
                     "controller.joint_noise_std=2e-4"});
  EXPECT_DOUBLE_EQ(sc.controller.joint_noise_std, 2e-4);
  EXPECT_DOUBLE_EQ(sc.controller.input_weight, 0.01);
  EXPECT_DOUBLE_EQ(sc.controller.input_rate_weight, 0.003);
  EXPECT_DOUBLE_EQ(sc.controller.link_radius, 0.02);
  EXPECT_EQ(sc.controller.control_horizon, 2);
  const vpc::ControllerOptions& s = sc.solver;
  EXPECT_EQ(s.solver.algorithm, vpc::SolverAlgorithm::Mma);
  EXPECT_DOUBLE_EQ(s.max_time_s, 2.0);
  EXPECT_EQ(s.max_step_evaluations, 77);
  EXPECT_FALSE(s.stall_escape.has_value());
  EXPECT_EQ(s.solver.max_evaluations, 30);
  EXPECT_DOUBLE_EQ(s.solver.ftol_rel, 1e-5);
  EXPECT_DOUBLE_EQ(s.solver.ftol_abs, 1e-12);
  EXPECT_DOUBLE_EQ(s.solver.xtol_rel, 1e-4);
  EXPECT_DOUBLE_EQ(s.solver.xtol_abs, 1e-8);
  EXPECT_DOUBLE_EQ(s.solver.constraint_tolerance, 1e-7);
  EXPECT_DOUBLE_EQ(s.feasibility_tolerance, 1e-5);
  EXPECT_EQ(s.strategy.cold_start, vpc::ColdStart::Zero);
  EXPECT_EQ(s.strategy.warm_start, vpc::WarmStart::Shifted);
  ASSERT_TRUE(s.strategy.precondition && s.strategy.screening && s.target_motion);
  EXPECT_DOUBLE_EQ(s.strategy.precondition->regularization, 1e-3);
  EXPECT_DOUBLE_EQ(s.strategy.precondition->damping, 0.5);
  EXPECT_DOUBLE_EQ(s.strategy.screening->margin, 0.25);
  EXPECT_FALSE(s.strategy.screening->box);
  EXPECT_EQ(s.strategy.arms, vpc::ArmSplit::Never);
  EXPECT_DOUBLE_EQ(s.target_motion->gain, 0.3);
  EXPECT_DOUBLE_EQ(sc.simulation.loop.duration, 2.0);
  EXPECT_DOUBLE_EQ(sc.simulation.loop.convergence_tolerance, 1e-3);
  EXPECT_FALSE(sc.simulation.loop.stop_when_converged);
  EXPECT_DOUBLE_EQ(sc.simulation.feature_noise_std, 0.001);
  EXPECT_EQ(sc.simulation.seed, 42u);
  const std::string json = vpc::app::to_json(sc);
  for (const char* key :
       {"\"input_weight\": 0.01", "\"algorithm\": \"mma\"", "\"xtol_abs\": 1e-08",
        "\"precondition\": true", "\"precondition_regularization\": 0.001",
        "\"precondition_damping\": 0.5", "\"warm_start\": \"shifted\"", "\"cold_start\": \"zero\"",
        "\"screening_box\": false", "\"arms\": \"never\"", "\"stop_when_converged\": false",
        "\"target_motion_gain\": 0.3", "\"control_horizon\": 2", "\"seed\": 42"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
}

// Switching a lever off turns off the defaults that need it; a preset is the library's; the IBVS
// baseline is a controller kind with its gain.
TEST_F(ScenarioFiles, LeversPresetAndKindResolveToTheLibrarysOptions) {
  Scenario sc = load_scenario(write(base_yaml() + "solver: {precondition: false}\n"));
  EXPECT_FALSE(sc.solver.strategy.precondition.has_value());
  EXPECT_EQ(sc.solver.strategy.arms, vpc::ArmSplit::Never);
  ASSERT_TRUE(sc.solver.strategy.screening.has_value());
  EXPECT_FALSE(sc.solver.strategy.screening->box);
  EXPECT_NO_THROW(vpc::detail::validate(sc.solver));
  sc = load_scenario(write(base_yaml() + "solver: {screening: false}\n"));
  EXPECT_EQ(sc.solver.strategy.arms, vpc::ArmSplit::Never);
  EXPECT_NO_THROW(vpc::detail::validate(sc.solver));
  EXPECT_EQ(load_scenario(write(base_yaml())).solver.strategy.arms, vpc::ArmSplit::InTurn);
  sc = load_scenario(write(base_yaml() + "solver: {arms: while_apart}\n"));
  EXPECT_EQ(sc.solver.strategy.arms, vpc::ArmSplit::WhileApart);
  EXPECT_NE(vpc::app::to_json(sc).find("\"arms\": \"while_apart\""), std::string::npos);
  sc = load_scenario(write(base_yaml() + "solver: {arms: in_turn}\n"));
  EXPECT_EQ(sc.solver.strategy.arms, vpc::ArmSplit::InTurn);
  EXPECT_NE(vpc::app::to_json(sc).find("\"arms\": \"in_turn\""), std::string::npos);
  sc = load_scenario(write(base_yaml() + "preset: paper_exact\n"));
  const vpc::VpcConfiguration paper = vpc::paper_exact();
  EXPECT_EQ(sc.preset, "paper_exact");
  EXPECT_EQ(sc.controller.input_weight, paper.problem.input_weight);
  EXPECT_EQ(sc.controller.input_rate_weight, paper.problem.input_rate_weight);
  EXPECT_FALSE(sc.solver.strategy.screening.has_value());
  sc = load_scenario(write(base_yaml() + "preset: paper_exact\nsolver: {screening: true}\n"));
  EXPECT_TRUE(sc.solver.strategy.screening.has_value());  // the file's keys go over the preset
  sc = load_scenario(write(edited("  dt: 0.05\n", "  dt: 0.05\n  kind: ibvs\n  ibvs_gain: 2.5\n")));
  EXPECT_EQ(sc.kind, vpc::app::ControllerKind::Ibvs);
  EXPECT_DOUBLE_EQ(sc.ibvs.gain, 2.5);
  EXPECT_NE(vpc::app::to_json(sc).find("\"kind\": \"ibvs\""), std::string::npos);
}

// A file that is not YAML reports file:line:col.
TEST_F(ScenarioFiles, SyntaxErrorNamesLineAndColumn) {
  const std::string path = write("controller:\n  horizon: [5, 6\nsimulation: {duration: 2}\n");
  try {
    load_scenario(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find("YAML syntax error"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  expect_error("controller: {horizon: 5}\n\tdt: 1\n", "", "YAML syntax error");
}

// Unknown keys, with the nearest valid key suggested.
TEST_F(ScenarioFiles, UnknownKeysSuggestTheNearest) {
  expect_error(edited("  horizon: 5", "  horizn: 5"), "controller.horizn",
               "unknown key; did you mean 'horizon'?");
  expect_error(edited("controller:", "controler:"), "controler", "did you mean 'controller'?");
  expect_error(edited("{terminal: true}", "{terminl: true}"), "controller.constraints.terminl",
               "did you mean 'terminal'?");
  expect_error(edited("    target: {square: {side: 0.1, depth: 1.0}}\n  - name: left",
                      "    target: {square: {side: 0.1, dept: 1.0}}\n  - name: left"),
               "arms[0].target.square.dept", "did you mean 'depth'?");
  expect_error(edited("  duration: 2", "  duration: 2\n  xyzzy_frobnicate: 1"),
               "simulation.xyzzy_frobnicate", "valid keys here: duration");
  expect_error(edited("  horizon: 5", "  horizon: 5\n  horizon: 6"), "controller.horizon",
               "duplicate key");
}

// Missing required keys.
TEST_F(ScenarioFiles, MissingKeysAreNamed) {
  expect_error(edited("    camera_link: l_camera_optical_frame\n", ""), "arms[1].camera_link",
               "missing required key");
  expect_error(edited("model_file: ", "model_fil: "), "model_fil", "did you mean 'model_file'?");
  std::string no_model = base_yaml();
  no_model.erase(0, no_model.find('\n') + 1);
  expect_error(no_model, "model_file", "missing required key");
  expect_error(edited("q_init: [0, pi/2, 0, 0, 0, 0, 0,  0, pi/2, 0, 0, 0, 0, 0]\n", ""),
               "arms[0].q_init", "missing required key");
  expect_error(edited("q_star: [-pi/16, 3*pi/8, 0, pi/4, 0, pi/8, 0,  pi/16, pi/2, pi/4, pi/8, 0, "
                      "0, 0]\n",
                      ""),
               "arms[0].q_star", "missing required key");
  expect_error(edited("{square: {side: 0.1, depth: 1.0}}\n  - name: left",
                      "{square: {side: 0.1}}\n  - name: left"),
               "arms[0].target.square.depth", "missing required key");
  expect_error("", "(root)", "expected a mapping");
}

// Values of the wrong type.
TEST_F(ScenarioFiles, WrongTypesAreNamed) {
  expect_error(edited("  horizon: 5", "  horizon: [5]"), "controller.horizon",
               "expected a number, got a list");
  expect_error(edited("  horizon: 5", "  horizon: 2.5"), "controller.horizon",
               "expected an integer");
  expect_error(edited("  horizon: 5", "  horizon:"), "controller.horizon", "expected a number");
  expect_error(edited("{terminal: true}", "{terminal: maybe}"), "controller.constraints.terminal",
               "expected true or false, got 'maybe'");
  expect_error(edited("controller:\n  horizon: 5\n  dt: 0.05\n  constraints: {terminal: true}",
                      "controller: 5"),
               "controller", "expected a mapping, got a scalar");
  expect_error(edited("joint_convention: pr2_paper", "joint_convention: paper"), "joint_convention",
               "did you mean 'pr2_paper'?");
  expect_error(edited("  horizon: 5", "  model: rk4"), "controller.model",
               "did you mean 'local_rk4'?");
  expect_error(edited("  horizon: 5", "  depth: [z]"), "controller.depth", "expected a string");
}

// Values out of their range.
TEST_F(ScenarioFiles, OutOfRangeValuesAreNamed) {
  expect_error(edited("  horizon: 5", "  horizon: 0"), "controller.horizon", "out of range");
  expect_error(edited("  dt: 0.05", "  dt: -0.05"), "controller.dt", "expected > 0");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  d_min: -0.1"), "controller.d_min",
               "expected >= 0");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  velocity_bound_first: 0"),
               "controller.velocity_bound_first", "expected > 0");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  image_min: [4, -4]"), "controller.image_min[0]",
               "must be < image_max[0]");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  terminal_tolerance: -1"),
               "controller.terminal_tolerance", "expected >= 0");
  expect_error(edited("  duration: 2", "  duration: 0"), "simulation.duration", "expected > 0");
  // The simulator's generator takes a 32-bit seed: 2^32 would be truncated to 0.
  expect_error(edited("  duration: 2", "  duration: 2\n  seed: 4294967296"), "simulation.seed",
               "out of range");
  expect_error(edited("  duration: 2", "  duration: 0.01"), "simulation.duration",
               "shorter than one period");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  input_rate_weight: -1"),
               "controller.input_rate_weight", ">= 0");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  input_weight: -1e-3"), "controller.input_weight",
               "expected >= 0");
  expect_error(base_yaml() + "solver: {precondition_regularization: 0}\n",
               "solver.precondition_regularization", "expected > 0");
  expect_error(base_yaml() + "solver: {precondition_damping: -0.1}\n",
               "solver.precondition_damping", "expected >= 0");
  expect_error(base_yaml() + "solver: {xtol_abs: -1}\n", "solver.xtol_abs", "expected >= 0");
  expect_error(base_yaml() + "solver: {max_time_s: 0}\n", "solver.max_time_s", "expected > 0");
  expect_error(base_yaml() + "solver: {max_step_evaluations: 0}\n", "solver.max_step_evaluations",
               "out of range; expected 1 .. 100000000");
  expect_error(base_yaml() + "solver: {stall_escape: maybe}\n", "solver.stall_escape",
               "expected true or false");
  // A lever switched off takes its options with it; a lever that needs another is refused
  // without it; controller.kind and preset take one of their names.
  expect_error(base_yaml() + "solver: {screening: false, screening_margin: 0.3}\n",
               "solver.screening_margin",
               "screening_margin has no effect with solver.screening = false");
  expect_error(base_yaml() + "solver: {precondition: false, precondition_damping: 0.1}\n",
               "solver.precondition_damping", "has no effect with solver.precondition = false");
  expect_error(base_yaml() + "solver: {precondition: false, arms: while_apart}\n", "solver.arms",
               "needs solver.precondition and solver.screening");
  expect_error(base_yaml() + "solver: {screening: false, arms: in_turn}\n", "solver.arms",
               "arms = in_turn needs solver.precondition and solver.screening");
  expect_error(base_yaml() + "solver: {warm_start: none, screening_box: true}\n",
               "solver.screening_box", "has no effect without solver.precondition and a warm");
  expect_error(base_yaml() + "solver: {target_motion: false, target_motion_gain: 0.3}\n",
               "solver.target_motion_gain", "has no effect with solver.target_motion = false");
  expect_error(base_yaml() + "solver: {target_motion: true, target_motion_gain: 1.5}\n",
               "solver.target_motion_gain", "in (0, 1]");
  expect_error(base_yaml() + "solver: {warm_start: unshifted}\n", "solver.warm_start",
               "shifted_or_unshifted");
  expect_error(edited("  dt: 0.05\n", "  dt: 0.05\n  ibvs_gain: 2\n"), "controller.ibvs_gain",
               "has no effect with controller.kind = vpc");
  expect_error(edited("  dt: 0.05\n", "  dt: 0.05\n  kind: pid\n"), "controller.kind", "ibvs");
  expect_error(edited("  dt: 0.05\n", "  dt: 0.05\n  control_horizon: 6\n"),
               "controller.control_horizon", "at most the horizon (5)");
  expect_error(base_yaml() + "preset: paper\n", "preset", "paper_exact");
  expect_error(base_yaml() + "solver: {precondition: 2}\n", "solver.precondition",
               "expected true or false");
  expect_error(base_yaml() + "solver: {precondtion: true}\n", "solver.precondtion",
               "did you mean 'precondition'?");
  expect_error(
      edited("{side: 0.1, depth: 1.0}}\n  - name: left", "{side: 0, depth: 1.0}}\n  - name: left"),
      "arms[0].target.square.side", "expected > 0");
  // Paper elbow -pi/4 = URDF +pi/4 > 0, the elbow's upper limit.
  expect_error(edited("q_init: [0, pi/2, 0, 0,", "q_init: [0, pi/2, 0, -pi/4,"), "q_init[3]",
               "r_elbow_flex_joint");
  expect_error(edited("  - name: left", "  - name: right"), "arms[1].name", "duplicate arm name");
}

// A model file that does not exist, or a link that is not in it.
TEST_F(ScenarioFiles, MissingModelFileAndLinksAreNamed) {
  expect_error(edited(std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf", "no_such_model.urdf"),
               "model_file", "does not exist");
  expect_error(edited("camera_link: r_camera_optical_frame", "camera_link: r_camera"),
               "arms[0].camera_link", "'r_camera' not found");
}

// Expressions that do not evaluate, and vectors of the wrong size.
TEST_F(ScenarioFiles, BadExpressionsAndSizesAreNamed) {
  expect_error(edited("  dt: 0.05", "  dt: 3*pi/"), "controller.dt", "cannot evaluate '3*pi/'");
  expect_error(edited("q_init: [0, pi/2,", "q_init: [0, pie/2,"), "q_init[1]",
               "unknown name 'pie'");
  expect_error(edited("q_init: [0, pi/2, 0, 0, 0, 0, 0,  0,", "q_init: [0, pi/2, 0, 0, 0, 0,  0,"),
               "q_init", "expected 14 values, got 13");
  expect_error(edited("  dt: 0.05", "  dt: 0.05\n  image_max: [4]"), "controller.image_max",
               "expected 2 values, got 1");
}

// Per-arm joint vectors, explicit points, every obstacle shape and the URDF convention.
TEST_F(ScenarioFiles, ExplicitPointsObstaclesAndPerArmVectors) {
  const std::string text = "model_file: " + std::string(VPC_MODELS_DIR) +
                           "/pr2_arms.urdf\n"
                           "arms:\n"
                           "  - base_link: torso_lift_link\n"
                           "    camera_link: r_camera_optical_frame\n"
                           "    q_init: [0, 0, 0, 0, 0, 0, 0]\n"
                           "    q_star: [-pi/8, 0, 0, 0, 0, 0, 0]\n"
                           "    target:\n"
                           "      points: [[2, -0.2, 0], [2, -0.1, 0], [2, -0.1, 0.1]]\n"
                           "  - base_link: torso_lift_link\n"
                           "    camera_link: l_camera_optical_frame\n"
                           "    q_init: [0, 0, 0, 0, 0, 0, 0]\n"
                           "    target:\n"
                           "      points: [[2, 0.2, 0], [2, 0.3, 0]]\n"
                           "      s_star: [0, 0, 0.1, 0]\n"
                           "      z_star: [1, 1]\n"
                           "obstacles:\n"
                           "  - sphere: {center: [1, 0, 0], radius: 0.05}\n"
                           "  - box: {center: [1, 0, -0.5], rpy: [0, 0, pi/2], half_extents: [0.1, "
                           "0.2, 0.3]}\n"
                           "  - name: post\n"
                           "    cylinder: {center: [1.5, 0, 0], radius: 0.05, length: 1}\n"
                           "  - capsule: {center: [1.5, 0.5, 0], radius: 0.05, length: 0}\n";
  const Scenario sc = load_scenario(write(text));
  EXPECT_EQ(sc.joint_convention, vpc::app::JointConvention::Urdf);
  EXPECT_EQ(sc.arms[0].name, "arm0");
  EXPECT_EQ(sc.arms[0].target.kind, vpc::app::TargetKind::Points);
  EXPECT_EQ(sc.arms[0].target.s_star.size(), 6);
  EXPECT_EQ(sc.arms[0].target.z_star.size(), 3);
  EXPECT_FALSE(sc.arms[1].q_star.has_value());
  EXPECT_DOUBLE_EQ(sc.arms[1].target.s_star(2), 0.1);
  ASSERT_EQ(sc.obstacles.size(), 4u);
  EXPECT_EQ(sc.obstacles[0].name, "obstacle_0");
  EXPECT_EQ(sc.obstacles[1].shape, vpc::ObstacleShape::Box);
  EXPECT_TRUE(sc.obstacles[1].base_T_obstacle.linear().col(0).isApprox(Vec3::UnitY()));
  EXPECT_EQ(sc.obstacles[2].name, "post");
  EXPECT_EQ(sc.obstacles[3].shape, vpc::ObstacleShape::Capsule);
  // The points target of arm 0 at q*: s_star and z_star computed by projection.
  double depth = 0.0;
  max_image_coordinate(sc.arms[0], *sc.arms[0].q_star, &depth);
  EXPECT_NEAR(sc.arms[0].target.z_star.minCoeff(), depth, 1e-12);

  // Without q_star, s_star and z_star are required.
  std::string no_z = text;
  no_z.erase(no_z.find("      z_star: [1, 1]\n"), std::string("      z_star: [1, 1]\n").size());
  expect_error(no_z, "arms[1].target.z_star", "missing required key");
  std::string shapes = text;
  shapes.replace(shapes.find("radius: 0.05, length: 1"), 23, "radius: 0.05");
  expect_error(shapes, "obstacles[2].cylinder.length", "missing required key");
  std::string two = text;
  two.replace(two.find("  - capsule:"), 12, "  - sphere: {center: [0, 0, 0]}\n    capsule:");
  expect_error(two, "obstacles[3].capsule", "one shape");
  std::string behind = text;
  behind.replace(behind.find("[[2, 0.2, 0]"), 12, "[[-2, 0.2, 0]");
  expect_error(behind, "arms[1].target", "not in front of the camera at q_init");
  std::string both = text;
  both.replace(both.find("    q_init: [0, 0, 0, 0, 0, 0, 0]\n    target:\n      points: [[2, 0.2"),
               0, "");
  both += "q_init: [0, 0, 0, 0, 0, 0, 0,  0, 0, 0, 0, 0, 0, 0]\n";
  expect_error(both, "arms[0].q_init", "given both here and at the top level");
}

// --- Overrides ----------------------------------------------------------------------------------

// --set key.path=value changes the tree before it is resolved; bad keys are reported.
TEST_F(ScenarioFiles, OverridesApplyAndBadKeysAreReported) {
  const std::string path = write(base_yaml());
  const Scenario sc = load_scenario(
      path, {"controller.horizon=10", "simulation.duration=3", "arms[0].target.square.depth=0.8",
             "arms.1.name=port", "solver.max_time_s=0.5", "controller.image_max=[3, 2]",
             "q_init=[0, pi/2, 0, 0, 0, 0, 0,  0, pi/2, 0, 0, 0, 0, 0]"});
  EXPECT_EQ(sc.controller.horizon, 10);
  EXPECT_DOUBLE_EQ(sc.simulation.loop.duration, 3.0);
  EXPECT_TRUE(sc.arms[0].target.z_star.isApprox(VecX::Constant(4, 0.8)));
  EXPECT_DOUBLE_EQ(sc.arms[1].target.depth, 1.0);
  EXPECT_EQ(sc.arms[1].name, "port");
  EXPECT_DOUBLE_EQ(sc.solver.max_time_s, 0.5);
  EXPECT_EQ(sc.controller.image_max, Vec2(3, 2));
  EXPECT_EQ(sc.overrides.size(), 7u);

  expect_error(base_yaml(), "controller.horizn", "did you mean 'horizon'? (set by --set)",
               {"controller.horizn=10"});
  expect_error(base_yaml(), "controller.horizon", "out of range", {"controller.horizon=0"});
  expect_error(base_yaml(), "--set 'controller.horizon'", "expected key.path=value",
               {"controller.horizon"});
  expect_error(base_yaml(), "arms", "not an index", {"arms[5].name=x"});
  expect_error(base_yaml(), "controller.horizon", "cannot set", {"controller.horizon.x=1"});
  expect_error(base_yaml(), "controller.dt", "not valid YAML", {"controller.dt=[1, "});
  // An index too long for any integer type is an index error, not an overflow.
  expect_error(base_yaml(), "arms", "'99999999999999999999' is not an index of this list of 2",
               {"arms[99999999999999999999].name=x"});
  expect_error("42\n", "(root)", "--set: cannot set 'controller' inside a scalar",
               {"controller.horizon=3"});
}

// --- Malformed files (tests/apps/bad/ holds one file per class, run through vpc_run) -----------

// The text entry point reads like the file one; a relative model_file is resolved against the
// folder it is given, and messages name the name it is given.
TEST_F(ScenarioFiles, StringEntryPointReadsLikeTheFile) {
  const Scenario from_file = load_scenario(write(base_yaml()));
  const Scenario from_text = vpc::app::load_scenario_string(base_yaml(), "inline.yaml", "");
  EXPECT_EQ(from_text.name, "inline");
  EXPECT_EQ(from_text.source_file, "inline.yaml");
  ASSERT_EQ(from_text.arms.size(), from_file.arms.size());
  EXPECT_EQ(from_text.arms[1].target.s_star, from_file.arms[1].target.s_star);
  EXPECT_EQ(from_text.model_file, from_file.model_file);

  const std::string relative =
      edited(std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf", "pr2_arms.urdf");
  const Scenario sc = vpc::app::load_scenario_string(relative, "relative.yaml", VPC_MODELS_DIR);
  EXPECT_EQ(sc.model_file, from_file.model_file);
  try {
    vpc::app::load_scenario_string(relative, "relative.yaml", dir_.string());
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(
        what.rfind("relative.yaml: model_file: model file '" + (dir_ / "pr2_arms.urdf").string() +
                       "' does not exist (resolved relative to the scenario's directory)",
                   0),
        0u)
        << what;
    EXPECT_EQ(e.key_path(), "model_file");
    EXPECT_FALSE(e.is_internal());
  }
}

// Files that are not one YAML mapping, or too large or too deep to read.
TEST_F(ScenarioFiles, FilesThatAreNotOneMappingAreNamed) {
  expect_error("", "(root)", "the file holds no YAML mapping (empty, or only comments)");
  expect_error("# only a comment\n", "(root)", "the file holds no YAML mapping");
  expect_error(
      "42\n", "(root)",
      "expected a mapping of the scenario's keys (model_file, arms, ...), got the scalar '42'");
  expect_error("- a\n- b\n", "(root)", "got a list");
  expect_error(base_yaml() + "---\n" + base_yaml(), "", "several YAML documents");
  // yaml-cpp's LoadAll() loops for ever on a lone ',' (found by the fuzz target).
  expect_error(",\n", "", ":1:1: YAML syntax error: unexpected ','");
  expect_error("model_file: " + std::string(600, '[') + std::string(600, ']') + "\n", "",
               "YAML syntax error: the document is nested more than 499 levels deep");
  expect_error(std::string(vpc::app::kMaxScenarioBytes + 1, '#'), "",
               "the scenario file is larger than 1 MiB, the limit");
  expect_error(base_yaml() + "? [a, b]\n: 1\n", "(root)", "keys must be plain names");
  const std::string folder = dir_.string();
  try {
    load_scenario(folder);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), folder + ": the scenario file is a folder, not a file");
  }
}

// Non-finite numbers and bare words are named as such, not as failed expressions.
TEST_F(ScenarioFiles, NonFiniteNumbersAndWordsAreNamed) {
  for (const std::string v : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "nan", "inf", "Infinity"}) {
    expect_error(edited("  dt: 0.05", "  dt: " + v), "controller.dt",
                 "expected a finite number, got '" + v + "'");
  }
  expect_error(edited("  dt: 0.05", "  dt: fast"), "controller.dt",
               "expected a number (or an expression such as 3*pi/8), got the string 'fast'");
  expect_error(edited("  horizon: 5", "  horizon: true"), "controller.horizon",
               "got the string 'true'");
  expect_error(edited("  dt: 0.05", "  dt: 1e999"), "controller.dt", "the result is not finite");
  expect_error(edited("  dt: 0.05", "  dt: " + std::string(200, 'x')), "controller.dt",
               "got the string '" + std::string(57, 'x') + "...'");
  EXPECT_DOUBLE_EQ(load_scenario(write(edited("  dt: 0.05", "  dt: pi/60"))).controller.dt,
                   kPi / 60);
}

// A valid key in the wrong section says where it belongs.
TEST_F(ScenarioFiles, MisplacedKeysNameTheirSection) {
  expect_error(base_yaml() + "horizon: 5\n", "horizon",
               "unknown key here; it is a key of controller");
  expect_error(edited("  duration: 2", "  duration: 2\n  dt: 0.05"), "simulation.dt",
               "unknown key here; it is a key of controller");
  expect_error(edited("  horizon: 5", "  horizon: 5\n  duration: 3"), "controller.duration",
               "it is a key of simulation");
  expect_error(base_yaml() + "side: 1\n", "side", "it is a key of arms[].target.square");
}

// What the file holds never puts a control character (a terminal escape) in the message.
TEST_F(ScenarioFiles, MessagesHoldNoControlCharacters) {
  const std::string path = write(base_yaml() + "solver: {\"\\e[2J\\a\\x01x\\ty\": 1}\n");
  try {
    load_scenario(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    for (const char c : what) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << what;
    EXPECT_NE(what.find("solver. [2J  x y: unknown key"), std::string::npos) << what;
  }
}

// The model file: a folder, not a URDF (urdfdom's report in the one line, nothing printed),
// empty, a chain without a joint.
TEST_F(ScenarioFiles, BadModelFilesAreNamed) {
  const std::string model = std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf";
  expect_error(edited(model, VPC_MODELS_DIR), "model_file", "is a folder, not a file");
  const std::string broken =
      write("<robot name=\"broken\">\n  <link name=\"torso_lift_link\"/>\n", "broken.urdf");
  ::testing::internal::CaptureStderr();
  expect_error(edited(model, broken), "model_file",
               "model file '" + broken + "' is not a valid URDF robot: ");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  expect_error(edited(model, write("", "empty.urdf")), "model_file", "is not a valid URDF robot");
  expect_error(edited("camera_link: r_camera_optical_frame", "camera_link: torso_lift_link"),
               "arms[0].camera_link",
               "the chain torso_lift_link -> torso_lift_link has no moving joint");
  // The camera link must be an optical frame (CameraAxes::Auto).
  expect_error(edited("camera_link: r_camera_optical_frame", "camera_link: r_gripper_tool_frame"),
               "arms[0].camera_link",
               "tip link 'r_gripper_tool_frame' is not named as an optical frame");
}

// Without a simulation section the default duration is checked against controller.dt, and the
// message names dt (yaml-cpp used to throw "invalid node" here: an internal error).
TEST_F(ScenarioFiles, DefaultDurationIsCheckedAgainstDt) {
  std::string y = edited("  dt: 0.05", "  dt: 20");
  y.erase(y.find("simulation:\n"));
  expect_error(y, "controller.dt",
               "duration 10 s (the default) is shorter than one period controller.dt = 20 s");
  expect_error(
      edited("  dt: 0.05", "  dt: 1e-6"), "simulation.duration",
      "duration 2 s is 2000000 periods of controller.dt = 1e-06 s; a run has at most 100000");
}

// The size limits: horizon, length of the run, arms, points, obstacles, controller memory.
TEST_F(ScenarioFiles, SizeLimitsAreNamed) {
  EXPECT_EQ(load_scenario(write(edited("  horizon: 5", "  horizon: 100"))).controller.horizon, 100);
  expect_error(edited("  horizon: 5", "  horizon: 101"), "controller.horizon",
               "value 101 is out of range; expected 1 .. 100 (the controller's matrices grow as "
               "horizon squared; the paper uses 5)");
  // 5000 s at 50 ms is exactly the limit of 100000 periods.
  EXPECT_NO_THROW(load_scenario(write(edited("  duration: 2", "  duration: 5000"))));
  expect_error(edited("  duration: 2", "  duration: 5000.1"), "simulation.duration",
               "100002 periods of controller.dt = 0.05 s; a run has at most 100000");

  std::string arms = "model_file: " + std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf\narms:\n";
  for (int i = 0; i < 9; ++i) {
    arms += "  - {name: a" + std::to_string(i) +
            ", base_link: torso_lift_link, camera_link: r_camera_optical_frame,\n"
            "     target: {square: {side: 0.1, depth: 1}}}\n";
  }
  expect_error(arms, "arms", "9 arms; a scenario has at most 8");

  const auto points = [](int n) {
    std::string list;
    for (int i = 0; i < n; ++i)
      list += (i ? ", [2, 0, " : "[2, 0, ") + std::to_string(i * 0.001) + "]";
    return list;
  };
  const std::string one_arm = "model_file: " + std::string(VPC_MODELS_DIR) +
                              "/pr2_arms.urdf\n"
                              "arms:\n"
                              "  - base_link: torso_lift_link\n"
                              "    camera_link: r_camera_optical_frame\n"
                              "    q_init: [0, 0, 0, 0, 0, 0, 0]\n"
                              "    q_star: [-pi/8, 0, 0, 0, 0, 0, 0]\n"
                              "    target: {points: [POINTS]}\n";
  std::string text = one_arm;
  text.replace(text.find("POINTS"), 6, points(101));
  expect_error(text, "arms[0].target.points", "101 points; a target has at most 100");

  std::string obstacles = "obstacles:\n";
  for (int i = 0; i < 101; ++i) obstacles += "  - sphere: {center: [1, 0, 0]}\n";
  expect_error(base_yaml() + obstacles, "obstacles", "101 obstacles; a scenario has at most 100");

  // Two arms of 100 points at horizon 100: each limit holds, but the controller would need about
  // 1.5 GB.
  text = one_arm + one_arm.substr(one_arm.find("  - base_link"));
  text.replace(text.rfind("r_camera_optical_frame"), 22, "l_camera_optical_frame");
  text.replace(text.find("POINTS"), 6, points(100));
  text.replace(text.find("POINTS"), 6, points(100));
  EXPECT_NO_THROW(load_scenario(write(text)));
  expect_error(text + "controller: {horizon: 100}\n", "controller.horizon",
               "the controller would need about");
  expect_error(text + "controller: {horizon: 100}\n", "controller.horizon",
               "MB: lower the horizon, or use fewer target points, obstacles or arms");
}
}  // namespace
