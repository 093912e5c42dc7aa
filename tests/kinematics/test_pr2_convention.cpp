// The paper <-> URDF joint convention of the PR2 arms and the paper's configurations
// (docs/pr2_arms.md, "Proposed mapping"; paper §5).
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <vpc/core/error.hpp>
#include <vpc/kinematics/pr2_convention.hpp>

#include "support/matrix_compare.hpp"
#include "support/random.hpp"

namespace {

constexpr double kPr2Pi = 3.14159265358979323846;
using Vec7 = Eigen::Matrix<double, 7, 1>;

Vec7 vec7(double a, double b, double c, double d, double e, double f, double g) {
  Vec7 v;
  v << a, b, c, d, e, f, g;
  return v;
}

// Expects `fn(q)` to throw vpc::InvalidArgument with a message naming `name` and containing `part`.
template <typename F>
void expect_invalid(F&& fn,
                    const Eigen::VectorXd& q,
                    const std::string& name,
                    const std::string& part) {
  try {
    fn(q);
    ADD_FAILURE() << name << " accepted a vector of size " << q.size();
  } catch (const vpc::InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("[vpc] " + name + ": "), std::string::npos) << what;
    EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

TEST(Pr2Convention, SignAndOffset) {
  EXPECT_MATRIX_NEAR(vpc::pr2_paper_sign(), vec7(1, -1, 1, -1, 1, -1, 1), 0.0);
  EXPECT_MATRIX_NEAR(vpc::pr2_paper_offset(), vec7(0, kPr2Pi / 2, 0, 0, 0, 0, 0), 0.0);
}

TEST(Pr2Convention, SingleArmMapping) {
  const Vec7 q_paper = vec7(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7);
  EXPECT_MATRIX_NEAR(vpc::paper_to_urdf(q_paper),
                     vec7(0.1, kPr2Pi / 2 - 0.2, 0.3, -0.4, 0.5, -0.6, 0.7), 1e-15);
  EXPECT_MATRIX_NEAR(vpc::urdf_to_paper(q_paper),
                     vec7(0.1, kPr2Pi / 2 - 0.2, 0.3, -0.4, 0.5, -0.6, 0.7), 1e-15);
}

// paper -> urdf -> paper and urdf -> paper -> urdf are the identity, for 1, 2 and 3 arms.
TEST(Pr2Convention, RoundTripOnRandomVectors) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(200); ++trial) {
    const Eigen::Index n = 7 * rng.integer(1, 3);
    const Eigen::VectorXd q = rng.vector(n, -4.0, 4.0);
    EXPECT_MATRIX_NEAR(vpc::urdf_to_paper(vpc::paper_to_urdf(q)), q, 1e-14);
    EXPECT_MATRIX_NEAR(vpc::paper_to_urdf(vpc::urdf_to_paper(q)), q, 1e-14);
  }
}

// Each arm of a stacked vector is mapped on its own, in place.
TEST(Pr2Convention, StackedArmsAreMappedArmByArm) {
  vpc::test::Random rng;
  const Eigen::VectorXd q = rng.vector(21, -2.0, 2.0);
  const Eigen::VectorXd q_urdf = vpc::paper_to_urdf(q);
  ASSERT_EQ(q_urdf.size(), 21);
  for (Eigen::Index arm = 0; arm < 3; ++arm) {
    EXPECT_MATRIX_NEAR(q_urdf.segment<7>(7 * arm),
                       vpc::paper_to_urdf(Eigen::VectorXd(q.segment<7>(7 * arm))), 0.0);
  }
}

TEST(Pr2Convention, QInitIsTheUrdfZero) {
  const Eigen::VectorXd q_init = vpc::pr2_paper_q_init();
  ASSERT_EQ(q_init.size(), 14);
  EXPECT_MATRIX_NEAR(vpc::paper_to_urdf(q_init), Eigen::VectorXd::Zero(14), 1e-15);
}

TEST(Pr2Convention, QStar52MapsToTheTabulatedUrdfValues) {
  const Eigen::VectorXd q = vpc::paper_to_urdf(vpc::pr2_paper_q_star_5_2());
  ASSERT_EQ(q.size(), 14);
  EXPECT_MATRIX_NEAR(q.head<7>(), vec7(-kPr2Pi / 16, kPr2Pi / 8, 0, -kPr2Pi / 4, 0, -kPr2Pi / 8, 0),
                     1e-15);
  EXPECT_MATRIX_NEAR(q.tail<7>(), vec7(kPr2Pi / 16, 0, kPr2Pi / 4, -kPr2Pi / 8, 0, 0, 0), 1e-15);
  // §5.4 uses the same q*.
  EXPECT_MATRIX_NEAR(vpc::pr2_paper_q_star_5_4(), vpc::pr2_paper_q_star_5_2(), 0.0);
}

// The URDF values of every configuration, as tabulated in docs/pr2_arms.md (3 decimals).
TEST(Pr2Convention, ConfigurationsMatchTheReferenceTable) {
  const auto urdf = [](const Eigen::VectorXd& q_paper) { return vpc::paper_to_urdf(q_paper); };
  Eigen::VectorXd expected(14);
  expected << -0.393, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  EXPECT_MATRIX_NEAR(urdf(vpc::pr2_paper_q_star_5_1()), expected, 5e-4);
  expected << 0.196, 0.393, 0, -0.785, 0, -0.393, 0, -0.196, 0, 0.785, -0.393, 0, 0, 0;
  EXPECT_MATRIX_NEAR(urdf(vpc::pr2_paper_q_star_5_3()), expected, 5e-4);
  expected << -0.393, 0.393, 0, -0.785, 0, -0.393, 0, 0.196, 0, 0.785, -0.393, 0, 0, 0;
  EXPECT_MATRIX_NEAR(urdf(vpc::pr2_paper_q_init_5_5()), expected, 5e-4);
  expected << 0.157, 0, -1.571, -0.524, 3.142, -0.785, 0, -0.157, 0, 1.571, -0.524, 0, 0, 0;
  EXPECT_MATRIX_NEAR(urdf(vpc::pr2_paper_q_star_5_5()), expected, 5e-4);
}

// With the mapping, every paper configuration lies inside the hard limits of models/pr2_arms.urdf
// (continuous joints 5 and 7 excepted), as docs/pr2_arms.md states.
TEST(Pr2Convention, ConfigurationsAreInsideTheHardUrdfLimits) {
  const double inf = std::numeric_limits<double>::infinity();
  const Vec7 lo_r = vec7(-2.2853981634, -0.5236, -3.9, -2.3213, -inf, -2.18, -inf);
  const Vec7 hi_r = vec7(0.714601836603, 1.3963, 0.8, 0.0, inf, 0.0, inf);
  const Vec7 lo_l = vec7(-0.714601836603, -0.5236, -0.8, -2.3213, -inf, -2.18, -inf);
  const Vec7 hi_l = vec7(2.2853981634, 1.3963, 3.9, 0.0, inf, 0.0, inf);
  const Eigen::VectorXd configs[] = {vpc::pr2_paper_q_init(),     vpc::pr2_paper_q_star_5_1(),
                                     vpc::pr2_paper_q_star_5_2(), vpc::pr2_paper_q_star_5_3(),
                                     vpc::pr2_paper_q_star_5_4(), vpc::pr2_paper_q_init_5_5(),
                                     vpc::pr2_paper_q_star_5_5()};
  for (const Eigen::VectorXd& q_paper : configs) {
    const Eigen::VectorXd q = vpc::paper_to_urdf(q_paper);
    for (Eigen::Index j = 0; j < 7; ++j) {
      EXPECT_GE(q(j), lo_r(j) - 1e-12) << "right joint " << j << " of " << q.transpose();
      EXPECT_LE(q(j), hi_r(j) + 1e-12) << "right joint " << j << " of " << q.transpose();
      EXPECT_GE(q(7 + j), lo_l(j) - 1e-12) << "left joint " << j << " of " << q.transpose();
      EXPECT_LE(q(7 + j), hi_l(j) + 1e-12) << "left joint " << j << " of " << q.transpose();
    }
  }
}

TEST(Pr2Convention, WrongSizesThrow) {
  const auto to_urdf = [](const Eigen::VectorXd& q) { return vpc::paper_to_urdf(q); };
  const auto to_paper = [](const Eigen::VectorXd& q) { return vpc::urdf_to_paper(q); };
  for (const Eigen::Index n : {0, 1, 6, 8, 13, 15}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    const std::string got =
        "expected a multiple of 7 values (7 per PR2 arm), got " + std::to_string(n);
    expect_invalid(to_urdf, q, "paper_to_urdf", got);
    expect_invalid(to_paper, q, "urdf_to_paper", got);
  }
  EXPECT_THROW(vpc::paper_to_urdf(Eigen::VectorXd::Zero(8)), vpc::Error);
}

TEST(Pr2Convention, NonFiniteValuesThrowAndNameTheIndex) {
  const auto to_urdf = [](const Eigen::VectorXd& q) { return vpc::paper_to_urdf(q); };
  const auto to_paper = [](const Eigen::VectorXd& q) { return vpc::urdf_to_paper(q); };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(14);
  q(9) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(to_urdf, q, "paper_to_urdf", "entry 9");
  expect_invalid(to_paper, q, "urdf_to_paper", "entry 9");
  q(9) = 0.0;
  q(3) = std::numeric_limits<double>::infinity();
  expect_invalid(to_urdf, q, "paper_to_urdf", "entry 3");
  expect_invalid(to_paper, q, "urdf_to_paper", "entry 3");
}

}  // namespace
