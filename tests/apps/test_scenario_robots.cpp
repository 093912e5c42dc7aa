// Tests of the robots of a scenario (apps/scenario/scenario_robot.hpp): a model file per arm, read with
// its collision shapes and the packages of its meshes; arms placed in F_b by base_pose; the
// camera axes; the SRDF of an arm's disabled self-collision pairs; what scenario.json records of
// them; and every error of these keys.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/problem/vpc_problem.hpp>

#include "scenario_files.hpp"
#include "support/mesh_files.hpp"

namespace {

using namespace vpc_scenario_test;  // NOLINT: the shared helpers and fixture

const std::string kUr5 = std::string(VPC_MODELS_DIR) + "/ur5.urdf";

/// One UR5 arm of models/ur5.urdf named `name`, with `extra` keys (indented as its keys), its
/// target a square seen at q_init = q_star (the arm raised, the wrist bent).
std::string ur5_arm(const std::string& name, const std::string& extra = "") {
  return "  - name: " + name + "\n    model_file: " + kUr5 +
         "\n    base_link: base_link\n    camera_link: camera_optical_frame\n" + extra +
         "    q_init: [0, -pi/2, 0, -pi/2, 0, 0]\n    q_star: [0, -pi/2, 0, -pi/2, 0, 0]\n"
         "    target: {square: {side: 0.1, depth: 1.0}}\n";
}

/// Two UR5 arms on one cell: `west` at the origin, `east` 0.8 m along x and turned to face it.
std::string two_ur5(const std::string& west_extra = "", const std::string& east_extra = "") {
  return "arms:\n" + ur5_arm("west", west_extra) +
         ur5_arm("east", "    base_pose: {xyz: [0.8, 0, 0], rpy: [0, 0, pi]}\n" + east_extra) +
         "simulation: {duration: 1}\n";
}

vpc::Pose fk(const vpc::ArmModel<double>& model, const VecX& q) {
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, q, data);
  return data.base_T_tip;
}

// Two copies of models/ur5.urdf, each its own model file, 0.8 m apart: each model holds its base
// pose, forward kinematics gives the world frame F_b, and the URDF's shapes are read.
TEST_F(ScenarioFiles, TwoUr5ArmsArePlacedInOneFrame) {
  const Scenario sc = load_scenario(write(two_ur5()));
  ASSERT_EQ(sc.arms.size(), 2u);
  EXPECT_EQ(sc.model_file, "");  // no top-level model file: every arm has its own
  const std::string ur5 = std::filesystem::canonical(kUr5).string();
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    EXPECT_EQ(arm.model_file, ur5);
    EXPECT_EQ(arm.robot, "ur5");
    EXPECT_EQ(arm.camera_axes, vpc::CameraAxes::Auto);
    EXPECT_FALSE(arm.self_disabled.has_value());
    std::size_t shapes = 0;
    for (const vpc::LinkCollision& l : arm.model->chain().links) shapes += l.shapes.size();
    EXPECT_EQ(shapes, 26u);  // the URDF's 24 arm primitives, the tool and the camera housing
  }
  EXPECT_TRUE(sc.arms[0].model->at_origin());
  EXPECT_TRUE(sc.arms[1].base_xyz.isApprox(Vec3(0.8, 0, 0)));
  EXPECT_DOUBLE_EQ(sc.arms[1].base_rpy.z(), kPi);
  vpc::Pose world_T_east = vpc::Pose::Identity();
  world_T_east.translation() = Vec3(0.8, 0, 0);
  world_T_east.linear() = Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(sc.arms[1].model->world_T_base().isApprox(world_T_east, 1e-15));
  // FK in F_b: the base pose times the arm's own FK.
  const vpc::ArmModel<double> alone =
      vpc::ArmModel<double>::from_urdf_file(kUr5, "base_link", "camera_optical_frame");
  const VecX& q = sc.arms[1].q_init;
  EXPECT_TRUE(fk(*sc.arms[1].model, q).isApprox(world_T_east * fk(alone, q), 1e-12));
  EXPECT_TRUE(fk(*sc.arms[0].model, q).isApprox(fk(alone, q), 1e-15));
  // The targets are in F_b: east's square is centred 1 m along its camera's axis.
  const vpc::Pose cam = fk(*sc.arms[1].model, *sc.arms[1].q_star);
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : sc.arms[1].target.points) centre += p / 4.0;
  EXPECT_TRUE(centre.isApprox(cam.translation() + cam.linear().col(2), 1e-12));
  const std::string json = vpc::app::to_json(sc);
  for (const std::string& key : std::vector<std::string>{
           "\"model_file\": \"\"", "\"model_file\": \"" + ur5 + "\"", "\"robot\": \"ur5\"",
           "\"base_pose\": {\"xyz\": [0.8, 0, 0], \"rpy\": [0, 0, 3.1415926535897931]}",
           "\"base_pose\": {\"xyz\": [0, 0, 0], \"rpy\": [0, 0, 0]}", "\"camera_axes\": \"auto\"",
           "\"srdf\": null", "\"self_disabled\": null", "\"packages\": {}", "\"clearances\": []",
           "\"collision_model\": \"capsules\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
}

// Arms from separate files with different base links need a base pose; a model file per arm
// overrides the top-level one; every arm needs one or the other.
TEST_F(ScenarioFiles, EveryArmHasAModelAndAPlace) {
  const std::string pr2 = std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf";
  const std::string mixed =
      "model_file: " + pr2 + "\narms:\n" + ur5_arm("ur5") +
      "  - name: pr2\n    base_link: torso_lift_link\n"
      "    camera_link: r_camera_optical_frame\nPOSE"
      "    q_init: [0, 0, 0, 0, 0, 0, 0]\n    q_star: [0.1, 0, 0, 0, 0, 0, 0]\n"
      "    target: {square: {side: 0.1, depth: 1.0}}\n";
  const auto with_pose = [&](const std::string& pose) {
    std::string y = mixed;
    y.replace(y.find("POSE"), 4, pose);
    return y;
  };
  const Scenario sc = load_scenario(write(with_pose("    base_pose: {xyz: [0, 1.5, 0.3]}\n")));
  EXPECT_EQ(sc.model_file, std::filesystem::canonical(pr2).string());
  EXPECT_EQ(sc.arms[0].model_file, std::filesystem::canonical(kUr5).string());
  EXPECT_EQ(sc.arms[1].model_file, sc.model_file);
  EXPECT_EQ(sc.arms[1].robot, "pr2_arms");
  EXPECT_TRUE(sc.arms[1].base_rpy.isZero());
  EXPECT_TRUE(sc.arms[1].model->world_T_base().translation().isApprox(Vec3(0, 1.5, 0.3)));
  expect_error(with_pose(""), "arms[1].base_link",
               "base link 'torso_lift_link' differs from arms[0].base_link 'base_link' and "
               "neither arm has a base_pose; give each arm's base_pose in the common frame F_b");
  // A pose of zero places nothing.
  expect_error(with_pose("    base_pose: {xyz: [0, 0, 0]}\n"), "arms[1].base_link",
               "neither arm has a base_pose");
  expect_error(with_pose("    base_pose: {xyz: [0, 1.5]}\n"), "arms[1].base_pose.xyz",
               "expected 3 values, got 2");
  expect_error(with_pose("    base_pose: {xyz: [0, 1.5, 0], rpy: [0, 0, .nan]}\n"),
               "arms[1].base_pose.rpy[2]", "expected a finite number");
  expect_error(with_pose("    base_pose: {xzy: [0, 1.5, 0]}\n"), "arms[1].base_pose.xzy",
               "did you mean 'xyz'?");
  // Without a top-level model file, every arm names its own.
  std::string own = with_pose("    base_pose: {xyz: [0, 1.5, 0]}\n");
  own.erase(0, own.find('\n') + 1);
  expect_error(own, "arms[1].model_file",
               "missing required key: there is no top-level model_file; give this arm's model "
               "file, or one at the top level");
  std::string none = base_yaml();
  none.erase(0, none.find('\n') + 1);
  expect_error(none, "model_file", "missing required key");
  expect_error(two_ur5("    model_file: x\n"), "arms[0].model_file", "duplicate key");
  std::string missing = two_ur5();
  missing.replace(missing.find(kUr5), kUr5.size(), "no_such_arm.urdf");
  expect_error(missing, "arms[0].model_file",
               "model file '" + (dir_ / "no_such_arm.urdf").string() +
                   "' does not exist (resolved relative to the scenario's directory)");
}

// camera_axes: x_forward makes a tip that looks along its x axis (the public description's
// ee_link) the camera; auto refuses a tip not named as an optical frame, and says what to set.
TEST_F(ScenarioFiles, CameraAxesStateTheTipsConvention) {
  std::string ee = two_ur5("    camera_axes: x_forward\n");
  ee.replace(ee.find("camera_optical_frame"), 20, "ee_link");
  const Scenario sc = load_scenario(write(ee));
  EXPECT_EQ(sc.arms[0].camera_axes, vpc::CameraAxes::XForward);
  EXPECT_EQ(sc.arms[0].camera_link, "ee_link");
  vpc::UrdfOptions as_is;
  as_is.camera_axes = vpc::CameraAxes::Optical;
  const vpc::ArmModel<double> link =
      vpc::ArmModel<double>::from_urdf_file(kUr5, "base_link", "ee_link", as_is);
  const VecX& q = sc.arms[0].q_init;
  const vpc::Pose cam = fk(*sc.arms[0].model, q), ee_link = fk(link, q);
  // The optical axis z is ee_link's x; the image x is -y, the image y is -z (REP 103).
  EXPECT_TRUE(cam.linear().col(2).isApprox(ee_link.linear().col(0), 1e-12));
  EXPECT_TRUE(cam.linear().col(0).isApprox(-ee_link.linear().col(1), 1e-12));
  EXPECT_TRUE(cam.translation().isApprox(ee_link.translation(), 1e-15));
  EXPECT_NE(vpc::app::to_json(sc).find("\"camera_axes\": \"x_forward\""), std::string::npos);
  // optical: the tip used as it is.
  std::string optical = ee;
  optical.replace(optical.find("x_forward"), 9, "optical");
  const Scenario so = load_scenario(write(optical));
  EXPECT_TRUE(fk(*so.arms[0].model, q).isApprox(ee_link, 1e-15));
  std::string automatic = ee;
  automatic.replace(automatic.find("x_forward"), 9, "auto");
  expect_error(automatic, "arms[0].camera_link",
               "tip link 'ee_link' is not named as an optical frame (*optical_frame, *_optical); "
               "state its axes with arms[0].camera_axes: optical (its z axis is the optical axis) "
               "or x_forward");
  std::string typo = ee;
  typo.replace(typo.find("x_forward"), 9, "xforward");
  expect_error(typo, "arms[0].camera_axes", "did you mean 'x_forward'?");
}

// srdf: the file's disabled pairs between two links of the arm, checked against every link of
// the arm's URDF, go to the arm (the ArmTask and the ground truth); the rest of a whole robot's
// SRDF is left out.
TEST_F(ScenarioFiles, SrdfPairsGoToTheArm) {
  write(
      "<robot name=\"ur5\">\n"
      "  <disable_collisions link1=\"base_link\" link2=\"shoulder_link\" reason=\"Adjacent\"/>\n"
      "  <disable_collisions link1=\"forearm_link\" link2=\"upper_arm_link\" "
      "reason=\"Adjacent\"/>\n"
      "  <disable_collisions link1=\"ee_link\" link2=\"base_link\" reason=\"Never\"/>\n"
      "</robot>\n",
      "ur5.srdf");
  const Scenario sc = load_scenario(write(two_ur5("    srdf: ur5.srdf\n")));
  EXPECT_EQ(sc.arms[0].srdf, (std::filesystem::canonical(dir_) / "ur5.srdf").string());
  ASSERT_TRUE(sc.arms[0].self_disabled.has_value());
  ASSERT_EQ(sc.arms[0].self_disabled->size(), 2u);  // ee_link has no shape: no row to leave out
  EXPECT_EQ((*sc.arms[0].self_disabled)[1].link1, "forearm_link");
  EXPECT_EQ((*sc.arms[0].self_disabled)[1].reason, "Adjacent");
  EXPECT_FALSE(sc.arms[1].self_disabled.has_value());
  EXPECT_TRUE(sc.warnings.empty());
  const std::string json = vpc::app::to_json(sc);
  EXPECT_NE(json.find("\"srdf\": \"" + sc.arms[0].srdf + "\""), std::string::npos) << json;
  EXPECT_NE(json.find("{\"link1\": \"base_link\", \"link2\": \"shoulder_link\", \"reason\": "
                      "\"Adjacent\"}"),
            std::string::npos)
      << json;
  // The problem vpc_run builds checks every other pair: the SRDF's list replaces the computed one.
  std::vector<vpc::ArmTask> tasks;
  for (const auto& a : sc.arms) {
    tasks.push_back({*a.model, a.target.s_star, a.target.z_star, a.self_disabled});
  }
  const vpc::VpcProblem problem(tasks, sc.obstacles, sc.controller);
  ASSERT_EQ(problem.self_disabled(0).size(), 2u);
  EXPECT_EQ(problem.self_disabled(0)[0].link2, "shoulder_link");
  EXPECT_GT(problem.self_disabled(1).size(), 2u);  // computed from the model
  // The estimate counts arm 1's computed self pairs too (it does not sample the model): a bound.
  EXPECT_GE(vpc::app::controller_size(sc).distances, problem.distance_set().size());

  // A whole robot's SRDF with no pair of this arm: a warning.
  write("<robot name=\"ur5\"><disable_collisions link1=\"ee_link\" link2=\"tool0\"/></robot>",
        "other.srdf");
  const Scenario none = load_scenario(write(two_ur5("    srdf: other.srdf\n")));
  EXPECT_TRUE(none.arms[0].self_disabled && none.arms[0].self_disabled->empty());
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_NE(none.warnings[0].find("arms[0].srdf: none of the 1 pairs of"), std::string::npos)
      << none.warnings[0];
  // Errors: a link the URDF does not have (with the nearest), a missing or broken file.
  write(
      "<robot name=\"ur5\">\n<disable_collisions link1=\"base_link\" link2=\"forarm_link\"/>\n"
      "</robot>\n",
      "typo.srdf");
  expect_error(two_ur5("    srdf: typo.srdf\n"), "arms[0].srdf",
               "line 2: <disable_collisions> link2 = 'forarm_link' is not a link of the robot");
  expect_error(two_ur5("    srdf: typo.srdf\n"), "arms[0].srdf", "the nearest is 'forearm_link'");
  expect_error(two_ur5("", "    srdf: none.srdf\n"), "arms[1].srdf",
               "none.srdf': cannot open the file (no such file); expected an existing, readable "
               "file (resolved relative to the scenario's directory)");
  write("<robot>", "broken.srdf");
  expect_error(two_ur5("    srdf: broken.srdf\n"), "arms[0].srdf", "the XML does not parse");
  expect_error(two_ur5("    srdf: \"\"\n"), "arms[0].srdf", "empty path");
}

/// A one-joint arm whose link is a mesh named `mesh` (package://mypkg/meshes/box.stl by default).
std::string mesh_arm_urdf(const std::string& mesh = "package://mypkg/meshes/box.stl") {
  return "<robot name=\"cell\">\n  <link name=\"base\"/>\n"
         "  <joint name=\"pan\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
         "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>"
         "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n"
         "  <link name=\"arm\"><collision><origin xyz=\"0.2 0 0\"/><geometry><mesh filename=\"" +
         mesh +
         "\"/></geometry></collision></link>\n"
         "  <joint name=\"cam\" type=\"fixed\"><parent link=\"arm\"/>"
         "<child link=\"cam_optical_frame\"/>"
         "<origin xyz=\"0.4 0 0\" rpy=\"-1.5707963267948966 0 -1.5707963267948966\"/></joint>\n"
         "  <link name=\"cam_optical_frame\"/>\n</robot>\n";
}

// packages: the folders of package:// mesh names, relative to the scenario's folder; the mesh is
// read into the arm's model. A mesh that cannot be found, read or closed, or a package without a
// folder, is an error of the model file's key, with what the library said.
TEST_F(ScenarioFiles, PackagesResolveTheMeshes) {
  std::filesystem::create_directories(dir_ / "pkg" / "meshes");
  vpc::test::write_ascii_stl((dir_ / "pkg" / "meshes" / "box.stl").string(),
                             vpc::test::box_triangles(Vec3(0.2, 0.05, 0.05)));
  write(mesh_arm_urdf(), "cell.urdf");
  const std::string arm =
      "arms:\n  - {name: pan, base_link: base, camera_link: cam_optical_frame, q_init: [0.1],\n"
      "     q_star: [0], target: {square: {side: 0.1, depth: 1.0}}}\n";
  const Scenario sc = load_scenario(write("model_file: cell.urdf\npackages: {mypkg: pkg}\n" + arm));
  const std::string pkg = (std::filesystem::canonical(dir_) / "pkg").string();
  ASSERT_EQ(sc.packages.size(), 1u);
  EXPECT_EQ(sc.packages.at("mypkg"), pkg);
  const vpc::LinkCollision* link = nullptr;
  for (const vpc::LinkCollision& l : sc.arms[0].model->chain().links) {
    if (l.link == "arm") link = &l;
  }
  ASSERT_NE(link, nullptr);
  ASSERT_EQ(link->shapes.size(), 1u);
  ASSERT_EQ(link->shapes[0].kind, vpc::ShapeKind::Mesh);
  EXPECT_EQ(link->shapes[0].mesh->triangles.size(), 12u);
  EXPECT_NE(vpc::app::to_json(sc).find("\"packages\": {\"mypkg\": \"" + pkg + "\"}"),
            std::string::npos);

  // Without the package, or with a folder that is not there or not a folder.
  expect_error("model_file: cell.urdf\n" + arm, "model_file",
               "cannot read the collision shapes of the chain base -> cam_optical_frame: URDF '");
  expect_error("model_file: cell.urdf\n" + arm, "model_file",
               "package 'mypkg' is not in the package map (the map is empty); expected the "
               "package's folder in the map (the scenario's packages)");
  std::string own = arm;
  own.replace(own.find("{name: pan,"), 11, "{name: pan, model_file: cell.urdf,");
  expect_error(own, "arms[0].model_file", "package 'mypkg' is not in the package map");
  expect_error("model_file: cell.urdf\npackages: {mypkg: nowhere}\n" + arm, "packages.mypkg",
               "folder '" + (dir_ / "nowhere").string() +
                   "' does not exist (resolved relative to the scenario's directory)");
  expect_error("model_file: cell.urdf\npackages: {mypkg: cell.urdf}\n" + arm, "packages.mypkg",
               "is not a folder");
  expect_error("model_file: cell.urdf\npackages: [pkg]\n" + arm, "packages",
               "expected a mapping of package names to folders");
  expect_error("model_file: cell.urdf\npackages: {my/pkg: pkg}\n" + arm, "packages.my/pkg",
               "is not a ROS package name");
  // A mesh that is not there, not closed, or of an unknown format.
  std::filesystem::create_directories(dir_ / "empty");
  expect_error("model_file: cell.urdf\npackages: {mypkg: empty}\n" + arm, "model_file",
               "box.stl': cannot open the file (no such file)");
  vpc::test::write_ascii_stl((dir_ / "open.stl").string(),
                             {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}});
  write(mesh_arm_urdf("open.stl"), "open.urdf");
  expect_error("model_file: open.urdf\n" + arm, "model_file", "expected a closed mesh");
  write(mesh_arm_urdf("box.ply"), "ply.urdf");
  expect_error("model_file: ply.urdf\n" + arm, "model_file", "unknown mesh format");
}

}  // namespace
