// Validation at the public entry points outside control/: every bad input class of every entry
// point throws the documented exception type, and its message names the function, the faulty
// field (with its index and value) and the expected range. The type-only checks of the
// per-header tests are not repeated: these tests check the messages and the checks that those
// tests do not reach. This file: the error helpers, camera/, kinematics/ and prediction/; the
// geometry, the collision rows, the simulator and the closed loop, with the run-time outcomes
// that stay statuses: test_input_validation_scene.cpp.
#include <string>

#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

#include "support/input_validation.hpp"
#include "support/pr2_setup.hpp"

namespace {

using vpc::ArmData;
using vpc::ArmModel;
using vpc::MatX;
using vpc::Vec2;
using vpc::Vec3;
using vpc::Vec6;
using vpc::VecX;
using vpc::test::kInf;
using vpc::test::kNan;
using vpc::test::planar_arm;
using vpc::test::right_arm;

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
// parsers/urdf.hpp, kinematics/camera_axes.hpp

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

}  // namespace
