// Reading chains from URDF with urdfdom: folding of fixed joints, limits, and every error path.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <vpc/kinematics/urdf_chain.hpp>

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

}  // namespace
