// Forward kinematics against hand math, and the camera and point Jacobians against finite
// differences of FK (paper eq. 3 and 5).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <vpc/kinematics/arm_kinematics.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using vpc::test::pr2_arm;

const std::string kArmModels = VPC_MODELS_DIR;
constexpr double kArmPi = 3.14159265358979323846;

vpc::ArmModel<double> planar() {
  return vpc::ArmModel<double>::from_urdf_file(kArmModels + "/planar_2dof.urdf", "base",
                                               "camera_optical_frame");
}

// Rotation vector of a rotation matrix close to identity (for finite differences of poses).
vpc::Vec3 vee_log(const vpc::Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Camera twist in the camera frame by central differences of FK.
vpc::Mat6X numerical_camera_jacobian(const vpc::ArmModel<double>& model,
                                     const vpc::VecX& q,
                                     double h) {
  vpc::ArmData<double> dp(model), dm(model);
  vpc::Mat6X J(6, model.dof());
  vpc::forward_kinematics(model, q, dp);
  const vpc::Mat3 R0 = dp.base_T_tip.linear();
  for (vpc::Index i = 0; i < model.dof(); ++i) {
    vpc::VecX qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    vpc::forward_kinematics(model, qp, dp);
    vpc::forward_kinematics(model, qm, dm);
    J.col(i).head<3>() =
        R0.transpose() * (dp.base_T_tip.translation() - dm.base_T_tip.translation()) / (2 * h);
    J.col(i).tail<3>() =
        vee_log(dm.base_T_tip.linear().transpose() * dp.base_T_tip.linear()) / (2 * h);
  }
  return J;
}

TEST(ArmKinematics, PlanarArmMatchesHandMath) {
  const auto model = planar();
  ASSERT_EQ(model.dof(), 2);
  vpc::ArmData<double> data(model);
  vpc::test::Random rng;
  for (int trial = 0; trial < 100; ++trial) {
    const vpc::VecX q = rng.vector(2, -3, 3);
    vpc::forward_kinematics(model, q, data);
    const double c1 = std::cos(q(0)), s1 = std::sin(q(0));
    const double c12 = std::cos(q(0) + q(1)), s12 = std::sin(q(0) + q(1));
    EXPECT_MATRIX_NEAR(data.base_T_tip.translation(),
                       vpc::Vec3(0.5 * c1 + 0.3 * c12, 0.5 * s1 + 0.3 * s12, 0), 1e-12);
    EXPECT_MATRIX_NEAR(data.origins.col(1), vpc::Vec3(0.5 * c1, 0.5 * s1, 0), 1e-12);
    // Optical axis z along the tip's x, image x to the right (-y_tip), image y down (-z_tip).
    const vpc::Mat3 R = data.base_T_tip.linear();
    EXPECT_MATRIX_NEAR(R.col(2), vpc::Vec3(c12, s12, 0), 1e-12);
    EXPECT_MATRIX_NEAR(R.col(0), vpc::Vec3(s12, -c12, 0), 1e-12);
    EXPECT_MATRIX_NEAR(R.col(1), vpc::Vec3(0, 0, -1), 1e-12);
    // Camera Jacobian by hand: v in base = (-0.5 s1 - 0.3 s12, 0.5 c1 + 0.3 c12, 0) for joint 1.
    vpc::Mat6X J;
    vpc::camera_jacobian(model, data, J);
    const vpc::Vec3 v1(-0.5 * s1 - 0.3 * s12, 0.5 * c1 + 0.3 * c12, 0);
    const vpc::Vec3 v2(-0.3 * s12, 0.3 * c12, 0);
    EXPECT_MATRIX_NEAR(J.col(0).head<3>(), R.transpose() * v1, 1e-12);
    EXPECT_MATRIX_NEAR(J.col(1).head<3>(), R.transpose() * v2, 1e-12);
    EXPECT_MATRIX_NEAR(J.col(0).tail<3>(), R.transpose() * vpc::Vec3::UnitZ(), 1e-12);
  }
}

// Independent PR2 arm FK from the figures of the PR2 description (pan z, lift y, roll x, ...).
vpc::Vec3 pr2_tool_by_hand(const vpc::VecX& q, double shoulder_y) {
  using Eigen::AngleAxisd;
  const vpc::Mat3 R1 = AngleAxisd(q(0), vpc::Vec3::UnitZ()).toRotationMatrix();
  const vpc::Mat3 R3 =
      R1 * AngleAxisd(q(1), vpc::Vec3::UnitY()) * AngleAxisd(q(2), vpc::Vec3::UnitX());
  const vpc::Mat3 R5 =
      R3 * AngleAxisd(q(3), vpc::Vec3::UnitY()) * AngleAxisd(q(4), vpc::Vec3::UnitX());
  const vpc::Mat3 R7 =
      R5 * AngleAxisd(q(5), vpc::Vec3::UnitY()) * AngleAxisd(q(6), vpc::Vec3::UnitX());
  const vpc::Vec3 ex = vpc::Vec3::UnitX();
  return vpc::Vec3(0, shoulder_y, 0) + R1 * (0.1 * ex) + R3 * (0.4 * ex) + R5 * (0.321 * ex) +
         R7 * (0.18 * ex);
}

TEST(ArmKinematics, Pr2AtThePapersConfigurations) {
  const auto right = pr2_arm("r");
  const auto left = pr2_arm("l");
  ASSERT_EQ(right.dof(), 7);
  ASSERT_EQ(left.dof(), 7);
  vpc::ArmData<double> dr(right), dl(left);
  // q_init: both arms straight forward; tool frames at (1.001, -/+0.188, 0) (docs/pr2_arms.md).
  vpc::forward_kinematics(right, vpc::VecX::Zero(7), dr);
  vpc::forward_kinematics(left, vpc::VecX::Zero(7), dl);
  EXPECT_MATRIX_NEAR(dr.base_T_tip.translation(), vpc::Vec3(1.001, -0.188, 0), 1e-9);
  EXPECT_MATRIX_NEAR(dl.base_T_tip.translation(), vpc::Vec3(1.001, 0.188, 0), 1e-9);
  // Section 5.2 q* of the right arm in the URDF convention.
  vpc::VecX q(7);
  q << -kArmPi / 16, kArmPi / 8, 0, -kArmPi / 4, 0, -kArmPi / 8, 0;
  vpc::forward_kinematics(right, q, dr);
  EXPECT_MATRIX_NEAR(dr.base_T_tip.translation(), pr2_tool_by_hand(q, -0.188), 1e-9);
  EXPECT_MATRIX_NEAR(dr.base_T_tip.translation(), vpc::Vec3(0.876, -0.362, 0.097), 1e-3);
  EXPECT_MATRIX_NEAR(dr.origins.col(5), vpc::Vec3(0.751, -0.337, -0.030), 1e-3);  // wrist
  // Random configurations against the hand model, both arms.
  vpc::test::Random rng;
  for (int trial = 0; trial < 200; ++trial) {
    const vpc::VecX qr = rng.vector(7, -2, 2);
    vpc::forward_kinematics(right, qr, dr);
    vpc::forward_kinematics(left, qr, dl);
    EXPECT_MATRIX_NEAR(dr.base_T_tip.translation(), pr2_tool_by_hand(qr, -0.188), 1e-9);
    EXPECT_MATRIX_NEAR(dl.base_T_tip.translation(), pr2_tool_by_hand(qr, 0.188), 1e-9);
  }
}

TEST(ArmKinematics, Pr2LimitsAndContinuousJoints) {
  const auto right = pr2_arm("r");
  const auto left = pr2_arm("l");
  EXPECT_NEAR(right.lower_limits()(0), -kArmPi / 4 - 1.5, 1e-9);
  EXPECT_NEAR(left.upper_limits()(0), kArmPi / 4 + 1.5, 1e-9);
  EXPECT_NEAR(right.lower_limits()(2), -3.9, 1e-12);
  EXPECT_NEAR(left.upper_limits()(2), 3.9, 1e-12);
  EXPECT_NEAR(right.upper_limits()(3), 0.0, 1e-12);
  for (vpc::Index i = 0; i < 7; ++i) {
    EXPECT_EQ(right.is_continuous(i), i == 4 || i == 6) << right.joint_name(i);
  }
  const double vel[7] = {2.088, 2.082, 3.27, 3.3, 3.6, 3.078, 3.6};
  for (vpc::Index i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(right.velocity_limits()(i), vel[i]);
  EXPECT_EQ(right.joint_name(0), "r_shoulder_pan_joint");
  EXPECT_EQ(left.joint_name(6), "l_wrist_roll_joint");
}

// Camera Jacobian (eq. 5) against finite differences of FK, singular poses included.
TEST(ArmKinematics, CameraJacobianMatchesFiniteDifferences) {
  vpc::test::Random rng;
  for (const std::string side : {"r", "l"}) {
    const auto model = pr2_arm(side);
    vpc::ArmData<double> data(model);
    vpc::Mat6X J;
    for (int trial = 0; trial < vpc::test::test_trials(100); ++trial) {
      vpc::VecX q = rng.vector(7, -2.5, 2.5);
      if (trial == 0) q.setZero();                     // straight arm: roll axes aligned
      if (trial == 1) q << 0.3, 0, 1, 0, -1, 0, 2;     // straight again, rolls turned
      if (trial == 2) q << 0, 0.5, 0, -1e-9, 0, 0, 0;  // elbow at its limit, nearly straight
      vpc::forward_kinematics(model, q, data);
      vpc::camera_jacobian(model, data, J);
      EXPECT_MATRIX_NEAR(J, numerical_camera_jacobian(model, q, 1e-6), 1e-8)
          << side << " q = " << q.transpose();
    }
  }
  const auto model = planar();
  vpc::ArmData<double> data(model);
  vpc::Mat6X J;
  vpc::forward_kinematics(model, vpc::VecX::Zero(2), data);
  vpc::camera_jacobian(model, data, J);
  EXPECT_MATRIX_NEAR(J, numerical_camera_jacobian(model, vpc::VecX::Zero(2), 1e-6), 1e-8);
}

// Point Jacobian of a point attached to each body, against finite differences.
TEST(ArmKinematics, PointJacobianMatchesFiniteDifferences) {
  vpc::test::Random rng;
  const auto model = pr2_arm("r");
  vpc::ArmData<double> data(model);
  vpc::Mat3X J;
  for (int trial = 0; trial < vpc::test::test_trials(50); ++trial) {
    const vpc::VecX q = trial == 0 ? vpc::VecX::Zero(7) : rng.vector(7, -2.5, 2.5);
    for (vpc::Index body = -1; body < model.dof(); ++body) {
      const vpc::Vec3 local = rng.vec3(-0.3, 0.3);
      auto point = [&](const Eigen::VectorXd& qq) {
        vpc::ArmData<double> d(model);
        vpc::forward_kinematics(model, qq, d);
        const vpc::Pose T =
            body < 0 ? vpc::Pose::Identity() : d.base_T_joint[static_cast<std::size_t>(body)];
        return Eigen::VectorXd(T * local);
      };
      const vpc::Vec3 p = point(q);
      vpc::forward_kinematics(model, q, data);
      vpc::point_jacobian(model, data, body, p, J);
      EXPECT_MATRIX_NEAR(J, vpc::test::numerical_jacobian(point, q), 1e-8) << "body " << body;
    }
  }
  EXPECT_THROW(vpc::point_jacobian(model, data, 7, vpc::Vec3::Zero().eval(), J),
               vpc::InvalidArgument);
  EXPECT_THROW(vpc::point_jacobian(model, data, -2, vpc::Vec3::Zero().eval(), J),
               vpc::InvalidArgument);
}

TEST(ArmKinematics, PrismaticJoint) {
  vpc::UrdfOptions xforward;  // `tip` looks along its x axis
  xforward.camera_axes = vpc::CameraAxes::XForward;
  const auto model = vpc::ArmModel<double>::from_urdf_file(kArmModels + "/planar_prismatic.urdf",
                                                           "base", "tip", xforward);
  ASSERT_EQ(model.dof(), 2);
  EXPECT_EQ(model.joint_type(1), vpc::JointType::Prismatic);
  vpc::ArmData<double> data(model);
  vpc::VecX q(2);
  q << 0.7, 0.25;
  vpc::forward_kinematics(model, q, data);
  const double r = 0.25 + 0.3;
  EXPECT_MATRIX_NEAR(data.base_T_tip.translation(),
                     vpc::Vec3(r * std::cos(0.7), r * std::sin(0.7), 0), 1e-12);
  vpc::Mat6X J;
  vpc::camera_jacobian(model, data, J);
  EXPECT_MATRIX_NEAR(J, numerical_camera_jacobian(model, q, 1e-6), 1e-8);
}

TEST(ArmKinematics, LinksMustHangFromABodyOfTheChain) {
  vpc::ChainDescription chain =
      vpc::parse_urdf_chain_file(kArmModels + "/planar_2dof.urdf", "base", "camera_optical_frame");
  ASSERT_FALSE(chain.links.empty());
  EXPECT_NO_THROW(vpc::ArmModel<double>{chain});
  chain.links.back().body = 2;  // two joints: bodies -1 .. 1
  try {
    vpc::ArmModel<double>{chain};
    ADD_FAILURE() << "no error";
  } catch (const vpc::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'camera_optical_frame' has body 2; expected a body "
                                         "in -1 .. 1"),
              std::string::npos)
        << e.what();
  }
}

TEST(ArmKinematics, FloatAgreesWithDouble) {
  const auto chain = vpc::parse_urdf_chain_file(kArmModels + "/pr2_arms.urdf", "torso_lift_link",
                                                "r_camera_optical_frame");
  const vpc::ArmModel<double> md(chain);
  const vpc::ArmModel<float> mf(chain);
  vpc::ArmData<double> dd(md);
  vpc::ArmData<float> df(mf);
  vpc::test::Random rng;
  for (int trial = 0; trial < 100; ++trial) {
    const vpc::VecX q = rng.vector(7, -2, 2);
    vpc::forward_kinematics(md, q, dd);
    vpc::forward_kinematics(mf, vpc::VectorX<float>(q.cast<float>()), df);
    EXPECT_MATRIX_NEAR(df.base_T_tip.matrix().cast<double>(), dd.base_T_tip.matrix(), 1e-5);
  }
}

TEST(ArmKinematics, SizeErrors) {
  const auto model = planar();
  vpc::ArmData<double> data(model);
  try {
    vpc::forward_kinematics(model, vpc::VecX::Zero(3), data);
    FAIL() << "no exception";
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("expected size 2, got 3"), std::string::npos) << e.what();
  }
  const auto other = pr2_arm("r");
  EXPECT_THROW(vpc::forward_kinematics(other, vpc::VecX::Zero(7), data), vpc::InvalidArgument);
}

}  // namespace
