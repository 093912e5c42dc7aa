// The resolved-rate law (prediction/resolved_rate.hpp): its image Jacobian L J against finite
// differences of the true projection, its command removes the error to first order, and it is
// cut to the bound without changing direction.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/prediction/resolved_rate.hpp>
#include <vpc/simulation/square_target.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"

namespace {

// The features of a square seen at q_goal, measured from q (true projection).
struct RateScene {
  vpc::ArmModel<double> arm = vpc::test::pr2_arm("r");
  vpc::SquareTarget target;
  RateScene() : target(vpc::test::target_at(arm, q_goal())) {}
  static vpc::VecX q_goal() {
    return (vpc::VecX(7) << -0.3, 0.2, -0.4, -0.9, 0.3, -0.7, 0.2).finished();
  }
  vpc::VecX features(const vpc::VecX& q) const {
    vpc::ArmData<double> d(arm);
    vpc::forward_kinematics(arm, q, d);
    vpc::VecX s(8);
    for (int i = 0; i < 4; ++i) {
      const vpc::Vec3 p = d.base_T_tip.inverse() * target.base_points[static_cast<std::size_t>(i)];
      s.segment<2>(2 * i) = p.head<2>() / p.z();
    }
    return s;
  }
  vpc::VecX depths(const vpc::VecX& q) const {
    vpc::ArmData<double> d(arm);
    vpc::forward_kinematics(arm, q, d);
    vpc::VecX z(4);
    for (int i = 0; i < 4; ++i) {
      z(i) = (d.base_T_tip.inverse() * target.base_points[static_cast<std::size_t>(i)]).z();
    }
    return z;
  }
};

TEST(ResolvedRate, ImageJacobianIsTheDerivativeOfTheFeaturesInTheJoints) {
  RateScene sc;
  const vpc::VecX q = RateScene::q_goal() + vpc::VecX::Constant(7, 0.05);
  vpc::ResolvedRate rr(sc.arm, 4);
  const vpc::MatX A = rr.linearize(q, sc.features(q), sc.depths(q));
  const vpc::MatX A_num =
      vpc::test::numerical_jacobian([&](const vpc::VecX& v) { return sc.features(v); }, q, 1e-6);
  EXPECT_MATRIX_NEAR_REL(A, A_num, 1e-6);
}

// Near the goal, one period of the unsaturated command with gain 1/T_s removes the error to
// first order (the remaining error is second order), and larger gains are cut to the bound in
// the same direction.
TEST(ResolvedRate, TheCommandRemovesTheErrorToFirstOrderAndIsCutToItsBound) {
  RateScene sc;
  const double dt = 0.05;
  const vpc::VecX q = RateScene::q_goal() + 0.002 * vpc::VecX::LinSpaced(7, -1, 1);
  const vpc::VecX s = sc.features(q);
  const double before = (s - sc.target.s_star).norm();
  vpc::ResolvedRate rr(sc.arm, 4);
  const vpc::VecX dq = rr.command(q, s, sc.depths(q), sc.target.s_star, 1.0 / dt, 10.0);
  ASSERT_LT(dq.cwiseAbs().maxCoeff(), 10.0);  // not cut
  const double after = (sc.features(q + dt * dq) - sc.target.s_star).norm();
  EXPECT_LT(after, 0.05 * before) << "before " << before << ", after " << after;
  const vpc::VecX unbounded = dq;
  const vpc::VecX& cut = rr.command(q, s, sc.depths(q), sc.target.s_star, 1.0 / dt, 1e-3);
  EXPECT_NEAR(cut.cwiseAbs().maxCoeff(), 1e-3, 1e-15);
  EXPECT_MATRIX_NEAR(cut / cut.norm(), unbounded / unbounded.norm(), 1e-12);
  // At the goal the command is zero.
  EXPECT_LE(rr.command(RateScene::q_goal(), sc.target.s_star, sc.target.z_star, sc.target.s_star,
                       1.0, 1.0)
                .norm(),
            1e-9);
}

TEST(ResolvedRate, BadArgumentsAreRefused) {
  RateScene sc;
  vpc::ResolvedRate rr(sc.arm, 4);
  const vpc::VecX q = RateScene::q_goal();
  EXPECT_THROW(rr.command(q.head(6), sc.target.s_star, sc.target.z_star, sc.target.s_star, 1, 1),
               vpc::InvalidArgument);
  EXPECT_THROW(rr.command(q, sc.target.s_star, -sc.target.z_star, sc.target.s_star, 1, 1),
               vpc::InvalidArgument);
  EXPECT_THROW(rr.command(q, sc.target.s_star, sc.target.z_star, sc.target.s_star, 0, 1),
               vpc::InvalidArgument);
  EXPECT_THROW(rr.command(q, sc.target.s_star, sc.target.z_star, sc.target.s_star, 1, NAN),
               vpc::InvalidArgument);
  EXPECT_THROW(vpc::ResolvedRate(sc.arm, 0), vpc::InvalidArgument);
}

}  // namespace
