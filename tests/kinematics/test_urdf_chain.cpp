// Reading chains from URDF with urdfdom: folding of fixed joints, limits, the links that move
// with the chain, the camera's axes, and every error path.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/camera_axes.hpp>
#include <vpc/parsers/urdf.hpp>

#include "support/matrix_compare.hpp"

namespace {

// A small tree: base -> j1 (revolute z) -> fixed -> j2 (continuous x) -> fixed -> tip, and a
// side branch base -> side.
const char* kTree = R"(<?xml version="1.0"?>
<robot name="tree">
  <link name="base"/><link name="l1"/><link name="l1b"/><link name="l2"/><link name="tip"/>
  <link name="side"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 2"/><limit lower="-1" upper="2" effort="1" velocity="1.5"/></joint>
  <joint name="f1" type="fixed"><parent link="l1"/><child link="l1b"/><origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="j2" type="continuous"><parent link="l1b"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit effort="1" velocity="3"/></joint>
  <joint name="f2" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.05 0 0"/></joint>
  <joint name="fs" type="fixed"><parent link="base"/><child link="side"/></joint>
</robot>)";

// A robot with links base and tip (and m when `with_middle`) joined by `joint_xml`.
std::string with_joint(const std::string& joint_xml, bool with_middle = false) {
  return std::string(R"(<robot name="r"><link name="base"/><link name="tip"/>)") +
         (with_middle ? R"(<link name="m"/>)" : "") + joint_xml + "</robot>";
}

TEST(UrdfChain, FoldsFixedJointsIntoTheirNeighbours) {
  const vpc::ChainDescription c = vpc::parse_urdf_chain_string(kTree, "base", "tip");
  ASSERT_EQ(c.joints.size(), 2u);
  EXPECT_EQ(c.joints[0].name, "j1");
  EXPECT_EQ(c.joints[1].name, "j2");
  EXPECT_EQ(c.joints[0].type, vpc::JointType::Revolute);
  EXPECT_EQ(c.joints[1].type, vpc::JointType::Continuous);
  EXPECT_MATRIX_NEAR(c.joints[0].axis, vpc::Vec3::UnitZ(), 1e-15);  // normalised
  EXPECT_MATRIX_NEAR(c.joints[0].parent_T_joint.translation(), vpc::Vec3(0, 0, 0.1), 1e-15);
  // j2's frame includes the fixed f1 (rotated by 90 deg about z, then 0.3 along the new x).
  EXPECT_MATRIX_NEAR(c.joints[1].parent_T_joint.translation(), vpc::Vec3(0.2, 0.3, 0), 1e-12);
  EXPECT_MATRIX_NEAR(c.last_T_tip.translation(), vpc::Vec3(0.05, 0, 0), 1e-15);
  EXPECT_DOUBLE_EQ(c.joints[0].lower, -1.0);
  EXPECT_DOUBLE_EQ(c.joints[0].upper, 2.0);
  EXPECT_DOUBLE_EQ(c.joints[0].velocity_limit, 1.5);
  EXPECT_TRUE(std::isinf(c.joints[1].lower) && c.joints[1].lower < 0);
  EXPECT_TRUE(std::isinf(c.joints[1].upper) && c.joints[1].upper > 0);
  EXPECT_DOUBLE_EQ(c.joints[1].velocity_limit, 3.0);
  EXPECT_EQ(c.source, "<string>");
}

TEST(UrdfChain, SubChainAndEmptyChain) {
  const vpc::ChainDescription c = vpc::parse_urdf_chain_string(kTree, "l1b", "tip");
  ASSERT_EQ(c.joints.size(), 1u);
  EXPECT_EQ(c.joints[0].name, "j2");
  const vpc::ChainDescription e = vpc::parse_urdf_chain_string(kTree, "base", "side");
  EXPECT_TRUE(e.joints.empty());
}

TEST(UrdfChain, PrismaticJointsAreSupported) {
  const auto c = vpc::parse_urdf_chain_string(
      with_joint(R"(<joint name="slide" type="prismatic"><parent link="base"/><child link="tip"/>
      <axis xyz="1 0 0"/><limit lower="0" upper="0.4" effort="1" velocity="0.2"/></joint>)"),
      "base", "tip");
  ASSERT_EQ(c.joints.size(), 1u);
  EXPECT_EQ(c.joints[0].type, vpc::JointType::Prismatic);
  EXPECT_DOUBLE_EQ(c.joints[0].upper, 0.4);
}

// Runs `f`, expects a vpc::ModelError whose message contains every string of `needles`.
template <typename F>
void expect_model_error(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "no vpc::ModelError thrown";
  } catch (const vpc::ModelError& e) {
    const std::string what = e.what();
    for (const std::string& n : needles) {
      EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    }
  }
}

TEST(UrdfChain, MissingFileNamesThePath) {
  expect_model_error([] { vpc::parse_urdf_chain_file("/nonexistent/arm.urdf", "a", "b"); },
                     {"/nonexistent/arm.urdf", "cannot open"});
}

TEST(UrdfChain, UnparsableXmlNamesTheSource) {
  expect_model_error([] { vpc::parse_urdf_chain_string("<robot><link", "a", "b", "bad.urdf"); },
                     {"bad.urdf", "does not parse"});
  expect_model_error([] { vpc::parse_urdf_chain_string("not xml at all", "a", "b"); },
                     {"<string>", "does not parse"});
}

TEST(UrdfChain, AbsentLinksAreNamed) {
  expect_model_error([] { vpc::parse_urdf_chain_string(kTree, "nope", "tip"); },
                     {"base link 'nope'", "not found"});
  expect_model_error([] { vpc::parse_urdf_chain_string(kTree, "base", "camera"); },
                     {"tip link 'camera'", "not found"});
}

TEST(UrdfChain, TipNotBelowBase) {
  expect_model_error([] { vpc::parse_urdf_chain_string(kTree, "tip", "base"); },
                     {"'base' is not below base link 'tip'"});
  expect_model_error([] { vpc::parse_urdf_chain_string(kTree, "side", "tip"); },
                     {"not below base link 'side'"});
}

// urdfdom accepts these and would send the walk up the tree into an endless loop.
TEST(UrdfChain, JointsThatDoNotFormATreeAreRefused) {
  const std::string links = R"(<link name="base"/><link name="a"/><link name="b"/>)";
  const auto fixed = [](const char* name, const char* parent, const char* child) {
    return std::string("<joint name=\"") + name + "\" type=\"fixed\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/></joint>";
  };
  expect_model_error(
      [&] {
        vpc::parse_urdf_chain_string("<robot name=\"r\">" + links + fixed("ab", "a", "b") +
                                         fixed("ba", "b", "a") + "</robot>",
                                     "base", "a", "cyc.urdf");
      },
      {"URDF 'cyc.urdf'", "is its own ancestor", "expected a tree"});
  expect_model_error(
      [&] {
        vpc::parse_urdf_chain_string("<robot name=\"r\">" + links + fixed("pa", "base", "a") +
                                         fixed("ab", "a", "b") + fixed("ba", "b", "a") + "</robot>",
                                     "base", "b");
      },
      {"joint 'ba'", "link 'a' is already the child of joint 'pa'", "one parent joint per link"});
  expect_model_error(
      [&] {
        vpc::parse_urdf_chain_string(
            "<robot name=\"r\">" + links + fixed("aa", "a", "a") + "</robot>", "base", "a");
      },
      {"joint 'aa' has link 'a' as its parent and its child"});
}

TEST(UrdfChain, UnsupportedJointsAreNamed) {
  expect_model_error(
      [] {
        vpc::parse_urdf_chain_string(
            with_joint(R"(<joint name="free" type="floating"><parent link="base"/>
            <child link="tip"/></joint>)"),
            "base", "tip");
      },
      {"joint 'free'", "unsupported type"});
  expect_model_error(
      [] {
        vpc::parse_urdf_chain_string(
            with_joint(R"(<joint name="a" type="revolute"><parent link="base"/><child link="m"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
            <joint name="b" type="revolute"><parent link="m"/><child link="tip"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
            <mimic joint="a"/></joint>)",
                       true),
            "base", "tip");
      },
      {"joint 'b'", "mimic"});
}

// Each link of the chain and the links fixed to them, with the body that moves them: f1's
// child l1b moves with j1 (body 0) through f1's origin, `side` is fixed to the base.
TEST(UrdfChain, LinksCarryTheirBodyAndTheFixedTransforms) {
  const vpc::ChainDescription c = vpc::parse_urdf_chain_string(kTree, "base", "tip");
  std::vector<std::string> names;
  for (const vpc::LinkCollision& l : c.links) names.push_back(l.link);
  EXPECT_EQ(names, (std::vector<std::string>{"base", "side", "l1", "l1b", "l2", "tip"}));
  const std::vector<vpc::Index> bodies{-1, -1, 0, 0, 1, 1};
  for (std::size_t i = 0; i < c.links.size(); ++i) EXPECT_EQ(c.links[i].body, bodies[i]) << i;
  EXPECT_MATRIX_NEAR(c.links[3].body_T_link.translation(), vpc::Vec3(0.2, 0, 0), 1e-15);
  EXPECT_MATRIX_NEAR(c.links[3].body_T_link.linear().col(0), vpc::Vec3(0, 1, 0), 1e-15);
  EXPECT_MATRIX_NEAR(c.links[5].body_T_link.translation(), vpc::Vec3(0.05, 0, 0), 1e-15);
  EXPECT_TRUE(c.links[2].body_T_link.isApprox(vpc::Pose::Identity(), 1e-15));
  // A sub-chain's base is the body -1 link; the links above it are not listed.
  const vpc::ChainDescription sub = vpc::parse_urdf_chain_string(kTree, "l1b", "tip");
  ASSERT_EQ(sub.links.size(), 3u);
  EXPECT_EQ(sub.links[0].link, "l1b");
  EXPECT_EQ(sub.links[0].body, -1);
}

TEST(CameraAxes, AutoAcceptsOpticalFrameNames) {
  EXPECT_TRUE(vpc::is_optical_frame_name("r_camera_optical_frame"));
  EXPECT_TRUE(vpc::is_optical_frame_name("camera_optical_frame"));
  EXPECT_TRUE(vpc::is_optical_frame_name("head_cam_optical"));
  EXPECT_FALSE(vpc::is_optical_frame_name("tool0"));
  EXPECT_FALSE(vpc::is_optical_frame_name("optical"));
  EXPECT_FALSE(vpc::is_optical_frame_name("camera_link"));
  const auto model = vpc::ArmModel<double>::from_urdf_file(
      std::string(VPC_MODELS_DIR) + "/planar_2dof.urdf", "base", "camera_optical_frame");
  EXPECT_EQ(model.tip_link(), "camera_optical_frame");
}

TEST(CameraAxes, AutoRefusesAnotherNameAndSaysWhatToDo) {
  const std::string xml = with_joint(R"(<link name="tool0"/>
      <joint name="j" type="revolute"><parent link="base"/><child link="tip"/>
      <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="t" type="fixed"><parent link="tip"/><child link="tool0"/></joint>)");
  expect_model_error([&] { vpc::ArmModel<double>::from_urdf_string(xml, "base", "tool0"); },
                     {"tip link 'tool0'", "not named as an optical frame", "optical_frame",
                      "CameraAxes::Optical", "CameraAxes::XForward"});
  vpc::UrdfOptions optical;
  optical.camera_axes = vpc::CameraAxes::Optical;
  const auto model = vpc::ArmModel<double>::from_urdf_string(xml, "base", "tool0", optical);
  EXPECT_TRUE(model.last_T_tip().isApprox(vpc::Pose::Identity(), 1e-15));  // used as is
  // The chain parser itself reads a chain to any link.
  EXPECT_EQ(vpc::parse_urdf_chain_string(xml, "base", "tool0").joints.size(), 1u);
}

// XForward on planar_prismatic.urdf's x-forward `tip` gives the pose of its camera_optical_frame
// (the model file's own rpy(-pi/2, 0, -pi/2)), and the camera's z axis is the tip's x axis.
TEST(CameraAxes, XForwardAppendsTheRotationToTheOpticalFrame) {
  const std::string file = std::string(VPC_MODELS_DIR) + "/planar_prismatic.urdf";
  vpc::UrdfOptions xforward, optical;
  xforward.camera_axes = vpc::CameraAxes::XForward;
  optical.camera_axes = vpc::CameraAxes::Optical;
  const auto camera = vpc::ArmModel<double>::from_urdf_file(file, "base", "tip", xforward);
  const auto tip = vpc::ArmModel<double>::from_urdf_file(file, "base", "tip", optical);
  const auto reference =
      vpc::ArmModel<double>::from_urdf_file(file, "base", "camera_optical_frame");
  vpc::ArmData<double> dc(camera), dt(tip), dr(reference);
  vpc::VecX q(2);
  for (const double q1 : {-1.0, 0.3, 2.0}) {
    q << q1, 0.1;
    vpc::forward_kinematics(camera, q, dc);
    vpc::forward_kinematics(tip, q, dt);
    vpc::forward_kinematics(reference, q, dr);
    EXPECT_MATRIX_NEAR(dc.base_T_tip.matrix(), dr.base_T_tip.matrix(), 1e-12);
    const vpc::Mat3 R = dc.base_T_tip.linear(), Rt = dt.base_T_tip.linear();
    EXPECT_MATRIX_NEAR(R.col(2), Rt.col(0), 1e-12);   // optical axis = tip's forward x
    EXPECT_MATRIX_NEAR(R.col(0), -Rt.col(1), 1e-12);  // image right = tip's -y
    EXPECT_MATRIX_NEAR(R.col(1), -Rt.col(2), 1e-12);  // image down = tip's -z
    EXPECT_MATRIX_NEAR(dc.base_T_tip.translation(), dt.base_T_tip.translation(), 1e-15);
  }
}

}  // namespace
