// The collision geometry of a URDF chain (parsers/urdf_collision.hpp through parsers/urdf.hpp):
// which links move with the chain and on which body, each shape kind with its origin, meshes
// resolved and scaled, and the errors that name the URDF, the link and the element.
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/camera_axes.hpp>
#include <vpc/parsers/urdf.hpp>

#include "support/matrix_compare.hpp"
#include "support/mesh_files.hpp"
#include "support/random.hpp"

namespace {

using vpc::Vec3;

// base (box) + plate fixed to it (sphere); shoulder -> upper (cylinder, sphere) + housing fixed
// to it (scaled mesh) + lid fixed to the housing; elbow -> fore (package:// mesh) -> wrist
// (fixed) -> tool (fixed, mesh) and camera_optical_frame (fixed, the tip). Off the chain: world
// above the base, a finger on a prismatic joint of the wrist (and its pad), and another arm on a
// revolute joint of the base, whose mesh does not exist.
const char* kArm = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="world"/>
  <joint name="world_joint" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="1 2 3"/></joint>
  <link name="base"><collision><origin xyz="0 0 0.05"/>
    <geometry><box size="0.2 0.4 0.1"/></geometry></collision></link>
  <link name="plate"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="plate_joint" type="fixed"><parent link="base"/><child link="plate"/>
    <origin xyz="0.1 0 0"/></joint>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="upper">
    <collision><origin xyz="0 0 0.15" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
    <collision name="knob"><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="housing"><collision><origin xyz="0.01 0 0"/>
    <geometry><mesh filename="meshes/box.stl" scale="2 2 2"/></geometry></collision></link>
  <joint name="housing_joint" type="fixed"><parent link="upper"/><child link="housing"/>
    <origin xyz="0 0.05 0.1" rpy="0.3 0 0"/></joint>
  <link name="lid"/>
  <joint name="lid_joint" type="fixed"><parent link="housing"/><child link="lid"/>
    <origin xyz="0 0 0.02" rpy="0 0 0.5"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.3" rpy="0 0.2 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="fore"><collision>
    <geometry><mesh filename="package://arm_meshes/tet.obj"/></geometry></collision></link>
  <link name="wrist"/>
  <joint name="wrist_joint" type="fixed"><parent link="fore"/><child link="wrist"/>
    <origin xyz="0 0 0.25" rpy="0.1 0.2 0.3"/></joint>
  <link name="tool"><collision>
    <geometry><mesh filename="MESH_DIR/meshes/box.stl" scale="2 2 2"/></geometry></collision></link>
  <joint name="tool_joint" type="fixed"><parent link="wrist"/><child link="tool"/>
    <origin xyz="0 0 0.05"/></joint>
  <link name="camera_optical_frame"/>
  <joint name="camera_joint" type="fixed"><parent link="wrist"/><child link="camera_optical_frame"/>
    <origin xyz="0.02 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/></joint>
  <link name="finger"><collision><geometry><box size="0.01 0.01 0.05"/></geometry></collision></link>
  <joint name="finger_joint" type="prismatic"><parent link="wrist"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <link name="pad"/>
  <joint name="pad_joint" type="fixed"><parent link="finger"/><child link="pad"/></joint>
  <link name="other"><collision><geometry><mesh filename="meshes/missing.stl"/></geometry>
    </collision></link>
  <joint name="other_joint" type="revolute"><parent link="base"/><child link="other"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

// A folder with the arm's URDF (arm.urdf), meshes/box.stl (a 0.1 m cube) and the package
// arm_meshes (pkg/tet.obj, a tetrahedron of side 0.2).
struct ArmFiles {
  vpc::test::TempDir dir;
  std::string urdf;
  std::string xml;
  vpc::UrdfOptions options;
  ArmFiles() {
    std::filesystem::create_directories(dir.file("meshes"));
    std::filesystem::create_directories(dir.file("pkg"));
    vpc::test::write_binary_stl(dir.file("meshes/box.stl"),
                                vpc::test::box_triangles(Vec3(0.05, 0.05, 0.05)));
    vpc::test::write_obj(dir.file("pkg/tet.obj"), vpc::test::tetrahedron_triangles(0.2));
    xml = kArm;
    xml.replace(xml.find("MESH_DIR"), 8, "file://" + dir.path());
    urdf = dir.file("arm.urdf");
    vpc::test::write_text(urdf, xml);
    options.packages["arm_meshes"] = dir.file("pkg");
  }
};

const vpc::LinkCollision& link_named(const vpc::ChainDescription& c, const std::string& name) {
  for (const vpc::LinkCollision& l : c.links) {
    if (l.link == name) return l;
  }
  throw std::runtime_error("no link " + name);
}

TEST(UrdfCollision, LinksOfTheChainAndWhatIsFixedToThem) {
  ArmFiles f;
  const vpc::ChainDescription c =
      vpc::parse_urdf_chain_file(f.urdf, "base", "camera_optical_frame", f.options);
  std::vector<std::string> names;
  std::vector<vpc::Index> bodies;
  for (const vpc::LinkCollision& l : c.links) {
    names.push_back(l.link);
    bodies.push_back(l.body);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"base", "plate", "upper", "housing", "lid", "fore",
                                             "wrist", "tool", "camera_optical_frame"}));
  EXPECT_EQ(bodies, (std::vector<vpc::Index>{-1, -1, 0, 0, 0, 1, 1, 1, 1}));
  // On a variable joint's child link the body frame is the link frame.
  EXPECT_TRUE(link_named(c, "upper").body_T_link.isApprox(vpc::Pose::Identity(), 1e-15));
  EXPECT_MATRIX_NEAR(link_named(c, "plate").body_T_link.translation(), Vec3(0.1, 0, 0), 1e-15);
}

// base_T_link at random q, from the links' body_T_link and FK, equals FK of the chain that ends
// at the link itself: a second path through the chain parser.
TEST(UrdfCollision, BodyTimesBodyTLinkIsTheLinkPose) {
  ArmFiles f;
  vpc::UrdfOptions optical = f.options;
  optical.camera_axes = vpc::CameraAxes::Optical;
  const auto model =
      vpc::ArmModel<double>::from_urdf_file(f.urdf, "base", "camera_optical_frame", optical);
  vpc::ArmData<double> data(model);
  vpc::test::Random rng;
  for (int trial = 0; trial < 20; ++trial) {
    const vpc::VecX q = rng.vector(2, -2, 2);
    vpc::forward_kinematics(model, q, data);
    for (const vpc::LinkCollision& l : model.chain().links) {
      const auto to_link = vpc::ArmModel<double>::from_urdf_file(f.urdf, "base", l.link, optical);
      ASSERT_EQ(to_link.dof(), l.body + 1) << l.link;
      vpc::ArmData<double> d(to_link);
      vpc::forward_kinematics(to_link, q.head(to_link.dof()), d);
      const vpc::Pose base_T_body =
          l.body < 0 ? vpc::Pose::Identity() : data.base_T_joint[static_cast<std::size_t>(l.body)];
      EXPECT_MATRIX_NEAR((base_T_body * l.body_T_link).matrix(), d.base_T_tip.matrix(), 1e-12)
          << l.link;
    }
  }
}

TEST(UrdfCollision, EachShapeWithItsOrigin) {
  ArmFiles f;
  const vpc::ChainDescription c =
      vpc::parse_urdf_chain_file(f.urdf, "base", "camera_optical_frame", f.options);
  const auto& base = link_named(c, "base").shapes;
  ASSERT_EQ(base.size(), 1u);
  EXPECT_EQ(base[0].kind, vpc::ShapeKind::Box);
  EXPECT_MATRIX_NEAR(base[0].half_extents, Vec3(0.1, 0.2, 0.05), 1e-15);
  EXPECT_MATRIX_NEAR(base[0].link_T_shape.translation(), Vec3(0, 0, 0.05), 1e-15);
  const auto& upper = link_named(c, "upper").shapes;  // two elements, in file order
  ASSERT_EQ(upper.size(), 2u);
  EXPECT_EQ(upper[0].kind, vpc::ShapeKind::Cylinder);
  EXPECT_DOUBLE_EQ(upper[0].radius, 0.04);
  EXPECT_DOUBLE_EQ(upper[0].length, 0.3);
  // rpy (0, pi/2, 0): the cylinder's z axis along the link's x axis.
  EXPECT_MATRIX_NEAR(upper[0].link_T_shape.linear().col(2), Vec3(1, 0, 0), 1e-12);
  EXPECT_MATRIX_NEAR(upper[0].link_T_shape.translation(), Vec3(0, 0, 0.15), 1e-15);
  EXPECT_EQ(upper[1].kind, vpc::ShapeKind::Sphere);
  EXPECT_DOUBLE_EQ(upper[1].radius, 0.05);
  const auto& housing = link_named(c, "housing").shapes;
  ASSERT_EQ(housing.size(), 1u);
  ASSERT_EQ(housing[0].kind, vpc::ShapeKind::Mesh);
  ASSERT_TRUE(housing[0].mesh);
  EXPECT_EQ(housing[0].mesh->source, f.dir.file("meshes/box.stl"));
  EXPECT_EQ(housing[0].mesh->vertices.size(), 8u);
  for (const Vec3& v : housing[0].mesh->vertices) {  // scale 2: the cube is 0.2 m
    EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 0.1, 1e-7);
  }
  EXPECT_MATRIX_NEAR(housing[0].link_T_shape.translation(), Vec3(0.01, 0, 0), 1e-15);
  // package:// resolved through the map.
  const auto& fore = link_named(c, "fore").shapes;
  ASSERT_EQ(fore.size(), 1u);
  EXPECT_EQ(fore[0].mesh->source, f.dir.file("pkg/tet.obj"));
  EXPECT_EQ(fore[0].mesh->triangles.size(), 4u);
  // The same file with the same scale (here named by a file:// URI) is read once and shared.
  EXPECT_EQ(link_named(c, "tool").shapes.at(0).mesh.get(), housing[0].mesh.get());
  EXPECT_TRUE(link_named(c, "lid").shapes.empty());
  EXPECT_TRUE(link_named(c, "camera_optical_frame").shapes.empty());
}

TEST(UrdfCollision, UrdfAsStringNeedsABaseFolderForRelativeMeshes) {
  ArmFiles f;
  vpc::UrdfOptions options = f.options;
  options.base_dir = f.dir.path();
  const vpc::ChainDescription c =
      vpc::parse_urdf_chain_string(f.xml, "base", "camera_optical_frame", options);
  EXPECT_EQ(link_named(c, "housing").shapes.at(0).mesh->source, f.dir.file("meshes/box.stl"));
  try {
    vpc::parse_urdf_chain_string(f.xml, "base", "camera_optical_frame", f.options, "arm.xml");
    ADD_FAILURE() << "no error";
  } catch (const vpc::ModelError& e) {
    const std::string what = e.what();
    for (const char* n : {"URDF 'arm.xml'", "link 'housing'", "'meshes/box.stl' is relative",
                          "UrdfOptions::base_dir"}) {
      EXPECT_NE(what.find(n), std::string::npos) << n << " not in " << what;
    }
  }
}

TEST(UrdfCollision, KinematicsOnlyListsTheLinksWithoutShapes) {
  ArmFiles f;
  vpc::UrdfOptions options;  // no package map: the meshes would not resolve
  options.collision = false;
  const vpc::ChainDescription c =
      vpc::parse_urdf_chain_string(f.xml, "base", "camera_optical_frame", options);
  ASSERT_EQ(c.links.size(), 9u);
  for (const vpc::LinkCollision& l : c.links) EXPECT_TRUE(l.shapes.empty()) << l.link;
  EXPECT_EQ(link_named(c, "housing").body, 0);
}

TEST(UrdfCollision, OtherArmOfAPr2IsNotInTheChain) {
  const vpc::ChainDescription c = vpc::parse_urdf_chain_file(
      std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf", "torso_lift_link", "r_camera_optical_frame");
  ASSERT_EQ(c.links.size(), 13u);  // the torso and the right arm's 12 links
  EXPECT_EQ(c.links.front().link, "torso_lift_link");
  EXPECT_EQ(c.links.back().link, "r_camera_optical_frame");
  for (const vpc::LinkCollision& l : c.links) {
    EXPECT_NE(l.link.rfind("l_", 0), 0u) << l.link << " (left arm) is in the right arm's chain";
  }
  EXPECT_EQ(link_named(c, "r_gripper_palm_link").body, 6);
}

// A robot of one link `base` with the given collision geometry (and origin).
std::string one_link(const std::string& geometry, const std::string& origin = "") {
  return "<robot name=\"r\">\n<link name=\"base\">\n<collision>" + origin + "<geometry>" +
         geometry + "</geometry></collision>\n</link>\n</robot>";
}

void expect_urdf_error(const std::string& xml, std::initializer_list<std::string> needles) {
  try {
    vpc::parse_urdf_chain_string(xml, "base", "base", vpc::UrdfOptions{}, "bad.urdf");
    ADD_FAILURE() << "no vpc::ModelError for " << xml;
  } catch (const vpc::ModelError& e) {
    const std::string what = e.what();
    for (const std::string& n : needles) {
      EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    }
  }
}

TEST(UrdfCollision, DimensionsMustBeFiniteAndPositive) {
  const std::string at = "URDF 'bad.urdf': link 'base', <collision> 1";
  expect_urdf_error(one_link("<box size=\"-1 1 1\"/>"),
                    {at + " <box>: size x = -1", "expected a finite value > 0 m"});
  expect_urdf_error(one_link("<box size=\"1 1 0\"/>"), {at + " <box>: size z = 0"});
  expect_urdf_error(one_link("<cylinder radius=\"0.1\" length=\"0\"/>"),
                    {at + " <cylinder>: length = 0"});
  expect_urdf_error(one_link("<sphere radius=\"-2\"/>"), {at + " <sphere>: radius = -2"});
  expect_urdf_error(one_link("<mesh filename=\"/a.stl\" scale=\"0 1 1\"/>"),
                    {at + " <mesh filename='/a.stl'>: scale = (0, 1, 1)"});
}

// Each origin is finite, their sum is not: the link's body_T_link would be.
TEST(UrdfCollision, FixedTransformsMustStayFinite) {
  const std::string xml = R"(<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
    <joint name="ba" type="fixed"><parent link="base"/><child link="a"/><origin xyz="1e308 0 0"/>
    </joint><joint name="ab" type="fixed"><parent link="a"/><child link="b"/>
    <origin xyz="1e308 0 0"/></joint></robot>)";
  expect_urdf_error(xml, {"URDF 'bad.urdf': link 'b'", "non-finite transform"});
}

// urdfdom drops a <collision> whose numbers do not parse and keeps the model: vpc refuses it.
TEST(UrdfCollision, ShapesUrdfdomWouldDropAreRefused) {
  for (const char* g : {"<box size=\"nan 1 1\"/>", "<sphere radius=\"1e999\"/>",
                        "<box size=\"1 1\"/>", "<sphere radius=\"0.5abc\"/>", ""}) {
    expect_urdf_error(one_link(g), {"link 'base', <collision> 1 (line 3) cannot be read"});
  }
  expect_urdf_error(one_link("<sphere radius=\"1\"/>", "<origin xyz=\"nan 0 0\"/>"),
                    {"<collision> 1 (line 3)", "<origin xyz rpy>"});
}

TEST(UrdfCollision, MeshesThatCannotBeReadNameTheLinkAndTheFile) {
  vpc::test::TempDir dir;
  expect_urdf_error(
      one_link("<mesh filename=\"" + dir.file("none.stl") + "\"/>"),
      {"URDF 'bad.urdf': link 'base', <collision> 1 <mesh filename=", "none.stl", "no such file"});
  expect_urdf_error(one_link("<mesh filename=\"package://robot_description/a.stl\"/>"),
                    {"link 'base'", "package 'robot_description'", "the map is empty"});
  expect_urdf_error(one_link("<mesh filename=\"\"/>"), {"link 'base'", "empty mesh file name"});
  vpc::test::Triangles open = vpc::test::box_triangles(Vec3(1, 1, 1));
  open.resize(10);
  vpc::test::write_ascii_stl(dir.file("open.stl"), open);
  expect_urdf_error(one_link("<mesh filename=\"" + dir.file("open.stl") + "\"/>"),
                    {"link 'base'", "open.stl", "edges bound one triangle only"});
}

}  // namespace
