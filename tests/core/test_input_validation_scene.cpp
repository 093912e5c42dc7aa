// Validation at the public entry points outside control/ (see test_input_validation.cpp), part
// two: geometry/ (obstacles, FCL distances, link geometry), the collision rows, simulation/ and
// the closed loop. Run-time outcomes that are expected (a point behind the camera, a non-finite
// link end) stay statuses or non-finite results, without an exception.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/input_validation.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::ArmData;
using vpc::ArmModel;
using vpc::MatX;
using vpc::Obstacle;
using vpc::Pose;
using vpc::Vec3;
using vpc::VecX;
using vpc::test::kInf;
using vpc::test::kNan;
using vpc::test::planar_arm;
using vpc::test::right_arm;

// ---------------------------------------------------------------------------------------------
// geometry/obstacle.hpp and geometry/fcl_distance.hpp

TEST(Obstacle, FactoryMessagesKeepSmallValues) {
  EXPECT_INVALID(Obstacle::sphere(Vec3::Zero(), -1e-9),
                 "[vpc] Obstacle::sphere: radius = -1e-09; expected a finite value >= 0 m");
  EXPECT_INVALID(Obstacle::sphere(Vec3(0, kNan, 0), 0.1), "center = (0, nan, 0)",
                 "expected finite coordinates in metres");
}

TEST(Obstacle, HandFilledObstacleIsValidated) {
  Obstacle box;  // fields set by hand, not by the factory
  box.name = "crate";
  box.shape = vpc::ObstacleShape::Box;
  box.half_extents = Vec3(0.1, -0.2, 0.1);
  EXPECT_INVALID(vpc::FclObstacle{box}, "[vpc] FclObstacle: obstacle 'crate' (box): half_extents.y",
                 "= -0.2; expected a finite value > 0 m");
  Obstacle capsule;
  capsule.shape = vpc::ObstacleShape::Capsule;
  capsule.radius = 0.1;
  capsule.length = 0.2;
  capsule.base_T_obstacle.matrix()(0, 0) = 2.0;
  EXPECT_INVALID(vpc::FclObstacle{capsule}, "base_T_obstacle rotation is not a rotation",
                 "expected an orthonormal R with det R = +1");
}

TEST(Obstacle, NonFiniteMotionNamesTheObstacleAndTheTime) {
  const Obstacle moving = Obstacle::sphere(Vec3::Zero(), 0.1, "ball").with_motion([](double t) {
    Pose p = Pose::Identity();
    p.translation().x() = t > 1.0 ? kNan : 0.0;
    return p;
  });
  EXPECT_NO_THROW(moving.pose_at(0.5));
  EXPECT_INVALID(moving.pose_at(1.5), "[vpc] Obstacle::pose_at: obstacle 'ball': motion(t = 1.5)",
                 "expected a finite rigid transform");
  EXPECT_INVALID(moving.pose_at(kNan), "t = nan; expected a finite time in s");
  EXPECT_INVALID(vpc::capsule_sphere_distance(Vec3::Zero(), Vec3::UnitX(), 0.0, moving, 2.0),
                 "motion(t = 2)");
}

TEST(CapsuleSphereDistance, BadRadiusNamesTheField) {
  EXPECT_INVALID(
      vpc::capsule_sphere_distance(Vec3::Zero(), Vec3::UnitX(), -0.01, Vec3::UnitZ(), 0.1),
      "[vpc] capsule_sphere_distance: link_radius = -0.01", "expected a finite radius >= 0 m");
  EXPECT_INVALID(
      vpc::capsule_sphere_distance(Vec3::Zero(), Vec3::UnitX(), 0.0, Vec3::UnitZ(), kNan),
      "sphere_radius = nan");
}

TEST(FclObstacle, BadLinkRadiusNamesTheField) {
  const vpc::FclObstacle box(Obstacle::box(Pose::Identity(), Vec3(0.1, 0.1, 0.1)));
  EXPECT_INVALID(box.distance(Vec3(1, 0, 0), Vec3(2, 0, 0), -0.05),
                 "[vpc] FclObstacle::distance: link_radius = -0.05", "expected a finite radius");
}

TEST(FclObstacle, BadOptionsNameTheFieldAndTheRange) {
  const Obstacle box = Obstacle::box(Pose::Identity(), Vec3(0.1, 0.1, 0.1));
  vpc::FclDistanceOptions o;
  o.distance_tolerance = -1e-12;
  EXPECT_INVALID(vpc::FclObstacle(box, o), "options.distance_tolerance = -1e-12",
                 "expected a finite value > 0 m");
  o = vpc::FclDistanceOptions{};
  o.point_link_length = kNan;
  EXPECT_INVALID(vpc::FclObstacle(box, o), "options.point_link_length = nan",
                 "expected a finite value >= 0 m");
}

TEST(FclCapsuleCapsuleDistance, BadEndOrRadiusNamesIt) {
  EXPECT_INVALID(vpc::fcl_capsule_capsule_distance(Vec3::Zero(), Vec3::UnitX(), 0.1, Vec3::UnitY(),
                                                   Vec3(0, 1, kNan), 0.1),
                 "[vpc] fcl_capsule_capsule_distance: b1[2] = nan",
                 "expected finite coordinates in metres");
  EXPECT_INVALID(vpc::fcl_capsule_capsule_distance(Vec3::Zero(), Vec3::UnitX(), -1.0, Vec3::UnitY(),
                                                   Vec3(1, 1, 0), 0.1),
                 "ra = -1", "expected a finite radius >= 0 m");
}

// ---------------------------------------------------------------------------------------------
// geometry/link_geometry.hpp

TEST(LinkGeometry, BadMinLengthOrRadiusNamesTheValue) {
  EXPECT_INVALID(vpc::LinkGeometry<double>(right_arm(), 0.0, -1e-9),
                 "[vpc] LinkGeometry: min_length = -1e-09", "expected a finite length >= 0 m");
  EXPECT_INVALID(vpc::LinkGeometry<double>(right_arm(), kInf), "radius = inf",
                 "expected a finite radius >= 0 m");
}

TEST(LinkGeometry, EndsOfAMissingLinkOrOfAnotherArmThrow) {
  const vpc::LinkGeometry<double> links(right_arm());
  const ArmData<double> data(right_arm());
  EXPECT_INVALID(links.start(data, 4),
                 "[vpc] LinkGeometry::start: link index 4 out of range; expected 0 .. 3");
  EXPECT_INVALID(links.end(data, -1), "[vpc] LinkGeometry::end: link index -1 out of range");
  const ArmData<double> planar(planar_arm());
  EXPECT_INVALID(links.end(planar, 0), "ArmData joints (built for another arm?): expected size 7");
}

TEST(AddLinkPointGradient, WrongRowOrLinkOfAnotherArmThrows) {
  const vpc::LinkGeometry<double> links(right_arm());
  const ArmData<double> data(right_arm());
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(6);
  EXPECT_INVALID(vpc::add_link_point_gradient(right_arm(), data, links.link(1), 0.5,
                                              Vec3(Vec3::Zero()), Vec3(Vec3::UnitX()), 1.0, row),
                 "[vpc] add_link_point_gradient: columns of the gradient row (one per joint): "
                 "expected size 7, got 6");
  const vpc::LinkGeometry<double> planar_links(planar_arm());
  const ArmData<double> planar(planar_arm());
  Eigen::RowVector2d row2 = Eigen::RowVector2d::Zero();
  EXPECT_INVALID(vpc::add_link_point_gradient(planar_arm(), planar, links.link(3), 0.5,
                                              Vec3(Vec3::Zero()), Vec3(Vec3::UnitX()), 1.0, row2),
                 "spans joints", "(a link of another arm?)");
}

// ---------------------------------------------------------------------------------------------
// constraints/collision.hpp

struct TwoArms {
  ArmModel<double> right = vpc::test::pr2_arm("r");
  ArmModel<double> left = vpc::test::pr2_arm("l");
  std::vector<const ArmModel<double>*> models() const { return {&right, &left}; }
};

TEST(DistanceSet, BadLinkRadiusNamesTheOption) {
  const TwoArms arms;
  vpc::DistanceSetOptions o;
  o.link_radius = -0.05;
  EXPECT_INVALID(vpc::DistanceSet(arms.models(), {}, o),
                 "[vpc] DistanceSet: options.link_radius = -0.05",
                 "expected a finite radius >= 0 m");
}

TEST(DistanceSet, NonFiniteTimeThrows) {
  const TwoArms arms;
  const vpc::DistanceSet set(arms.models(), {Obstacle::sphere(Vec3::Zero(), 0.1)});
  const ArmData<double> dr(arms.right), dl(arms.left);
  VecX d(set.size());
  MatX J(set.size(), set.total_dof());
  EXPECT_INVALID(set.compute({&dr, &dl}, kNan, d, J),
                 "[vpc] DistanceSet::compute: t = nan; expected a finite time in s");
}

TEST(DistanceSet, IndicesOutOfRangeNameTheRange) {
  const TwoArms arms;
  const vpc::DistanceSet set(arms.models(), {});
  ASSERT_EQ(set.size(), 16);
  EXPECT_INVALID(set.pair(16), "[vpc] DistanceSet::pair: pair index 16 out of range",
                 "expected 0 .. 15");
  EXPECT_INVALID(set.label(-1), "[vpc] DistanceSet::label: pair index -1");
  EXPECT_INVALID(set.links(2),
                 "[vpc] DistanceSet::links: arm index 2 out of range; expected 0 .. 1");
  EXPECT_INVALID(set.dof_offset(5), "[vpc] DistanceSet::dof_offset: arm index 5");
}

// ---------------------------------------------------------------------------------------------
// simulation/simulator.hpp, square_target.hpp, closed_loop.hpp

std::vector<Vec3> points_in_front() {
  return {Vec3(1.5, 0.0, 0.0), Vec3(1.5, 0.1, 0.0), Vec3(1.5, 0.1, 0.1)};
}

TEST(Simulator, NonFiniteTargetPointNamesTheArmAndThePoint) {
  std::vector<Vec3> points = points_in_front();
  points[1].y() = kNan;
  EXPECT_INVALID(vpc::Simulator({right_arm()}, {vpc::SimulatedTarget{points, {}}}),
                 "[vpc] Simulator: targets[0].points[1] = (1.5, nan, 0)",
                 "expected finite coordinates in metres");
}

TEST(Simulator, BadNoiseNamesTheOption) {
  vpc::SimulatorOptions o;
  o.feature_noise_std = -1e-3;
  EXPECT_INVALID(vpc::Simulator({right_arm()}, {vpc::SimulatedTarget{points_in_front(), {}}}, o),
                 "options.feature_noise_std = -0.001", "expected a finite standard deviation >= 0");
}

TEST(Simulator, NonFiniteJointVectorNamesTheArmAndTheEntry) {
  vpc::Simulator sim({right_arm()}, {vpc::SimulatedTarget{points_in_front(), {}}});
  VecX q = VecX::Zero(7);
  q(4) = kNan;
  EXPECT_INVALID(sim.reset({q}), "[vpc] Simulator::reset: arms[0]: q0[4] = nan",
                 "expected finite joint values");
  EXPECT_INVALID(sim.step({q}, 0.05), "[vpc] Simulator::step: arms[0]: dq[4] = nan");
  EXPECT_INVALID(sim.reset({VecX::Zero(7)}, kInf), "t0 = inf; expected a finite time in s");
}

TEST(Simulator, BadPeriodNamesTheRange) {
  vpc::Simulator sim({right_arm()}, {vpc::SimulatedTarget{points_in_front(), {}}});
  EXPECT_INVALID(sim.step({VecX::Zero(7)}, -0.05),
                 "[vpc] Simulator::step: dt = -0.05; expected a finite duration > 0 s");
}

TEST(SquareTarget, BadSizesNameTheValue) {
  EXPECT_INVALID(vpc::square_target(Pose::Identity(), -1.0, 0.1), "[vpc] square_target: depth = -1",
                 "expected a finite distance > 0 m");
  EXPECT_INVALID(vpc::square_target(Pose::Identity(), 1.0, 1e-12 - 1e-11),
                 "side = -9e-12; expected a finite length > 0 m");
}

TEST(SquareTarget, NonFiniteCameraPoseThrows) {
  Pose pose = Pose::Identity();
  pose.translation().y() = kNan;
  EXPECT_INVALID(vpc::square_target(pose, 1.0, 0.1), "[vpc] square_target: base_T_camera(1, 3)",
                 "= nan; expected a finite camera pose");
}

struct Loop {
  std::vector<vpc::ArmTask> tasks;
  Loop() {
    const vpc::VecX q_star = vpc::test::pr2_urdf(vpc::pr2_paper_q_star_5_1(), 0);
    const vpc::SquareTarget t = vpc::test::target_at(right_arm(), q_star);
    tasks.push_back({right_arm(), t.s_star, t.z_star});
  }
};

TEST(RunClosedLoop, BadOptionsNameTheField) {
  const Loop loop;
  vpc::VpcController controller(loop.tasks, {}, vpc::VpcOptions{});
  vpc::Simulator sim({right_arm()}, {vpc::SimulatedTarget{points_in_front(), {}}});
  vpc::ClosedLoopOptions o;
  o.duration = kNan;
  EXPECT_INVALID(vpc::run_closed_loop(controller, sim, o),
                 "[vpc] run_closed_loop: options.duration = nan",
                 "expected a finite simulated time >= 0 s");
  o = vpc::ClosedLoopOptions{};
  o.convergence_tolerance = -1e-4;
  EXPECT_INVALID(vpc::run_closed_loop(controller, sim, o),
                 "options.convergence_tolerance = -0.0001", "expected a finite feature error >= 0");
  o = vpc::ClosedLoopOptions{};
  o.duration = 1e300;
  EXPECT_INVALID(vpc::run_closed_loop(controller, sim, o), "options.duration = 1e+300 s is",
                 "expected at most 1e15 periods");
}

TEST(RunClosedLoop, SimulatorOfOtherArmsThrows) {
  const Loop loop;
  vpc::VpcController controller(loop.tasks, {}, vpc::VpcOptions{});
  vpc::Simulator two(
      {right_arm(), vpc::test::pr2_arm("l")},
      {vpc::SimulatedTarget{points_in_front(), {}}, vpc::SimulatedTarget{points_in_front(), {}}});
  EXPECT_INVALID(vpc::run_closed_loop(controller, two, vpc::ClosedLoopOptions{}),
                 "[vpc] run_closed_loop: the simulator has 2 arms and the controller 1",
                 "expected the same arms in the same order");
  vpc::Simulator planar({planar_arm()}, {vpc::SimulatedTarget{points_in_front(), {}}});
  double d_arms = 0.0, d_obstacle = 0.0;
  EXPECT_INVALID(
      vpc::true_distances(controller.problem().distance_set(), planar, &d_arms, &d_obstacle),
      "[vpc] DistanceSet::compute: joints of the arm data: expected size 7, got 2");
  EXPECT_INVALID(
      vpc::true_distances(controller.problem().distance_set(), two, &d_arms, &d_obstacle),
      "[vpc] true_distances: the distance set has 1 arms and the simulator 2");
}

TEST(TrueDistances, NullOutputsThrow) {
  const Loop loop;
  vpc::VpcController controller(loop.tasks, {}, vpc::VpcOptions{});
  vpc::Simulator sim({right_arm()}, {vpc::SimulatedTarget{points_in_front(), {}}});
  double d = 0.0;
  EXPECT_INVALID(vpc::true_distances(controller.problem().distance_set(), sim, &d, nullptr),
                 "[vpc] true_distances: d_arms and d_obstacle must not be null");
}

// ---------------------------------------------------------------------------------------------
// Expected run-time outcomes stay statuses or non-finite results, without an exception (points
// behind the camera: see test_pinhole_camera, test_feature_predictor and test_simulator).

TEST(RunTimeOutcomes, NonFiniteLinkEndsGiveANanDistance) {
  const vpc::FclObstacle box(Obstacle::box(Pose::Identity(), Vec3(0.1, 0.1, 0.1)));
  vpc::LinkObstacleDistance r;
  EXPECT_NO_THROW(r = box.distance(Vec3(1, 0, 0), Vec3(kNan, 0, 0), 0.0));
  EXPECT_TRUE(std::isnan(r.distance));
  EXPECT_FALSE(r.normal_defined);
  EXPECT_NO_THROW(
      r = vpc::capsule_sphere_distance(Vec3(kNan, 0, 0), Vec3::UnitX(), 0.0, Vec3::UnitZ(), 0.1));
  EXPECT_TRUE(std::isnan(r.distance));
}

}  // namespace
