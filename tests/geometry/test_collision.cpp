// The distance set of eq. (16): the paper's q_init figures, pair layout and labels, gradients
// against finite differences of FK + distance (random, nearly parallel and nearly touching links,
// every obstacle shape, moving obstacles), several arms, and no allocation in compute().

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/constraints/collision.hpp>
#include <vpc/kinematics/pr2_convention.hpp>

#include "support/allocation_counter.hpp"
#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using vpc::test::pr2_arm;

using vpc::DistancePairKind;
using vpc::DistanceSet;
using vpc::Index;
using vpc::MatX;
using vpc::Obstacle;
using vpc::Pose;
using vpc::Vec3;
using vpc::VecX;

const std::string kCollisionModels = VPC_MODELS_DIR;

// The paper's setting: right arm first, left arm second (pr2_convention.hpp).
struct PaperArms {
  vpc::ArmModel<double> right = pr2_arm("r");
  vpc::ArmModel<double> left = pr2_arm("l");
  std::vector<const vpc::ArmModel<double>*> models() const { return {&right, &left}; }
};

// Distances at the stacked URDF joint vector q of all arms (FK inside): the function whose
// finite differences check J_d_q.
struct Evaluator {
  const DistanceSet& set;
  std::vector<const vpc::ArmModel<double>*> models;
  double t = 0.0;

  VecX distances(const VecX& q, MatX* J = nullptr) const {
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
    VecX d(set.size());
    MatX J_local(set.size(), set.total_dof());
    set.compute(ptrs, t, d, J_local);
    if (J != nullptr) *J = J_local;
    return d;
  }
};

// Compares J_d_q with central differences row by row, skipping rows where the distance is too
// small for its gradient to be defined (crossing links) or where the pair is not unique.
void expect_gradient_matches(
    const Evaluator& ev, const VecX& q, double h, double tol, const std::string& what) {
  MatX J;
  const VecX d = ev.distances(q, &J);
  const MatX J_num = vpc::test::numerical_jacobian(
      [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(ev.distances(x)); }, q, h);
  for (Index i = 0; i < d.size(); ++i) {
    if (d(i) + 1.0 < 1e-6) continue;  // (radii are < 1 m)
    EXPECT_MATRIX_NEAR(J.row(i), J_num.row(i), tol)
        << what << ": pair " << ev.set.label(i) << ", d = " << d(i);
  }
}

// Paper §5, q_init (both arms straight forward): the right arm is 0.115 m from the point obstacle
// (0.79, -0.27, -0.08) and the arms are 0.376 m apart (Fig. 16 at t = 0).
TEST(DistanceSet, Pr2PaperInitialConfiguration) {
  const PaperArms arms;
  const DistanceSet set(arms.models(),
                        {Obstacle::sphere(Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")});
  ASSERT_EQ(set.size(), 16 + 8);
  const Evaluator ev{set, arms.models()};
  const VecX q = vpc::paper_to_urdf(vpc::pr2_paper_q_init());
  ASSERT_TRUE(q.isZero(1e-15));
  const VecX d = ev.distances(q);
  double arms_apart = std::numeric_limits<double>::infinity();
  double right_obstacle = arms_apart, left_obstacle = arms_apart;
  for (Index i = 0; i < set.size(); ++i) {
    const vpc::DistancePair& p = set.pair(i);
    if (p.kind == DistancePairKind::ArmArm) {
      arms_apart = std::min(arms_apart, d(i));
    } else {
      (p.arm_a == 0 ? right_obstacle : left_obstacle) =
          std::min(p.arm_a == 0 ? right_obstacle : left_obstacle, d(i));
    }
  }
  EXPECT_NEAR(right_obstacle, 0.115, 1e-3);
  EXPECT_NEAR(right_obstacle, std::hypot(0.27 - 0.188, 0.08), 1e-12);
  EXPECT_NEAR(arms_apart, 0.376, 1e-12);
  EXPECT_GT(left_obstacle, 0.4);
}

// Layout: inter-arm pairs first (arm, link, link), then link–obstacle pairs; labels name them.
TEST(DistanceSet, PairLayoutAndLabels) {
  const PaperArms arms;
  const DistanceSet set(arms.models(), {Obstacle::sphere(Vec3(0.5, 0, 0), 0.1, "ball"),
                                        Obstacle::box(Pose::Identity(), Vec3(1, 1, 0.1), "table")});
  ASSERT_EQ(set.size(), 16 + 2 * 4 * 2);
  EXPECT_EQ(set.total_dof(), 14);
  EXPECT_EQ(set.dof_offset(1), 7);
  EXPECT_EQ(set.label(0), "r_shoulder_pan|l_shoulder_pan");
  EXPECT_EQ(set.label(1), "r_shoulder_pan|l_upper_arm_roll");
  EXPECT_EQ(set.label(15), "r_wrist_roll|l_wrist_roll");
  EXPECT_EQ(set.label(16), "r_shoulder_pan|ball");
  EXPECT_EQ(set.label(17), "r_shoulder_pan|table");
  EXPECT_EQ(set.label(31), "l_wrist_roll|table");
  EXPECT_EQ(set.pair(5).arm_b, 1);
  EXPECT_EQ(set.pair(5).link_a, 1);
  EXPECT_EQ(set.pair(5).link_b, 1);
  EXPECT_EQ(set.pair(20).kind, DistancePairKind::ArmObstacle);
  EXPECT_EQ(set.pair(20).obstacle, 0);
  // Switching groups off.
  vpc::DistanceSetOptions only_arms;
  only_arms.obstacles = false;
  EXPECT_EQ(DistanceSet(arms.models(), {Obstacle::sphere(Vec3::Zero(), 0)}, only_arms).size(), 16);
  vpc::DistanceSetOptions only_obstacles;
  only_obstacles.inter_arm = false;
  EXPECT_EQ(DistanceSet(arms.models(), {Obstacle::sphere(Vec3::Zero(), 0)}, only_obstacles).size(),
            8);
}

// Every distance gradient against central differences of FK + distance at random configurations,
// with capsule radii and every obstacle shape.
TEST(DistanceSet, GradientMatchesFiniteDifferencesAtRandomConfigurations) {
  const PaperArms arms;
  vpc::DistanceSetOptions options;
  options.link_radius = 0.03;
  const DistanceSet set(
      arms.models(),
      {Obstacle::sphere(Vec3(0.6, -0.3, -0.1), 0.05, "ball"),
       Obstacle::box(Pose(Eigen::Translation3d(0.7, 0.0, -0.4)), Vec3(0.3, 0.5, 0.05), "table"),
       Obstacle::cylinder(Pose(Eigen::Translation3d(0.8, 0.3, 0.2)), 0.05, 0.6, "trunk"),
       Obstacle::capsule(Pose(Eigen::Translation3d(0.6, 0.1, 0.3)), 0.04, 0.3, "branch")},
      options);
  const Evaluator ev{set, arms.models()};
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(40); ++trial) {
    VecX q(14);
    q << rng.vector(7, -1.0, 1.0), rng.vector(7, -1.0, 1.0);
    q(1) = rng.uniform(-0.4, 1.3);  // lifts within their limits
    q(8) = rng.uniform(-0.4, 1.3);
    expect_gradient_matches(ev, q, 1e-6, 1e-6, "trial " + std::to_string(trial));
  }
}

// Nearly parallel links: both arms straight forward (q_init) with pans differing by 1e-4..1e-2 rad,
// where the closest points slide fast along the links; and the exactly parallel q_init itself,
// whose translational derivatives (lift and pan of a straight arm) are still exact.
TEST(DistanceSet, GradientMatchesFiniteDifferencesForNearlyParallelLinks) {
  const PaperArms arms;
  const DistanceSet set(arms.models(), {});
  const Evaluator ev{set, arms.models()};
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(30); ++trial) {
    VecX q = VecX::Zero(14);
    const double angle = std::pow(10.0, rng.uniform(-4, -2));
    q(0) = rng.uniform(-0.3, 0.3);
    q(7) = q(0) + (trial % 2 == 0 ? angle : -angle);
    q(1) = q(8) = rng.uniform(-0.2, 0.2);  // same lift: the links stay coplanar and nearly parallel
    // Smaller steps: the closest points move by ~h / angle^2.
    expect_gradient_matches(ev, q, 1e-9, 2e-5, "angle " + std::to_string(angle));
  }
}

// Links about to touch: configurations where the closest pair of links is 2e-3 .. 2e-2 apart,
// found by bisecting the right pan between a configuration with the arms apart and one where they
// come closer than the target.
TEST(DistanceSet, GradientMatchesFiniteDifferencesForLinksAboutToTouch) {
  const PaperArms arms;
  const DistanceSet set(arms.models(), {Obstacle::sphere(Vec3(0.5, -0.2, 0.0), 0.05, "ball")});
  const Evaluator ev{set, arms.models()};
  const auto closest_links = [&](const VecX& q) { return ev.distances(q).head(16).minCoeff(); };
  vpc::test::Random rng;
  int checked = 0;
  for (int trial = 0; trial < 20 * vpc::test::test_trials(200) && checked < 20; ++trial) {
    VecX q(14);
    q << rng.vector(7, -1.0, 1.0), rng.vector(7, -1.0, 1.0);
    q(1) = rng.uniform(-0.4, 1.3);
    q(8) = rng.uniform(-0.4, 1.3);
    const double target = std::pow(10.0, rng.uniform(-2.7, -1.7));
    if (closest_links(q) < 0.05) continue;
    VecX qq = q;
    double lo = q(0), hi = q(0) + 1.5;  // turning the right arm to the left
    qq(0) = hi;
    if (closest_links(qq) > target) continue;
    for (int i = 0; i < 50; ++i) {
      qq(0) = 0.5 * (lo + hi);
      (closest_links(qq) > target ? lo : hi) = qq(0);
    }
    qq(0) = lo;
    const double closest = closest_links(qq);
    ASSERT_NEAR(closest, target, 1e-6);
    expect_gradient_matches(ev, qq, 1e-8, 1e-5, "about to touch, d = " + std::to_string(closest));
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// A moving obstacle is measured at the requested time; its gradient is still in q only.
TEST(DistanceSet, MovingObstacleUsesTheRequestedTime) {
  const PaperArms arms;
  const Obstacle ball =
      Obstacle::sphere(Vec3(0.5, -0.188, 0.3), 0.0, "ball").with_motion([](double t) {
        Pose p = Pose::Identity();
        p.translation() = Vec3(0.5, -0.188, 0.3 - 0.1 * t);
        return p;
      });
  vpc::DistanceSetOptions options;
  options.inter_arm = false;
  const DistanceSet set(arms.models(), {ball}, options);
  Evaluator ev{set, arms.models()};
  const VecX q = VecX::Zero(14);
  for (double t : {0.0, 1.0, 2.5}) {
    ev.t = t;
    const VecX d = ev.distances(q);
    // Right arm along y = -0.188, z = 0; the ball comes down from 0.3.
    EXPECT_NEAR(d.head(4).minCoeff(), 0.3 - 0.1 * t, 1e-12) << "t " << t;
    expect_gradient_matches(ev, q, 1e-6, 1e-6, "t " + std::to_string(t));
  }
}

// Per-link radii: every distance shrinks by the radii of its links.
TEST(DistanceSet, PerLinkRadiiShiftTheDistances) {
  const PaperArms arms;
  const std::vector<Obstacle> obstacles = {Obstacle::sphere(Vec3(0.79, -0.27, -0.08), 0.0)};
  const DistanceSet bare(arms.models(), obstacles);
  std::vector<vpc::LinkGeometry<double>> links = {vpc::LinkGeometry<double>(arms.right, 0.04),
                                                  vpc::LinkGeometry<double>(arms.left, 0.04)};
  links[0].set_radius("r_forearm_roll", 0.06);
  const DistanceSet fat(arms.models(), links, obstacles);
  vpc::test::Random rng;
  const VecX q = rng.vector(14, -0.5, 0.5);
  const VecX d0 = Evaluator{bare, arms.models()}.distances(q);
  const VecX d1 = Evaluator{fat, arms.models()}.distances(q);
  for (Index i = 0; i < bare.size(); ++i) {
    const vpc::DistancePair& p = bare.pair(i);
    double r = fat.links(p.arm_a).link(p.link_a).radius;
    if (p.kind == DistancePairKind::ArmArm) r += fat.links(p.arm_b).link(p.link_b).radius;
    EXPECT_NEAR(d1(i), d0(i) - r, 1e-12) << bare.label(i);
  }
}

// Three arms (the PR2 pair and a third arm above them): all pairs of arms, columns in model order.
TEST(DistanceSet, ThreeArmsStackTheirJoints) {
  const PaperArms arms;
  const auto third = vpc::ArmModel<double>::from_urdf_file(
      kCollisionModels + "/third_arm.urdf", "torso_lift_link", "c_camera_optical_frame");
  const vpc::LinkGeometry<double> third_links(third);
  const std::vector<const vpc::ArmModel<double>*> models = {&arms.right, &arms.left, &third};
  const DistanceSet set(models, {Obstacle::sphere(Vec3(0.4, 0.0, 0.2), 0.02)});
  const Index n3 = third_links.size();
  EXPECT_EQ(set.size(), 4 * 4 + 4 * n3 + 4 * n3 + (8 + n3));
  EXPECT_EQ(set.total_dof(), 14 + third.dof());
  EXPECT_EQ(set.dof_offset(2), 14);
  const Evaluator ev{set, models};
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(10); ++trial) {
    const VecX q = rng.vector(set.total_dof(), -0.8, 0.8);
    expect_gradient_matches(ev, q, 1e-6, 1e-6, "three arms, trial " + std::to_string(trial));
  }
}

TEST(DistanceSet, SizeMismatchesThrow) {
  const PaperArms arms;
  const DistanceSet set(arms.models(), {Obstacle::sphere(Vec3::Zero(), 0.1)});
  vpc::ArmData<double> dr(arms.right), dl(arms.left);
  VecX d(set.size());
  MatX J(set.size(), 14);
  EXPECT_THROW(set.compute({&dr}, 0.0, d, J), vpc::InvalidArgument);
  VecX d_short(3);
  EXPECT_THROW(set.compute({&dr, &dl}, 0.0, d_short, J), vpc::InvalidArgument);
  MatX J_bad(set.size(), 13);
  EXPECT_THROW(set.compute({&dr, &dl}, 0.0, d, J_bad), vpc::InvalidArgument);
  EXPECT_THROW(set.compute({&dr, nullptr}, 0.0, d, J), vpc::InvalidArgument);
  EXPECT_THROW(DistanceSet({&arms.right, nullptr}, {}), vpc::InvalidArgument);
  vpc::DistanceSetOptions bad;
  bad.link_radius = -0.1;
  EXPECT_THROW(DistanceSet(arms.models(), {}, bad), vpc::InvalidArgument);
  // A link geometry built for a different model.
  const auto planar = vpc::ArmModel<double>::from_urdf_file(kCollisionModels + "/planar_2dof.urdf",
                                                            "base", "camera_optical_frame");
  EXPECT_THROW(
      DistanceSet(arms.models(),
                  {vpc::LinkGeometry<double>(arms.right), vpc::LinkGeometry<double>(planar)}, {}),
      vpc::InvalidArgument);
}

// compute() neither allocates nor moves the caller's buffers (sphere obstacles: the paper's case).
TEST(DistanceSet, ComputeDoesNotAllocate) {
  const PaperArms arms;
  const DistanceSet set(arms.models(),
                        {Obstacle::sphere(Vec3(0.79, -0.27, -0.08), 0.0),
                         Obstacle::sphere(Vec3(0.5, 0.3, 0.1), 0.05).with_motion([](double t) {
                           Pose p = Pose::Identity();
                           p.translation() = Vec3(0.5, 0.3, 0.1 + 0.01 * t);
                           return p;
                         })});
  vpc::ArmData<double> dr(arms.right), dl(arms.left);
  vpc::test::Random rng;
  vpc::forward_kinematics(arms.right, rng.vector(7, -1, 1), dr);
  vpc::forward_kinematics(arms.left, rng.vector(7, -1, 1), dl);
  const std::vector<const vpc::ArmData<double>*> data = {&dr, &dl};
  VecX d(set.size());
  MatX J(set.size(), set.total_dof());
  const double* d_before = d.data();
  const double* J_before = J.data();
  EXPECT_EQ(vpc::test::count_allocations([&] { set.compute(data, 0.3, d, J); }), 0);
  EXPECT_EQ(d.data(), d_before);
  EXPECT_EQ(J.data(), J_before);
  EXPECT_TRUE(d.allFinite());
  EXPECT_TRUE(J.allFinite());
}

}  // namespace
