// Link segments generated from the arm models (paper Fig. 1): the PR2's four links per arm, a
// planar arm, a prismatic joint, radius overrides, and the point Jacobian of a link point.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <vpc/geometry/link_geometry.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using vpc::test::pr2_arm;

using vpc::Index;
using vpc::Vec3;

const std::string kModels = VPC_MODELS_DIR;

// PR2: shoulder offset 0.1, upper arm 0.4, forearm 0.321, wrist to tool 0.18 (camera at the tool
// frame), moved by the pan, upper-arm roll, forearm roll and wrist roll frames.
TEST(LinkGeometry, Pr2HasFourLinksPerArm) {
  for (const std::string side : {"r", "l"}) {
    const vpc::ArmModel<double> model = pr2_arm(side);
    const vpc::LinkGeometry<double> links(model);
    ASSERT_EQ(links.size(), 4) << side;
    const Index start[] = {0, 1, 3, 5}, end[] = {1, 3, 5, 7}, body[] = {0, 2, 4, 6};
    const double length[] = {0.1, 0.4, 0.321, 0.18};
    const std::string names[] = {side + "_shoulder_pan", side + "_upper_arm_roll",
                                 side + "_forearm_roll", side + "_wrist_roll"};
    vpc::ArmData<double> data(model);
    vpc::test::Random rng;
    for (int trial = 0; trial < 20; ++trial) {
      const vpc::VecX q = trial == 0 ? vpc::VecX::Zero(7) : rng.vector(7, -1.5, 1.5);
      vpc::forward_kinematics(model, q, data);
      for (Index i = 0; i < 4; ++i) {
        const vpc::LinkSegment& l = links.link(i);
        EXPECT_EQ(l.start_joint, start[i]);
        EXPECT_EQ(l.end_joint, end[i]);
        EXPECT_EQ(l.body, body[i]);
        EXPECT_TRUE(l.rigid);
        EXPECT_EQ(l.radius, 0.0);
        EXPECT_EQ(l.name, names[i]);
        EXPECT_NEAR((links.end(data, i) - links.start(data, i)).norm(), length[i], 1e-12);
      }
      // Consecutive links share their ends; the last ends at the camera (tool) frame.
      for (Index i = 0; i + 1 < 4; ++i) {
        EXPECT_MATRIX_NEAR(links.end(data, i), links.start(data, i + 1), 0.0);
      }
      EXPECT_MATRIX_NEAR(links.end(data, 3), data.base_T_tip.translation(), 0.0);
    }
    // At q = 0 the arm is a straight line along +x at y = -+0.188.
    vpc::forward_kinematics(model, vpc::VecX::Zero(7), data);
    const double y = side == "r" ? -0.188 : 0.188;
    EXPECT_MATRIX_NEAR(links.start(data, 0), Vec3(0, y, 0), 1e-15);
    EXPECT_MATRIX_NEAR(links.end(data, 3), Vec3(1.001, y, 0), 1e-12);
  }
}

TEST(LinkGeometry, PlanarArm) {
  const auto model = vpc::ArmModel<double>::from_urdf_file(kModels + "/planar_2dof.urdf", "base",
                                                           "camera_optical_frame");
  const vpc::LinkGeometry<double> links(model, 0.05);
  ASSERT_EQ(links.size(), 2);
  EXPECT_EQ(links.link(0).body, 0);
  EXPECT_EQ(links.link(1).body, 1);
  EXPECT_EQ(links.link(1).end_joint, 2);  // the tip
  EXPECT_EQ(links.link(0).radius, 0.05);
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, vpc::Vec2(0.3, -0.7), data);
  EXPECT_MATRIX_NEAR(links.end(data, 0), Vec3(0.5 * std::cos(0.3), 0.5 * std::sin(0.3), 0), 1e-15);
  EXPECT_MATRIX_NEAR(links.end(data, 1),
                     links.end(data, 0) + 0.3 * Vec3(std::cos(-0.4), std::sin(-0.4), 0), 1e-15);
}

// A prismatic joint makes a link of variable length (not rigid), of zero length at q = 0.
TEST(LinkGeometry, PrismaticJointStretchesALink) {
  const auto model = vpc::ArmModel<double>::from_urdf_file(kModels + "/planar_prismatic.urdf",
                                                           "base", "camera_optical_frame");
  const vpc::LinkGeometry<double> links(model);
  ASSERT_EQ(links.size(), 2);
  EXPECT_FALSE(links.link(0).rigid);
  EXPECT_EQ(links.link(0).end_body, 1);
  EXPECT_EQ(links.link(0).body, 1);
  EXPECT_TRUE(links.link(1).rigid);
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, vpc::Vec2(0.2, 0.25), data);
  EXPECT_NEAR((links.end(data, 0) - links.start(data, 0)).norm(), 0.25, 1e-15);
  EXPECT_NEAR((links.end(data, 1) - links.start(data, 1)).norm(), 0.3, 1e-15);
  vpc::forward_kinematics(model, vpc::Vec2(0.2, 0.0), data);
  EXPECT_NEAR((links.end(data, 0) - links.start(data, 0)).norm(), 0.0, 1e-15);
}

TEST(LinkGeometry, RadiiAndNamesCanBeOverridden) {
  const vpc::ArmModel<double> model = pr2_arm("r");
  vpc::LinkGeometry<double> links(model, 0.02);
  links.set_radius(1, 0.06).set_radius("r_forearm_roll", 0.05).set_name(3, "r_gripper");
  EXPECT_EQ(links.link(0).radius, 0.02);
  EXPECT_EQ(links.link(1).radius, 0.06);
  EXPECT_EQ(links.link(2).radius, 0.05);
  EXPECT_EQ(links.find("r_gripper"), 3);
  EXPECT_EQ(links.find("nope"), -1);
  links.set_radius(0.0);
  EXPECT_EQ(links.link(2).radius, 0.0);
  EXPECT_THROW(links.set_radius(0, -0.1), vpc::InvalidArgument);
  EXPECT_THROW(links.set_radius(7, 0.1), vpc::InvalidArgument);
  EXPECT_THROW(links.set_radius("nope", 0.1), vpc::InvalidArgument);
  EXPECT_THROW(links.set_radius(std::nan("")), vpc::InvalidArgument);
  EXPECT_THROW(vpc::LinkGeometry<double>(model, -1.0), vpc::InvalidArgument);
  try {
    links.set_radius("nope", 0.1);
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'r_upper_arm_roll'"), std::string::npos) << e.what();
  }
}

// n^T J_x by add_link_point_gradient() equals n^T point_jacobian(body, x) on rigid links, and
// central differences of x(q) = (1 - s) P(q) + s Q(q) on every link, prismatic included.
TEST(LinkGeometry, PointGradientMatchesPointJacobianAndFiniteDifferences) {
  vpc::test::Random rng;
  for (const std::string file : {"pr2", "planar_prismatic"}) {
    const vpc::ArmModel<double> model =
        file == "pr2" ? pr2_arm("l")
                      : vpc::ArmModel<double>::from_urdf_file(kModels + "/planar_prismatic.urdf",
                                                              "base", "camera_optical_frame");
    const vpc::LinkGeometry<double> links(model);
    vpc::ArmData<double> data(model);
    for (int trial = 0; trial < vpc::test::test_trials(100); ++trial) {
      vpc::VecX q = rng.vector(model.dof(), -1.2, 1.2);
      if (file != "pr2") q(1) = rng.uniform(0.0, 0.4);
      vpc::forward_kinematics(model, q, data);
      for (Index i = 0; i < links.size(); ++i) {
        const vpc::LinkSegment& l = links.link(i);
        const double s = rng.uniform(0, 1);
        const Vec3 n = rng.vec3(-1, 1);
        const Vec3 x = (1 - s) * links.start(data, i) + s * links.end(data, i);
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(model.dof());
        vpc::add_link_point_gradient(model, data, l, s, x, n, -1.0, row);
        if (l.rigid) {
          vpc::Mat3X J;
          vpc::point_jacobian(model, data, l.body, x, J);
          EXPECT_MATRIX_NEAR(row, -n.transpose() * J, 1e-12) << file << " link " << i;
        }
        const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
            [&](const Eigen::VectorXd& qq) {
              vpc::ArmData<double> dd(model);
              vpc::forward_kinematics(model, qq, dd);
              return Eigen::VectorXd((1 - s) * links.start(dd, i) + s * links.end(dd, i));
            },
            q);
        EXPECT_MATRIX_NEAR(row, -n.transpose() * J_num, 1e-8) << file << " link " << i;
      }
    }
  }
}

}  // namespace
