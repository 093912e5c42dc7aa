// Validation at the public entry points outside control/: every bad input class of every entry
// point throws the documented exception type, and its message names the function, the faulty
// field (with its index and value) and the expected range. Run-time outcomes that are expected (a
// point behind the camera) stay statuses. The type-only checks of the per-header tests are not
// repeated: these tests check the messages and the checks that those tests do not reach.
#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace {

using vpc::ArmData;
using vpc::ArmModel;
using vpc::Index;
using vpc::MatX;
using vpc::Obstacle;
using vpc::Pose;
using vpc::Vec2;
using vpc::Vec3;
using vpc::Vec6;
using vpc::VecX;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Passes when `f` throws exactly `Exception` (not another vpc::Error) whose message contains
/// every needle; the failure message shows what was thrown instead.
template <typename Exception, typename F>
::testing::AssertionResult throws_with(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
  } catch (const Exception& e) {
    const std::string what = e.what();
    if (typeid(e) != typeid(Exception)) {
      return ::testing::AssertionFailure() << "thrown type " << typeid(e).name() << ": " << what;
    }
    for (const std::string& needle : needles) {
      if (what.find(needle) == std::string::npos) {
        return ::testing::AssertionFailure()
               << "message lacks \"" << needle << "\"; message: " << what;
      }
    }
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "wrong exception type " << typeid(e).name() << ": " << e.what();
  }
  return ::testing::AssertionFailure() << "no exception thrown";
}

#define EXPECT_INVALID(stmt, ...) \
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { stmt; }, {__VA_ARGS__}))
#define EXPECT_MODEL_ERROR(stmt, ...) \
  EXPECT_TRUE(throws_with<vpc::ModelError>([&] { stmt; }, {__VA_ARGS__}))
#define EXPECT_GEOMETRY_ERROR(stmt, ...) \
  EXPECT_TRUE(throws_with<vpc::GeometryError>([&] { stmt; }, {__VA_ARGS__}))

const ArmModel<double>& right_arm() {
  static const ArmModel<double> model = vpc::test::pr2_arm("r");
  return model;
}

const ArmModel<double>& planar_arm() {
  static const ArmModel<double> model = ArmModel<double>::from_urdf_file(
      vpc::test::models_dir() + "/planar_2dof.urdf", "base", "camera_optical_frame");
  return model;
}

// ---------------------------------------------------------------------------------------------
// The helpers themselves.

TEST(ErrorHelpers, NumbersKeepTheirSmallValues) {
  EXPECT_EQ(vpc::detail::to_text(-1e-9), "-1e-09");
  EXPECT_EQ(vpc::detail::to_text(-0.1), "-0.1");
  EXPECT_EQ(vpc::detail::to_text(kNan), "nan");
  EXPECT_EQ(vpc::detail::vector_text(Vec3(1, kInf, -2)), "(1, inf, -2)");
}

TEST(ErrorHelpers, CheckFiniteNamesTheFirstBadEntry) {
  VecX v = VecX::Zero(5);
  v(3) = kNan;
  v(4) = kInf;
  EXPECT_INVALID(VPC_CHECK_FINITE(v, "f", "v", "finite values"),
                 "[vpc] f: v[3] = nan; expected finite values");
  MatX m = MatX::Zero(2, 3);
  m(1, 2) = -kInf;
  EXPECT_INVALID(VPC_CHECK_FINITE(m, "g", "m", "finite"), "[vpc] g: m(1, 2) = -inf; expected");
  EXPECT_NO_THROW(VPC_CHECK_FINITE(VecX::Ones(3).eval(), "f", "v", "finite"));
}

// ---------------------------------------------------------------------------------------------
// camera/interaction_matrix.hpp

TEST(InteractionMatrix, BadDepthNamesTheValueAndTheRange) {
  EXPECT_INVALID(vpc::interaction_matrix(Vec2(0.1, 0.2), -0.1),
                 "[vpc] interaction_matrix: depth z = -0.1",
                 "expected a finite depth > 0 m (the point must be in front of the camera)");
}

TEST(InteractionMatrix, NonFiniteImagePointThrows) {
  EXPECT_INVALID(vpc::interaction_matrix(Vec2(kNan, 0.2), 1.0),
                 "[vpc] interaction_matrix: image point s = (nan, 0.2)",
                 "expected finite normalised coordinates");
}

TEST(StackedInteractionMatrix, SizeMismatchNamesBothSizes) {
  EXPECT_INVALID(vpc::stacked_interaction_matrix(VecX(VecX::Zero(3)), VecX(VecX::Ones(2))),
                 "[vpc] stacked_interaction_matrix: features S (2 per depth)",
                 "expected size 4, got 3");
}

TEST(StackedInteractionMatrix, BadDepthNamesItsIndex) {
  const VecX S = VecX::Zero(6);
  EXPECT_INVALID(vpc::stacked_interaction_matrix(S, VecX(Eigen::Vector3d(1.0, 1.0, -0.1))),
                 "depths[2] = -0.1", "expected a finite depth > 0 m");
  EXPECT_INVALID(vpc::stacked_interaction_matrix(S, VecX(Eigen::Vector3d(kInf, 1.0, 1.0))),
                 "depths[0] = inf", "expected a finite depth > 0 m");
}

TEST(StackedInteractionMatrix, NonFiniteFeatureNamesItsIndex) {
  VecX S = VecX::Zero(4);
  S(3) = kNan;
  EXPECT_INVALID(vpc::stacked_interaction_matrix(S, VecX(VecX::Ones(2))),
                 "features S[2, 3] = (0, nan)", "expected finite normalised coordinates");
}

TEST(FeatureVelocity, NonFiniteImagePointThrows) {
  EXPECT_INVALID(vpc::feature_velocity(Vec2(0.0, kInf), 1.0, Vec6(Vec6::Zero())),
                 "[vpc] feature_velocity: image point s = (0, inf)", "expected finite");
}

TEST(DepthVelocity, BadDepthThrows) {
  EXPECT_INVALID(vpc::depth_velocity(Vec2(0.0, 0.0), 0.0, Vec6(Vec6::Zero())),
                 "[vpc] depth_velocity: depth z = 0", "expected a finite depth > 0 m");
  EXPECT_INVALID(vpc::depth_velocity(Vec2(kNan, 0.0), 1.0, Vec6(Vec6::Zero())),
                 "[vpc] depth_velocity: image point s = (nan, 0)");
}

// ---------------------------------------------------------------------------------------------
// camera/pinhole_camera.hpp

TEST(Project, BadMinDepthThrows) {
  Vec2 s;
  EXPECT_INVALID(vpc::project<double>(Vec3(0, 0, 1), &s, nullptr, -0.1),
                 "[vpc] project: min_depth = -0.1", "expected a finite depth >= 0 m");
  EXPECT_INVALID(vpc::project<double>(Vec3(0, 0, 1), &s, nullptr, kNan), "min_depth = nan");
}

TEST(ProjectOrThrow, MessageNamesThePointAndTheDepthRange) {
  EXPECT_GEOMETRY_ERROR(vpc::project_or_throw(Vec3(0.1, 0.0, -1.0)),
                        "[vpc] project: camera point cam_p = (0.1, 0, -1)",
                        "expected finite coordinates with a depth z > 0 m");
  EXPECT_GEOMETRY_ERROR(vpc::project_or_throw<double>(Vec3(0.0, 0.0, 0.2), nullptr, 0.5),
                        "cam_p = (0, 0, 0.2)", "too close", "z > 0.5 m");
}

TEST(BackProject, NonFiniteImagePointNamesTheValue) {
  EXPECT_INVALID(vpc::back_project(Vec2(0.0, -kInf), 1.0),
                 "[vpc] back_project: image point s = (0, -inf)",
                 "expected finite normalised coordinates");
}

TEST(PixelIntrinsics, BadFocalLengthNamesTheFieldAndTheRange) {
  EXPECT_INVALID(vpc::PixelIntrinsics<double>::make(0.0, 500.0, 320.0, 240.0),
                 "[vpc] PixelIntrinsics: fx = 0", "expected a finite focal length > 0 pixels");
  EXPECT_INVALID(vpc::PixelIntrinsics<double>::make(500.0, kInf, 320.0, 240.0), "fy = inf");
}

TEST(PixelIntrinsics, NonFinitePrincipalPointNamesTheValue) {
  EXPECT_INVALID(vpc::PixelIntrinsics<double>::make(500.0, 500.0, 320.0, kNan),
                 "principal point (cx, cy) = (320, nan)", "expected finite pixel coordinates");
}

TEST(PixelIntrinsics, ToNormalizedRefusesZeroFocalLengths) {
  vpc::PixelIntrinsics<double> intrinsics;  // filled in by hand, without make()
  intrinsics.fx = 0.0;
  EXPECT_INVALID(intrinsics.to_normalized(Vec2(1.0, 1.0)),
                 "[vpc] PixelIntrinsics::to_normalized: focal lengths (fx, fy) = (0, 1)",
                 "expected both > 0 pixels");
}

// ---------------------------------------------------------------------------------------------
// kinematics/urdf_chain.hpp

std::string one_joint_robot(const std::string& joint_body) {
  return R"(<robot name="r"><link name="base"/><link name="tip"/>
    <joint name="j" type="revolute"><parent link="base"/><child link="tip"/>)" +
         joint_body + "</joint></robot>";
}

TEST(UrdfChain, ReversedLimitsSaySwap) {
  EXPECT_MODEL_ERROR(vpc::parse_urdf_chain_string(one_joint_robot(R"(<axis xyz="0 0 1"/>
        <limit lower="1" upper="-1" effort="1" velocity="1"/>)"),
                                                  "base", "tip"),
                     "joint 'j' has lower limit 1 above its upper limit -1",
                     "expected lower <= upper");
}

TEST(UrdfChain, ZeroAxisNamesTheAxis) {
  EXPECT_MODEL_ERROR(vpc::parse_urdf_chain_string(one_joint_robot(R"(<axis xyz="0 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/>)"),
                                                  "base", "tip"),
                     "joint 'j' has axis (0, 0, 0)", "expected a finite, non-zero direction");
}

// urdfdom itself refuses non-finite <origin> and <limit> values, and a revolute joint without
// <limit>: the message says where the reason is. (ArmModel checks the transforms of hand-built
// chains, below.)
TEST(UrdfChain, UnparsableJointSaysWhereTheReasonIs) {
  EXPECT_MODEL_ERROR(
      vpc::parse_urdf_chain_string(one_joint_robot(R"(<axis xyz="0 0 1"/>)"), "base", "tip"),
      "does not parse as a URDF robot", "urdfdom prints the reason on the console");
}

TEST(UrdfChain, AbsentLinkSaysWhatToCheck) {
  EXPECT_MODEL_ERROR(vpc::parse_urdf_chain_file(vpc::test::models_dir() + "/pr2_arms.urdf",
                                                "torso_lift_link", "r_camera"),
                     "tip link 'r_camera' not found",
                     "expected the name of a <link> of the model (check its spelling)");
}

// ---------------------------------------------------------------------------------------------
// kinematics/arm_kinematics.hpp: hand-built chains, indices, data of another model.

vpc::ChainDescription one_joint_chain() {
  vpc::ChainDescription c;
  c.base_link = "base";
  c.tip_link = "tip";
  c.source = "<hand-built>";
  vpc::ChainJoint j;
  j.name = "j";
  j.lower = -1.0;
  j.upper = 1.0;
  j.velocity_limit = 1.0;
  c.joints.push_back(j);
  return c;
}

TEST(ArmModel, HandBuiltChainWithANonUnitAxisThrows) {
  vpc::ChainDescription c = one_joint_chain();
  c.joints[0].axis = Vec3(0, 0, 2);
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "[vpc] ArmModel: chain 'base' -> 'tip'",
                     "joint 0 'j' has axis (0, 0, 2)", "expected a finite unit vector");
  c.joints[0].axis = Vec3(kNan, 0, 1);
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "axis (nan, 0, 1)");
}

TEST(ArmModel, HandBuiltChainWithReversedOrNanLimitsThrows) {
  vpc::ChainDescription c = one_joint_chain();
  c.joints[0].lower = 1.0;
  c.joints[0].upper = -1.0;
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "limits [lower, upper] = [1, -1]",
                     "expected lower <= upper");
  c.joints[0].lower = kNan;
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "limits [lower, upper] = [nan, -1]");
}

TEST(ArmModel, HandBuiltChainWithANonPositiveVelocityLimitThrows) {
  vpc::ChainDescription c = one_joint_chain();
  c.joints[0].velocity_limit = 0.0;
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "velocity_limit = 0", "expected a value > 0");
}

TEST(ArmModel, HandBuiltChainWithANonFiniteTransformThrows) {
  vpc::ChainDescription c = one_joint_chain();
  c.joints[0].parent_T_joint.translation().x() = kNan;
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "joint 0 'j' has a non-finite parent_T_joint");
  c = one_joint_chain();
  c.last_T_tip.translation().z() = kInf;
  EXPECT_MODEL_ERROR(ArmModel<double>{c}, "last_T_tip is not finite");
  EXPECT_NO_THROW(ArmModel<double>{one_joint_chain()});
}

TEST(ArmModel, JointIndexOutOfRangeNamesTheRange) {
  EXPECT_INVALID(right_arm().joint_name(7),
                 "[vpc] ArmModel::joint_name: joint index 7 out of range; expected 0 .. 6");
  EXPECT_INVALID(right_arm().is_continuous(-1), "[vpc] ArmModel::is_continuous: joint index -1");
}

TEST(PointJacobian, BodyOutOfRangeNamesTheRange) {
  ArmData<double> data(right_arm());
  vpc::Mat3X J;
  EXPECT_INVALID(vpc::point_jacobian(right_arm(), data, 7, Vec3(Vec3::Zero()), J),
                 "[vpc] point_jacobian: body = 7 out of range; expected -1 .. 6");
}

TEST(PointJacobian, DataOfAnotherModelThrows) {
  ArmData<double> data(planar_arm());
  vpc::Mat3X J;
  EXPECT_INVALID(vpc::point_jacobian(right_arm(), data, 2, Vec3(Vec3::Zero()), J),
                 "ArmData joints (built for another model?): expected size 7, got 2");
}

TEST(CameraJacobian, DataOfAnotherModelThrows) {
  ArmData<double> data(planar_arm());
  vpc::Mat6X J;
  EXPECT_INVALID(vpc::camera_jacobian(right_arm(), data, J),
                 "[vpc] camera_jacobian: ArmData joints (built for another model?): expected "
                 "size 7, got 2");
}

// ---------------------------------------------------------------------------------------------
// kinematics/pr2_convention.hpp

TEST(Pr2Convention, NonFiniteEntryNamesTheArmJointAndRange) {
  VecX q = VecX::Zero(14);
  q(9) = kNan;
  EXPECT_INVALID(vpc::paper_to_urdf(q),
                 "[vpc] paper_to_urdf: joint vector: entry 9 (arm 2, joint 3)",
                 "expected a finite angle in rad");
}

TEST(Pr2Convention, WrongSizeSaysWhatToGive) {
  EXPECT_INVALID(vpc::urdf_to_paper(VecX::Zero(8)), "got 8",
                 "(give 7 values for one arm, 14 for both)");
}

// ---------------------------------------------------------------------------------------------
// prediction/feature_predictor.hpp

struct PredictorInputs {
  VecX s0 = VecX::Zero(8);
  VecX z0 = VecX::Ones(4);
  VecX z_star = VecX::Ones(4);
  VecX q0 = VecX::Zero(7);
  VecX dq = VecX::Zero(7 * 3);
  double dt = 0.05;
};

vpc::PredictionStatus predict(vpc::FeaturePredictor<double>& p,
                              const PredictorInputs& in,
                              vpc::DepthPolicy depth = vpc::DepthPolicy::Real) {
  return p.predict(vpc::PredictionModel::LocalRK4, depth, in.s0, in.z0, in.z_star, in.q0, in.dq,
                   in.dt, true);
}

TEST(FeaturePredictor, ZeroPointsOrHorizonNamesTheField) {
  EXPECT_INVALID(vpc::FeaturePredictor<double>(right_arm(), 0, 3),
                 "[vpc] FeaturePredictor: points (number N of target points) = 0; expected >= 1");
  EXPECT_INVALID(vpc::FeaturePredictor<double>(right_arm(), 4, 0),
                 "horizon (prediction steps Np) = 0; expected >= 1");
}

TEST(FeaturePredictor, NonFiniteInputNamesTheEntry) {
  vpc::FeaturePredictor<double> p(right_arm(), 4, 3);
  PredictorInputs in;
  in.s0(5) = kNan;
  EXPECT_INVALID(predict(p, in), "[vpc] FeaturePredictor::predict: s0 (measured features)[5] = nan",
                 "expected finite normalised coordinates");
  in = PredictorInputs{};
  in.q0(2) = kInf;
  EXPECT_INVALID(predict(p, in), "q0 (joints)[2] = inf", "expected finite joint values");
  in = PredictorInputs{};
  in.dq(17) = -kInf;
  EXPECT_INVALID(predict(p, in), "dq (control sequence)[17] = -inf",
                 "expected finite joint velocities (rad/s)");
}

TEST(FeaturePredictor, BadDepthNamesTheEntryAndTheRange) {
  vpc::FeaturePredictor<double> p(right_arm(), 4, 3);
  PredictorInputs in;
  in.z0(2) = -0.1;
  EXPECT_INVALID(predict(p, in), "z0 (measured depths)[2] = -0.1",
                 "expected a finite depth > 0 m (the point must be in front of the camera)");
  in = PredictorInputs{};
  in.z_star(3) = 0.0;
  EXPECT_INVALID(predict(p, in, vpc::DepthPolicy::Desired), "z_star (desired depths)[3] = 0");
  // The depth that the policy does not use is not checked.
  EXPECT_NO_THROW(predict(p, in, vpc::DepthPolicy::Real));
}

TEST(FeaturePredictor, BadPeriodNamesTheRange) {
  vpc::FeaturePredictor<double> p(right_arm(), 4, 3);
  PredictorInputs in;
  in.dt = -1e-9;
  EXPECT_INVALID(predict(p, in), "dt = -1e-09; expected a finite sampling period T_s > 0 s");
}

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
