// The self-collision pairs computed from the model: adjacent links, links always within the
// clearance and links never within it are disabled, each with its reason; the rest get rows.
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/constraints/collision.hpp>
#include <vpc/geometry/self_collision.hpp>

#include "support/pr2_setup.hpp"

namespace {

using vpc::DisabledPair;
using vpc::LinkGeometry;
using vpc::Vec3;

// The reason of the disabled pair (a, b), or "" if it is checked.
std::string reason_of(const std::vector<DisabledPair>& pairs,
                      const std::string& a,
                      const std::string& b) {
  for (const DisabledPair& p : pairs) {
    if ((p.link1 == a && p.link2 == b) || (p.link1 == b && p.link2 == a)) return p.reason;
  }
  return "";
}

// Capsules on a PR2 arm whose relations are known from its kinematics: a ball at the shoulder
// lift point and one at the wrist centre are at least |0.4 - 0.321| - 0.02 apart at any
// configuration ("Never"); two capsules around the elbow point always overlap ("Always"); the
// upper arm and the elbow flex link are the parent and child of the elbow joint ("Adjacent");
// the forearm and the torso meet at some configurations and not at others (checked).
LinkGeometry<double> self_test_capsules(const vpc::ArmModel<double>& m) {
  LinkGeometry<double> g = LinkGeometry<double>::empty(m);
  g.add_capsule("torso_lift_link", -1, Vec3(-0.05, 0.0, -0.4), Vec3(-0.05, 0.0, 0.1), 0.1);
  g.add_capsule("r_shoulder_lift_link", 1, Vec3::Zero(), Vec3::Zero(), 0.01);
  g.add_capsule("r_upper_arm_link", 2, Vec3(0.3, 0, 0), Vec3(0.4, 0, 0), 0.03);
  g.add_capsule("r_elbow_flex_link", 3, Vec3::Zero(), Vec3(0.02, 0, 0), 0.03);
  g.add_capsule("r_forearm_link", 4, Vec3(0.0, 0, 0), Vec3(0.3, 0, 0), 0.05);
  g.add_capsule("r_wrist_roll_link", 6, Vec3::Zero(), Vec3::Zero(), 0.01);
  return g;
}

TEST(SelfCollision, EachPairHasItsReason) {
  const vpc::ArmModel<double> arm = vpc::test::pr2_arm("r");
  const LinkGeometry<double> links = self_test_capsules(arm);
  const std::vector<DisabledPair> pairs = vpc::disabled_self_pairs(arm, links, 0.02);
  EXPECT_EQ(reason_of(pairs, "r_shoulder_lift_link", "r_wrist_roll_link"), "Never");
  EXPECT_EQ(reason_of(pairs, "r_upper_arm_link", "r_forearm_link"), "Always");
  EXPECT_EQ(reason_of(pairs, "r_upper_arm_link", "r_elbow_flex_link"), "Adjacent");
  EXPECT_EQ(reason_of(pairs, "r_elbow_flex_link", "r_forearm_link"), "Always");
  // Checked: the forearm swings through the torso's capsule at some configurations only.
  EXPECT_EQ(reason_of(pairs, "torso_lift_link", "r_forearm_link"), "");
  // Sorted by name, each pair once, link1 < link2.
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_LT(pairs[i].link1, pairs[i].link2);
    if (i > 0) {
      EXPECT_TRUE(std::tie(pairs[i - 1].link1, pairs[i - 1].link2) <
                  std::tie(pairs[i].link1, pairs[i].link2));
    }
  }
  // The same list for the same seed; the distance set then checks exactly the pairs left.
  EXPECT_EQ(vpc::disabled_self_pairs(arm, links, 0.02).size(), pairs.size());
  vpc::DistanceSetOptions o;
  o.self_collision = true;
  o.self_disabled = {pairs};
  const vpc::DistanceSet set({&arm}, {links}, {}, o);
  const std::size_t all = 6 * 5 / 2;
  EXPECT_EQ(static_cast<std::size_t>(set.size()) + pairs.size(), all);
  bool torso_forearm = false;
  for (vpc::Index p = 0; p < set.size(); ++p) {
    torso_forearm = torso_forearm || set.label(p) == "torso_lift|r_forearm";
  }
  EXPECT_TRUE(torso_forearm);
}

// The paper's segments take no part: an arm without fitted capsules disables nothing.
TEST(SelfCollision, ThePaperSegmentsHaveNoSelfPairs) {
  const vpc::ArmModel<double> arm = vpc::test::pr2_arm("r");
  EXPECT_TRUE(vpc::disabled_self_pairs(arm, LinkGeometry<double>(arm), 0.02).empty());
}

TEST(SelfCollision, BadArgumentsAreErrors) {
  const vpc::ArmModel<double> arm = vpc::test::pr2_arm("r");
  const LinkGeometry<double> links = self_test_capsules(arm);
  EXPECT_THROW(vpc::disabled_self_pairs(arm, links, -0.01), vpc::InvalidArgument);
  vpc::SelfCollisionSampling s;
  s.samples = 0;
  EXPECT_THROW(vpc::disabled_self_pairs(arm, links, 0.02, s), vpc::InvalidArgument);
  const vpc::ArmModel<double> left = vpc::test::pr2_arm("l");
  const LinkGeometry<double> planar =
      LinkGeometry<double>::empty(vpc::ArmModel<double>::from_urdf_file(
          vpc::test::models_dir() + "/planar_2dof.urdf", "base", "camera_optical_frame"));
  EXPECT_THROW(vpc::disabled_self_pairs(left, planar, 0.02), vpc::InvalidArgument);
}

}  // namespace
