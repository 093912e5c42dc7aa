// The interaction matrix (paper eq. 7) against the motion of a projected point under a known twist.
#include <cmath>

#include <gtest/gtest.h>

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/random.hpp"

namespace {

// Point of the scene seen from the camera after it moved for time h with body twist T = (v, w).
vpc::Vec3 point_after_motion(const vpc::Vec3& c0_p, const vpc::Vec6& T, double h) {
  const vpc::Vec3 w = T.tail<3>();
  const double angle = w.norm() * h;
  const vpc::Mat3 R = angle != 0 ? Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix()
                                 : vpc::Mat3::Identity();
  const vpc::Vec3 t = h * T.head<3>();
  return R.transpose() * (c0_p - t);
}

vpc::Vec3 random_point(vpc::test::Random& rng, int trial) {
  // Points near the image border (|X|, |Y| up to 4) and small depths are included on purpose.
  const double z = trial % 4 == 0 ? rng.uniform(0.02, 0.1) : rng.uniform(0.1, 4.0);
  const double border = trial % 3 == 0 ? 3.9 : 1.0;
  return vpc::Vec3(rng.uniform(-border, border) * z, rng.uniform(-border, border) * z, z);
}

TEST(InteractionMatrix, MatchesDerivativeOfProjectionUnderTwist) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(1000); ++trial) {
    const vpc::Vec3 p = random_point(rng, trial);
    const vpc::Vec6 T = rng.vector(6, -1.0, 1.0);
    const vpc::Vec2 s = vpc::project_or_throw(p);
    const vpc::Mat26 L = vpc::interaction_matrix(s, p.z());
    const double h = 1e-6 * p.z();
    const vpc::Vec2 sd_num = (vpc::project_or_throw(point_after_motion(p, T, h)) -
                              vpc::project_or_throw(point_after_motion(p, T, -h))) /
                             (2 * h);
    EXPECT_MATRIX_NEAR_REL(L * T, sd_num, 1e-6) << "p = " << p.transpose();
    // feature_velocity() is the same product.
    EXPECT_MATRIX_NEAR_REL(vpc::feature_velocity(s, p.z(), T), L * T, 1e-12);
    // Depth velocity against the motion of the point's z.
    const double zd_num =
        (point_after_motion(p, T, h).z() - point_after_motion(p, T, -h).z()) / (2 * h);
    EXPECT_NEAR(vpc::depth_velocity(s, p.z(), T), zd_num, 1e-6 * (1 + std::abs(zd_num)));
  }
}

TEST(InteractionMatrix, FeatureAndDepthVelocityDerivatives) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(300); ++trial) {
    const vpc::Vec3 p = random_point(rng, trial);
    const vpc::Vec6 T = rng.vector(6, -1.0, 1.0);
    const vpc::Vec2 s = vpc::project_or_throw(p);
    vpc::Matrix2<double> J_sd_s;
    vpc::Vec2 J_sd_z;
    Eigen::Matrix<double, 1, 2> J_zd_s;
    double J_zd_z = 0;
    vpc::feature_velocity(s, p.z(), T, &J_sd_s, &J_sd_z);
    vpc::depth_velocity(s, p.z(), T, &J_zd_s, &J_zd_z);
    const Eigen::VectorXd x = (Eigen::VectorXd(3) << s, p.z()).finished();
    const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
        [&T](const Eigen::VectorXd& v) {
          const vpc::Vec2 sv(v(0), v(1));
          Eigen::VectorXd out(3);
          out << vpc::feature_velocity(sv, v(2), T), vpc::depth_velocity(sv, v(2), T);
          return out;
        },
        x, 1e-7 * p.z());
    EXPECT_MATRIX_NEAR_REL(J_sd_s, (J_num.block<2, 2>(0, 0)), 1e-6);
    EXPECT_MATRIX_NEAR_REL(J_sd_z, (J_num.block<2, 1>(0, 2)), 1e-6);
    EXPECT_MATRIX_NEAR_REL(J_zd_s, (J_num.block<1, 2>(2, 0)), 1e-6);
    EXPECT_NEAR(J_zd_z, J_num(2, 2), 1e-6 * (1 + std::abs(J_num(2, 2))));
  }
}

TEST(InteractionMatrix, StackedMatrixHoldsEachPointsRows) {
  vpc::test::Random rng;
  const Eigen::Index n = 4;
  vpc::VecX S = rng.vector(2 * n, -1, 1);
  vpc::VecX z = rng.vector(n, 0.5, 2.0);
  const vpc::MatX L = vpc::stacked_interaction_matrix(S, z);
  ASSERT_EQ(L.rows(), 2 * n);
  ASSERT_EQ(L.cols(), 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_MATRIX_NEAR(L.middleRows(2 * i, 2),
                       vpc::interaction_matrix(vpc::Vec2(S(2 * i), S(2 * i + 1)), z(i)), 0.0);
  }
  EXPECT_THROW(vpc::stacked_interaction_matrix(vpc::VecX(vpc::VecX::Zero(7)), z),
               vpc::InvalidArgument);
  z(2) = -1.0;
  EXPECT_THROW(vpc::stacked_interaction_matrix(S, z), vpc::InvalidArgument);
}

TEST(InteractionMatrix, RejectsDepthAtOrBehindCamera) {
  EXPECT_THROW(vpc::interaction_matrix(vpc::Vec2(0, 0), 0.0), vpc::InvalidArgument);
  EXPECT_THROW(vpc::interaction_matrix(vpc::Vec2(0, 0), -0.5), vpc::InvalidArgument);
  EXPECT_THROW(vpc::interaction_matrix(vpc::Vec2(0, 0), std::nan("")), vpc::InvalidArgument);
  EXPECT_THROW(vpc::feature_velocity(vpc::Vec2(0, 0), 0.0, vpc::Vec6::Ones().eval()),
               vpc::InvalidArgument);
}

TEST(InteractionMatrix, FloatAgreesWithDouble) {
  vpc::test::Random rng;
  for (int trial = 0; trial < 1000; ++trial) {
    const vpc::Vec3 p = random_point(rng, trial);
    const vpc::Vec2 s = vpc::project_or_throw(p);
    const vpc::Mat26 L = vpc::interaction_matrix(s, p.z());
    const vpc::Matrix26<float> Lf =
        vpc::interaction_matrix<float>(s.cast<float>(), static_cast<float>(p.z()));
    EXPECT_MATRIX_NEAR_REL(Lf.cast<double>(), L, 2e-6);
  }
}

}  // namespace
