// Projection, its derivative, back-projection and the pixel layer (paper eq. 1).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <vpc/camera/pinhole_camera.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/random.hpp"

namespace {

using vpc::ProjectionStatus;

TEST(PinholeCamera, ProjectsByDividingByDepth) {
  vpc::Vec2 s;
  ASSERT_EQ(vpc::project(vpc::Vec3(0.3, -0.6, 1.5), &s), ProjectionStatus::Ok);
  EXPECT_DOUBLE_EQ(s.x(), 0.2);
  EXPECT_DOUBLE_EQ(s.y(), -0.4);
}

// The analytic 2x3 derivative matches central differences, small depths included.
TEST(PinholeCamera, DerivativeMatchesFiniteDifferences) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(500); ++trial) {
    const double z = trial % 5 == 0 ? rng.uniform(0.01, 0.05) : rng.uniform(0.1, 5.0);
    const vpc::Vec3 p(rng.uniform(-2, 2) * z, rng.uniform(-2, 2) * z, z);
    vpc::Vec2 s;
    vpc::Mat23 J;
    ASSERT_EQ(vpc::project(p, &s, &J), ProjectionStatus::Ok);
    const double h = 1e-6 * z;
    const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
        [](const Eigen::VectorXd& x) {
          return Eigen::VectorXd(vpc::project_or_throw<double>(x.head<3>()));
        },
        p, h);
    EXPECT_MATRIX_NEAR_REL(J, J_num, 1e-7) << "at p = " << p.transpose();
  }
}

TEST(PinholeCamera, BackProjectionRoundTrips) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(500); ++trial) {
    const vpc::Vec2 s(rng.uniform(-4, 4), rng.uniform(-4, 4));
    const double z = rng.uniform(0.01, 10.0);
    Eigen::Matrix<double, 3, 2> J_p_s;
    vpc::Vec3 J_p_z;
    const vpc::Vec3 p = vpc::back_project(s, z, &J_p_s, &J_p_z);
    EXPECT_NEAR(p.z(), z, 1e-15);
    EXPECT_MATRIX_NEAR(vpc::project_or_throw(p), s, 1e-13);
    // Derivatives of back-projection by central differences.
    Eigen::Vector3d x(s.x(), s.y(), z);
    const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
        [](const Eigen::VectorXd& v) {
          return Eigen::VectorXd(vpc::back_project(vpc::Vec2(v(0), v(1)), v(2)));
        },
        x);
    EXPECT_MATRIX_NEAR(J_p_s, J_num.leftCols<2>(), 1e-8);
    EXPECT_MATRIX_NEAR(J_p_z, J_num.col(2), 1e-8);
    // And the other way round: a point projects, then back-projects with its own depth.
    const vpc::Vec3 q(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0.05, 8));
    EXPECT_MATRIX_NEAR(vpc::back_project(vpc::project_or_throw(q), q.z()), q, 1e-12);
  }
}

// A point at or behind the camera is a status, never an inf or NaN; outputs stay untouched.
TEST(PinholeCamera, PointAtOrBehindCameraIsAStatus) {
  const vpc::Vec2 sentinel(7.0, 7.0);
  vpc::Vec2 s = sentinel;
  vpc::Mat23 J = vpc::Mat23::Constant(3.0);
  EXPECT_EQ(vpc::project(vpc::Vec3(0.1, 0.1, 0.0), &s, &J), ProjectionStatus::BehindCamera);
  EXPECT_EQ(vpc::project(vpc::Vec3(0.1, 0.1, -1.0), &s, &J), ProjectionStatus::BehindCamera);
  EXPECT_EQ(vpc::project(vpc::Vec3(0.1, 0.1, -0.0), &s, &J), ProjectionStatus::BehindCamera);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(vpc::project(vpc::Vec3(nan, 0, 1), &s, &J), ProjectionStatus::NonFiniteInput);
  EXPECT_EQ(vpc::project(vpc::Vec3(0, 0, inf), &s, &J), ProjectionStatus::NonFiniteInput);
  // 1e300 / 1e-300 overflows: the image would be inf.
  EXPECT_EQ(vpc::project(vpc::Vec3(1e300, 0, 1e-300), &s, &J), ProjectionStatus::TooClose);
  // Denormal depth: 1/z overflows.
  EXPECT_EQ(vpc::project(vpc::Vec3(0, 0, 1e-310), &s, &J), ProjectionStatus::TooClose);
  // A caller-chosen minimum depth.
  EXPECT_EQ(vpc::project(vpc::Vec3(0, 0, 0.01), &s, &J, 0.05), ProjectionStatus::TooClose);
  EXPECT_EQ(s, sentinel);
  EXPECT_EQ(J, vpc::Mat23::Constant(3.0));
  EXPECT_THROW(vpc::project_or_throw(vpc::Vec3(0, 0, -1)), vpc::GeometryError);
  EXPECT_THROW(vpc::back_project(vpc::Vec2(0, 0), 0.0), vpc::InvalidArgument);
  EXPECT_THROW(vpc::back_project(vpc::Vec2(0, 0), -2.0), vpc::InvalidArgument);
  EXPECT_THROW(vpc::back_project(vpc::Vec2(0, 0), nan), vpc::InvalidArgument);
  EXPECT_THROW(vpc::back_project(vpc::Vec2(nan, 0), 1.0), vpc::InvalidArgument);
  // Float overflows much earlier than double: still a status.
  vpc::Vector2<float> sf;
  EXPECT_EQ(vpc::project(vpc::Vector3<float>(1e20f, 0.f, 1e-20f), &sf), ProjectionStatus::TooClose);
}

TEST(PinholeCamera, ErrorMessageNamesTheDepth) {
  try {
    vpc::back_project(vpc::Vec2(0, 0), -2.0);
    FAIL() << "no exception";
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("[vpc] back_project: depth z = -2"), std::string::npos)
        << e.what();
  }
}

TEST(PinholeCamera, FloatAgreesWithDoubleToFloatPrecision) {
  vpc::test::Random rng;
  for (int trial = 0; trial < 1000; ++trial) {
    const vpc::Vec3 p(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0.1, 5.0));
    vpc::Vec2 s;
    vpc::Mat23 J;
    vpc::Vector2<float> sf;
    vpc::Matrix23<float> Jf;
    ASSERT_EQ(vpc::project(p, &s, &J), ProjectionStatus::Ok);
    ASSERT_EQ(vpc::project(vpc::Vector3<float>(p.cast<float>()), &sf, &Jf), ProjectionStatus::Ok);
    EXPECT_MATRIX_NEAR_REL(sf.cast<double>(), s, 1e-6);
    EXPECT_MATRIX_NEAR_REL(Jf.cast<double>(), J, 1e-6);
  }
}

TEST(PixelIntrinsics, RoundTripsAndDerivatives) {
  const auto K = vpc::PixelIntrinsics<double>::make(525.0, 520.0, 319.5, 239.5);
  const vpc::Vec2 s(0.12, -0.3);
  vpc::Matrix2<double> J_px_s, J_s_px;
  const vpc::Vec2 px = K.to_pixels(s, &J_px_s);
  EXPECT_NEAR(px.x(), 525.0 * 0.12 + 319.5, 1e-12);
  EXPECT_NEAR(px.y(), 520.0 * -0.3 + 239.5, 1e-12);
  EXPECT_MATRIX_NEAR(K.to_normalized(px, &J_s_px), s, 1e-14);
  EXPECT_MATRIX_NEAR(J_px_s * J_s_px, vpc::Matrix2<double>::Identity(), 1e-15);
  const vpc::Vec3 p(0.3, 0.1, 1.2);
  vpc::Vec2 px2;
  vpc::Mat23 J_px_p;
  ASSERT_EQ(K.project_to_pixels(p, &px2, &J_px_p), ProjectionStatus::Ok);
  const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
      [&K](const Eigen::VectorXd& x) {
        vpc::Vec2 out;
        K.project_to_pixels(x.head<3>(), &out);
        return Eigen::VectorXd(out);
      },
      p);
  EXPECT_MATRIX_NEAR_REL(J_px_p, J_num, 1e-7);
  EXPECT_EQ(K.project_to_pixels(vpc::Vec3(0, 0, -1), &px2), ProjectionStatus::BehindCamera);
  EXPECT_THROW(vpc::PixelIntrinsics<double>::make(0.0, 1.0, 0, 0), vpc::InvalidArgument);
  EXPECT_THROW(vpc::PixelIntrinsics<double>::make(1.0, -1.0, 0, 0), vpc::InvalidArgument);
  EXPECT_THROW(vpc::PixelIntrinsics<double>::make(1.0, 1.0, NAN, 0), vpc::InvalidArgument);
}

}  // namespace
