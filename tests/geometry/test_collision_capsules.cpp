// The distance set on capsules fixed in body frames (the robot's own shapes): rows per pair of
// bodies with their active member, the base as a body, arms placed in one world frame,
// self-collision rows, clearances and exclusions per pair, their errors, and gradients against
// finite differences.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/constraints/collision.hpp>
#include <vpc/geometry/segment_distance.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using ::testing::HasSubstr;

using vpc::DistancePairKind;
using vpc::DistanceSet;
using vpc::DistanceSetOptions;
using vpc::Index;
using vpc::LinkGeometry;
using vpc::LinkMatch;
using vpc::MatX;
using vpc::PairRule;
using vpc::Pose;
using vpc::Vec3;
using vpc::VecX;

// A PR2 arm's own capsules, by hand: the torso (base), the upper arm and the forearm on their
// bodies, and the wrist with a gripper (two links on the last body).
LinkGeometry<double> pr2_capsules(const vpc::ArmModel<double>& m, const std::string& side) {
  LinkGeometry<double> g = LinkGeometry<double>::empty(m);
  g.add_capsule("torso_lift_link", -1, Vec3(-0.1, 0, -0.3), Vec3(-0.1, 0, 0.2), 0.12);
  g.add_capsule(side + "_upper_arm_link", 2, Vec3(0.05, 0, 0), Vec3(0.35, 0, 0), 0.07);
  g.add_capsule(side + "_forearm_link", 4, Vec3(0.05, 0, 0), Vec3(0.28, 0, 0), 0.05);
  g.add_capsule(side + "_wrist_roll_link", 6, Vec3(0, 0, 0), Vec3(0.08, 0, 0), 0.04);
  g.add_capsule(side + "_gripper_palm_link", 6, Vec3(0.08, 0, 0), Vec3(0.18, 0, 0), 0.03);
  return g;
}

struct CapsuleArms {
  vpc::ArmModel<double> right = vpc::test::pr2_arm("r");
  vpc::ArmModel<double> left = vpc::test::pr2_arm("l");
  std::vector<const vpc::ArmModel<double>*> models() const { return {&right, &left}; }
  std::vector<LinkGeometry<double>> links() const {
    return {pr2_capsules(right, "r"), pr2_capsules(left, "l")};
  }
};

// The distances and clearances of `set` at the stacked joint vector q (FK inside).
struct CapsuleEvaluator {
  const DistanceSet& set;
  std::vector<const vpc::ArmModel<double>*> models;

  VecX distances(const VecX& q, MatX* J = nullptr, VecX* d_min = nullptr) const {
    std::vector<vpc::ArmData<double>> data;
    std::vector<const vpc::ArmData<double>*> ptrs;
    data.reserve(models.size());
    Index off = 0;
    for (const auto* m : models) {
      data.emplace_back(*m);
      vpc::forward_kinematics(*m, q.segment(off, m->dof()), data.back());
      off += m->dof();
    }
    for (const auto& d : data) ptrs.push_back(&d);
    VecX d(set.size()), clearance(set.size());
    MatX J_local(set.size(), set.total_dof());
    set.compute(ptrs, 0.0, d, &clearance, J_local);
    if (J != nullptr) *J = J_local;
    if (d_min != nullptr) *d_min = clearance;
    return d;
  }
};

// Rows: one per pair of bodies of the two arms, then per body and obstacle, then per pair of
// bodies of one arm; labels name the first capsule of each. The two arms of one robot share its
// torso: an arm against the torso is its own self-collision pair, not an arm-arm one; on two
// bases the arms' bases are paired with the other arm's links (never with each other).
TEST(DistanceSetCapsules, RowsArePairsOfBodies) {
  const CapsuleArms arms;
  DistanceSetOptions o;
  o.self_collision = true;
  const DistanceSet set(arms.models(), arms.links(),
                        {vpc::Obstacle::sphere(Vec3(0.8, 0, 0), 0.05, "fruit")}, o);
  ASSERT_EQ(set.groups(0).size(), 4u);  // base, upper arm, forearm, wrist + gripper
  EXPECT_EQ(set.groups(0)[3].members.size(), 2u);
  // Arm-arm: 3 x 3 moving bodies; obstacle: 3 moving bodies each (the static base and the
  // static fruit are left out); self: 4 choose 2 per arm.
  ASSERT_EQ(set.size(), 9 + 2 * 3 + 2 * 6);
  EXPECT_EQ(set.pair(0).kind, DistancePairKind::ArmArm);
  EXPECT_EQ(set.label(0), "r_upper_arm|l_upper_arm");
  EXPECT_EQ(set.pair(9).kind, DistancePairKind::ArmObstacle);
  EXPECT_EQ(set.label(9), "r_upper_arm|fruit");
  EXPECT_EQ(set.pair(15).kind, DistancePairKind::SelfCollision);
  EXPECT_EQ(set.pair(15).arm_b, 0);
  EXPECT_EQ(set.label(15), "torso_lift|r_upper_arm");
  // The left arm on a base of its own: its torso and the right one are two objects.
  const vpc::ArmModel<double> moved = arms.left.placed(Pose(Eigen::Translation3d(0, 1.0, 0)));
  const DistanceSet apart({&arms.right, &moved},
                          {pr2_capsules(arms.right, "r"), pr2_capsules(moved, "l")}, {},
                          DistanceSetOptions{});
  ASSERT_EQ(apart.size(), 15);
  EXPECT_EQ(apart.label(0), "torso_lift|l_upper_arm");
}

// A row's distance is its nearest member's, against the capsule-capsule distance computed here.
TEST(DistanceSetCapsules, ARowIsItsNearestMember) {
  const CapsuleArms arms;
  const DistanceSet set(arms.models(), arms.links(), {});
  const CapsuleEvaluator ev{set, arms.models()};
  vpc::test::Random rng;
  const std::vector<LinkGeometry<double>> links = arms.links();
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = rng.vector(14, -1.0, 1.0);
    const VecX d = ev.distances(q);
    vpc::ArmData<double> dr(arms.right), dl(arms.left);
    vpc::forward_kinematics(arms.right, q.head(7), dr);
    vpc::forward_kinematics(arms.left, q.tail(7), dl);
    for (Index p = 0; p < set.size(); ++p) {
      const vpc::DistancePair& pair = set.pair(p);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Index i : set.groups(0)[static_cast<std::size_t>(pair.link_a)].members) {
        for (const Index j : set.groups(1)[static_cast<std::size_t>(pair.link_b)].members) {
          const auto r = vpc::segment_segment_distance(links[0].start(dr, i), links[0].end(dr, i),
                                                       links[1].start(dl, j), links[1].end(dl, j));
          nearest =
              std::min(nearest, r.distance - links[0].link(i).radius - links[1].link(j).radius);
        }
      }
      EXPECT_NEAR(d(p), nearest, 1e-12) << set.label(p);
    }
  }
}

// Every row's gradient, the base's capsules included, against central differences of FK and
// the distance, at random configurations (rows near a switch of member are skipped).
TEST(DistanceSetCapsules, GradientsMatchFiniteDifferences) {
  const CapsuleArms arms;
  DistanceSetOptions o;
  o.self_collision = true;
  const DistanceSet set(arms.models(), arms.links(),
                        {vpc::Obstacle::box(Pose(Eigen::Translation3d(0.7, 0.0, -0.2)),
                                            Vec3(0.1, 0.2, 0.05), "crate")},
                        o);
  const CapsuleEvaluator ev{set, arms.models()};
  vpc::test::Random rng;
  int checked = 0;
  for (int trial = 0; trial < vpc::test::test_trials(40); ++trial) {
    const VecX q = rng.vector(14, -1.2, 1.2);
    MatX J;
    const VecX d = ev.distances(q, &J);
    const MatX J_num = vpc::test::numerical_jacobian(
        [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(ev.distances(x)); }, q, 1e-7);
    for (Index p = 0; p < set.size(); ++p) {
      if (d(p) < -0.3) continue;  // deep overlaps of crossed axes: no gradient defined
      // A member switch within the difference step shows as a kink: skip it.
      const VecX dp = ev.distances(q + 1e-5 * VecX::Ones(14)),
                 dm = ev.distances(q - 1e-5 * VecX::Ones(14));
      if (std::abs(dp(p) + dm(p) - 2 * d(p)) > 1e-8) continue;
      EXPECT_MATRIX_NEAR(J.row(p), J_num.row(p), 1e-6) << set.label(p) << ", d = " << d(p);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

// Two copies of one arm placed 0.8 m apart in the world: the distance set measures them in the
// world frame, and their bases (both at body -1) are never paired.
TEST(DistanceSetCapsules, ArmsPlacedInOneWorldFrame) {
  const vpc::ArmModel<double> base = vpc::test::pr2_arm("r");
  const vpc::ArmModel<double> a = base.placed(Pose(Eigen::Translation3d(0, 0.4, 0)));
  const vpc::ArmModel<double> b =
      base.placed(Pose(Eigen::Translation3d(0.6, -0.4, 0)) *
                  Eigen::AngleAxisd(3.14159265358979323846, Vec3::UnitZ()));
  const std::vector<const vpc::ArmModel<double>*> models = {&a, &b};
  const DistanceSet set(models, {pr2_capsules(a, "r"), pr2_capsules(b, "r")}, {});
  const CapsuleEvaluator ev{set, models};
  // At q = 0 arm a reaches along +x from its shoulder at y = 0.4 - 0.188; arm b, turned about z
  // at x = 0.6, reaches back along -x from y = -0.4 + 0.188: their upper arms lie side by side,
  // 0.424 m apart, less both radii.
  const VecX d = ev.distances(VecX::Zero(14));
  for (Index p = 0; p < set.size(); ++p) {
    EXPECT_FALSE(set.groups(0)[static_cast<std::size_t>(set.pair(p).link_a)].body < 0 &&
                 set.groups(1)[static_cast<std::size_t>(set.pair(p).link_b)].body < 0);
  }
  vpc::ArmData<double> da(a);
  vpc::forward_kinematics(a, VecX::Zero(7), da);
  EXPECT_MATRIX_NEAR(da.origins.col(0), Vec3(0, 0.4 - 0.188, 0), 1e-15);
  EXPECT_MATRIX_NEAR(da.world_T_base.translation(), Vec3(0, 0.4, 0), 0.0);
  double upper_arms = std::numeric_limits<double>::infinity();
  for (Index p = 0; p < set.size(); ++p) {
    if (set.label(p) == "r_upper_arm|r_upper_arm") upper_arms = d(p);
  }
  EXPECT_NEAR(upper_arms, 2 * (0.4 - 0.188) - 0.14, 1e-12);
}

// Rules: a clearance of its own for one pair, a pair left out, and a later rule over an earlier
// one; d_min reports each row's active member's clearance.
TEST(DistanceSetCapsules, ClearancesAndExclusionsPerPair) {
  const CapsuleArms arms;
  DistanceSetOptions o;
  o.d_min = 0.1;
  o.rules = {PairRule::clearance({0, "r_forearm_link"}, {1, "l_forearm_link"}, 0.05),
             PairRule::exclude({0, "r_upper_arm_link"}, {1, ""}),
             PairRule::clearance({-1, "r_gripper_palm_link"}, {-1, ""}, 0.3),
             PairRule::clearance({-1, "r_gripper_palm_link"}, {1, "l_forearm_link"}, 0.2)};
  const DistanceSet set(arms.models(), arms.links(), {}, o);
  const CapsuleEvaluator ev{set, arms.models()};
  // The right upper arm is left out against every left link: 2 x 3 rows remain.
  ASSERT_EQ(set.size(), 2 * 3);
  VecX d_min;
  ev.distances(VecX::Zero(14), nullptr, &d_min);
  for (Index p = 0; p < set.size(); ++p) {
    EXPECT_NE(set.label(p).rfind("r_upper_arm|", 0), 0u) << set.label(p);
    if (set.label(p) == "r_forearm|l_forearm") {
      EXPECT_EQ(d_min(p), 0.05);
    }
    if (set.label(p) == "r_forearm|l_upper_arm") {
      EXPECT_EQ(d_min(p), 0.1);
    }
  }
  // The wrist body has the wrist (0.1) and the gripper (0.3 or 0.2) against the left forearm:
  // its row's clearance is that of the member with the least slack.
  vpc::test::Random rng;
  int gripper = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const VecX d = ev.distances(rng.vector(14, -1, 1), nullptr, &d_min);
    for (Index p = 0; p < set.size(); ++p) {
      if (set.label(p) == "r_wrist_roll|l_forearm") {
        EXPECT_TRUE(d_min(p) == 0.1 || d_min(p) == 0.2) << d_min(p);
        gripper += d_min(p) == 0.2 ? 1 : 0;
      }
      if (set.label(p) == "r_wrist_roll|l_wrist_roll") {
        EXPECT_TRUE(d_min(p) == 0.1 || d_min(p) == 0.3) << d_min(p);
      }
    }
  }
  EXPECT_GT(gripper, 0);
}

// Self-collision rows leave out the disabled pairs, and not a pair of capsules on one body.
TEST(DistanceSetCapsules, SelfCollisionLeavesOutTheDisabledPairs) {
  const CapsuleArms arms;
  DistanceSetOptions o;
  o.self_collision = true;
  o.inter_arm = false;
  o.self_disabled = {{{"r_upper_arm_link", "torso_lift_link", "Adjacent"},
                      {"r_forearm_link", "r_upper_arm_link", "Adjacent"},
                      {"r_wrist_roll_link", "r_forearm_link", "Adjacent"}},
                     {}};
  const DistanceSet set(arms.models(), arms.links(), {}, o);
  std::vector<std::string> right;
  for (Index p = 0; p < set.size(); ++p) {
    if (set.pair(p).arm_a == 0) right.push_back(set.label(p));
  }
  // Right: 6 body pairs less the 2 whose only members are disabled; the wrist body keeps its
  // gripper against the forearm. Left: its 6.
  std::sort(right.begin(), right.end());
  EXPECT_EQ(right, (std::vector<std::string>{"r_forearm|r_wrist_roll", "r_upper_arm|r_wrist_roll",
                                             "torso_lift|r_forearm", "torso_lift|r_wrist_roll"}));
  EXPECT_EQ(set.size(), 4 + 6);
}

// Every rule and disabled pair is checked against the arms, links and obstacles it names.
TEST(DistanceSetCapsules, BadRulesAreErrorsThatNameThem) {
  const CapsuleArms arms;
  const auto build = [&](DistanceSetOptions o) {
    return DistanceSet(arms.models(), arms.links(),
                       {vpc::Obstacle::sphere(Vec3(1, 0, 0), 0.1, "fruit")}, o);
  };
  const auto message = [&](DistanceSetOptions o) {
    try {
      build(o);
    } catch (const vpc::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DistanceSetOptions o;
  o.rules = {PairRule::exclude({0, "r_forarm_link"}, {1, ""})};
  EXPECT_THAT(message(o), HasSubstr("no arm 1 has a link 'r_forarm_link'"));
  EXPECT_THAT(message(o), HasSubstr("'r_forearm_link'"));
  o.rules = {PairRule::exclude({0, ""}, std::string("branch"))};
  EXPECT_THAT(message(o), HasSubstr("no obstacle is named 'branch'"));
  o.rules = {PairRule::clearance({0, ""}, {1, ""}, -0.1)};
  EXPECT_THAT(message(o), HasSubstr("clearances[0] (arm 1 / any link with arm 2 / any link)"));
  EXPECT_THAT(message(o), HasSubstr("d_min = -0.1"));
  o.rules = {PairRule::exclude({2, ""}, {1, ""})};
  EXPECT_THAT(message(o), HasSubstr("arm 2 out of range"));
  o.rules.clear();
  o.self_disabled = {{{"r_upper_arm_link", "r_elbow_link", "User"}}, {}};
  EXPECT_THAT(message(o), HasSubstr("names link 'r_elbow_link', which the arm does not have"));
  o.self_disabled = {{}};
  EXPECT_THAT(message(o), HasSubstr("expected none or one per arm (2)"));
  o.self_disabled.clear();
  o.rules = {PairRule::exclude({0, ""}, std::string("*")),
             PairRule::exclude({1, ""}, std::string("fruit"))};
  EXPECT_EQ(build(o).size(), 9);  // every obstacle pair left out; the arm pairs remain
}

// A placement that is not a rigid transform is refused, naming the arm's base.
TEST(DistanceSetCapsules, APlacementMustBeRigid) {
  const vpc::ArmModel<double> arm = vpc::test::pr2_arm("r");
  Pose scaled = Pose::Identity();
  scaled.linear() *= 1.5;
  EXPECT_THROW(arm.placed(scaled), vpc::ModelError);
  Pose mirrored = Pose::Identity();
  mirrored.linear()(2, 2) = -1.0;
  try {
    arm.placed(mirrored);
    ADD_FAILURE() << "a mirrored frame was accepted";
  } catch (const vpc::ModelError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'torso_lift_link'"));
    EXPECT_THAT(e.what(), HasSubstr("det R = -1"));
  }
  Pose shifted(Eigen::Translation3d(0.1, std::nan(""), 0));
  EXPECT_THROW(arm.placed(shifted), vpc::ModelError);
  EXPECT_TRUE(arm.placed(Pose::Identity()).at_origin());
  EXPECT_FALSE(arm.placed(Pose(Eigen::Translation3d(0.1, 0, 0))).at_origin());
}

}  // namespace
