// models/ur5.urdf against the UR5's published DH table (docs/ur5.md): the chain, its limits, the
// tool0 pose by FK against the DH product written out here, and the camera frame at the tool tip.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <vpc/kinematics/arm_kinematics.hpp>

#include "support/matrix_compare.hpp"
#include "support/random.hpp"

namespace {

const std::string kUr5Models = VPC_MODELS_DIR;
constexpr double kUr5Pi = 3.14159265358979323846;

vpc::ArmModel<double> ur5_to(const std::string& tip) {
  vpc::UrdfOptions o;
  o.camera_axes = vpc::CameraAxes::Optical;  // also the flange, tool0, as the chain's tip
  return vpc::ArmModel<double>::from_urdf_file(kUr5Models + "/ur5.urdf", "base_link", tip, o);
}

vpc::Pose ur5_pose(const vpc::ArmModel<double>& model, const vpc::VecX& q) {
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, q, data);
  return data.base_T_tip;
}

// The published UR5 DH table (standard convention), base frame to flange (tool0):
// d = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823), a = (0, -0.425, -0.39225, 0, 0, 0),
// alpha = (pi/2, 0, 0, pi/2, -pi/2, 0), theta_i = q_i.
vpc::Pose ur5_dh(const vpc::VecX& q) {
  const double d[6] = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
  const double alpha[6] = {kUr5Pi / 2, 0.0, 0.0, kUr5Pi / 2, -kUr5Pi / 2, 0.0};
  vpc::Pose T = vpc::Pose::Identity();
  for (int i = 0; i < 6; ++i) {
    vpc::Pose A = vpc::Pose::Identity();
    A.linear() = (Eigen::AngleAxisd(q(i), vpc::Vec3::UnitZ()) *
                  Eigen::AngleAxisd(alpha[i], vpc::Vec3::UnitX()))
                     .toRotationMatrix();
    A.translation() = vpc::Vec3(a[i] * std::cos(q(i)), a[i] * std::sin(q(i)), d[i]);
    T = T * A;
  }
  return T;
}

TEST(Ur5Model, ChainJointsLimitsAndVelocities) {
  const auto model = ur5_to("camera_optical_frame");
  ASSERT_EQ(model.dof(), 6);
  const char* names[6] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  for (vpc::Index i = 0; i < 6; ++i) {
    EXPECT_EQ(model.joint_name(i), names[i]);
    EXPECT_DOUBLE_EQ(model.lower_limits()(i), -2 * kUr5Pi) << names[i];
    EXPECT_DOUBLE_EQ(model.upper_limits()(i), 2 * kUr5Pi) << names[i];
    EXPECT_DOUBLE_EQ(model.velocity_limits()(i), i < 3 ? 3.15 : 3.2) << names[i];
  }
}

TEST(Ur5Model, FlangeMatchesTheDhTableAtRandomConfigurations) {
  // base_link is the DH base frame turned by pi about z (the public description's convention).
  const auto model = ur5_to("tool0");
  vpc::Pose base_T_dh = vpc::Pose::Identity();
  base_T_dh.linear() = Eigen::AngleAxisd(kUr5Pi, vpc::Vec3::UnitZ()).toRotationMatrix();
  vpc::test::Random rng;
  const int trials = vpc::test::test_trials(200);
  for (int k = 0; k < trials; ++k) {
    const vpc::VecX q = k == 0 ? vpc::VecX::Zero(6) : rng.vector(6, -2 * kUr5Pi, 2 * kUr5Pi);
    const vpc::Pose fk = ur5_pose(model, q);
    const vpc::Pose dh = base_T_dh * ur5_dh(q);
    EXPECT_TRUE(vpc::test::matrix_near(fk.matrix(), dh.matrix(), 1e-12)) << "q = " << q.transpose();
  }
  // q = 0: the arm lies along base_link +x, the flange at (0.81725, 0.19145, -0.00549).
  EXPECT_TRUE(vpc::test::matrix_near(ur5_pose(model, vpc::VecX::Zero(6)).translation(),
                                     vpc::Vec3(0.81725, 0.19145, 0.089159 - 0.09465), 1e-12));
}

TEST(Ur5Model, CameraIsAtTheToolTipLookingAlongTheApproachAxis) {
  const auto flange = ur5_to("tool0");
  const auto camera = ur5_to("camera_optical_frame");
  vpc::test::Random rng(vpc::test::test_seed() + 1);
  for (int k = 0; k < vpc::test::test_trials(50); ++k) {
    const vpc::VecX q = rng.vector(6, -kUr5Pi, kUr5Pi);
    const vpc::Pose T0 = ur5_pose(flange, q);
    const vpc::Pose Tc = ur5_pose(camera, q);
    const vpc::Mat3 R0 = T0.linear();
    EXPECT_TRUE(
        vpc::test::matrix_near(Tc.translation(), T0.translation() + 0.12 * R0.col(2), 1e-12));
    EXPECT_TRUE(vpc::test::matrix_near(Tc.linear().col(2), R0.col(2), 1e-12));   // z_c = z_tool0
    EXPECT_TRUE(vpc::test::matrix_near(Tc.linear().col(0), -R0.col(0), 1e-12));  // x_c = -x_tool0
  }
  // q = 0: looking along base +y, image x along base +x, image y down.
  const vpc::Mat3 Rc = ur5_pose(camera, vpc::VecX::Zero(6)).linear();
  EXPECT_TRUE(vpc::test::matrix_near(Rc.col(2), vpc::Vec3::UnitY(), 1e-12));
  EXPECT_TRUE(vpc::test::matrix_near(Rc.col(0), vpc::Vec3::UnitX(), 1e-12));
  EXPECT_TRUE(vpc::test::matrix_near(Rc.col(1), -vpc::Vec3::UnitZ(), 1e-12));
}

}  // namespace
