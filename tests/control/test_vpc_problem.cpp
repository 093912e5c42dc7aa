// The optimal control problem (eq. 10-18): row layout, caching, validation, and the gradient of
// the cost and of every constraint row against finite differences.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<vpc::ArmTask> two_arm_tasks() {
  const vpc::VecX q_star = vpc::pr2_paper_q_star_5_2();
  std::vector<vpc::ArmTask> tasks;
  for (int a = 0; a < 2; ++a) {
    vpc::ArmModel<double> model = vpc::test::pr2_arm(a == 0 ? "r" : "l");
    const vpc::SquareTarget t = vpc::test::target_at(model, vpc::test::pr2_urdf(q_star, a));
    tasks.push_back({std::move(model), t.s_star, t.z_star});
  }
  return tasks;
}

std::vector<vpc::Obstacle> paper_obstacle() {
  return {vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")};
}

// Sets a state near q_init with features measured at that state.
void set_state(vpc::VpcProblem& p, vpc::test::Random& rng) {
  std::vector<vpc::VecX> q, s, z;
  for (vpc::Index a = 0; a < p.arms(); ++a) {
    const auto& model = p.task(a).model;
    vpc::VecX qa = rng.vector(model.dof(), -0.3, 0.3);
    qa(3) = -std::abs(qa(3)) - 0.1;  // elbow and wrist flex must stay <= 0
    qa(5) = -std::abs(qa(5)) - 0.1;
    vpc::ArmData<double> data(model);
    vpc::forward_kinematics(model, qa, data);
    const vpc::SquareTarget t = vpc::square_target(data.base_T_tip, 1.1, 0.1);
    q.push_back(qa);
    s.push_back(t.s_star);
    z.push_back(t.z_star);
  }
  p.set_state(q, s, z, 0.0);
}

TEST(VpcProblem, RowLayoutCountsEveryGroup) {
  vpc::VpcOptions o;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
  EXPECT_EQ(p.variables(), 2 * 7 * 5);
  // Joint limits: 5 limited joints x 2 sides x 5 steps x 2 arms; image: 8 x 2 x 5 x 2;
  // distances: (4 x 4 arm pairs + 2 x 4 obstacle pairs) x 5 steps; terminal: 2.
  EXPECT_EQ(p.rows(), 100 + 160 + 24 * 5 + 2);
  o.joint_limits = o.image_bounds = o.terminal = false;
  o.obstacle_distances = false;
  vpc::VpcProblem q(two_arm_tasks(), paper_obstacle(), o);
  EXPECT_EQ(q.rows(), 16 * 5);
  // Box bounds: the first step and the later ones.
  EXPECT_DOUBLE_EQ(p.upper_bounds()[0], 0.2);
  EXPECT_DOUBLE_EQ(p.lower_bounds()[6], -0.2);
  EXPECT_DOUBLE_EQ(p.upper_bounds()[7], 5.0);
  EXPECT_DOUBLE_EQ(p.upper_bounds()[35], 0.2);  // arm 2, first step
}

TEST(VpcProblem, GradientsMatchFiniteDifferences) {
  vpc::test::Random rng;
  for (const auto model : {vpc::PredictionModel::LocalRK4, vpc::PredictionModel::LocalEuler,
                           vpc::PredictionModel::Global}) {
    for (const auto depth : {vpc::DepthPolicy::Desired, vpc::DepthPolicy::Real}) {
      vpc::VpcOptions o;
      o.model = model;
      o.depth = depth;
      o.terminal_tolerance = 0.05;
      o.input_weight = depth == vpc::DepthPolicy::Real ? 1e-3 : 0.0;
      o.input_rate_weight = depth == vpc::DepthPolicy::Real ? 0.3 : 0.0;
      vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
      for (int trial = 0; trial < 3; ++trial) {
        set_state(p, rng);
        const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
        std::vector<double> grad(static_cast<std::size_t>(p.variables()));
        p.objective(x.data(), grad.data());
        const Eigen::MatrixXd g_num = vpc::test::numerical_jacobian(
            [&p](const Eigen::VectorXd& v) {
              return Eigen::VectorXd::Constant(1, p.objective(v.data(), nullptr));
            },
            x, 1e-7);
        EXPECT_MATRIX_NEAR_REL(Eigen::Map<vpc::VecX>(grad.data(), p.variables()).transpose(), g_num,
                               1e-6);
        const auto m = static_cast<std::size_t>(p.rows());
        std::vector<double> c(m), J(m * static_cast<std::size_t>(p.variables()));
        p.constraints(x.data(), c.data(), J.data());
        const Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(
            J.data(), p.rows(), p.variables());
        const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
            [&p, m](const Eigen::VectorXd& v) {
              Eigen::VectorXd out(static_cast<Eigen::Index>(m));
              p.constraints(v.data(), out.data(), nullptr);
              return out;
            },
            x, 1e-7);
        EXPECT_MATRIX_NEAR_REL(Jm, J_num, 1e-6)
            << vpc::to_string(model) << "/" << vpc::to_string(depth);
      }
    }
  }
}

// The cost is the sum of the arms' shares; arm a's share depends on arm a's inputs only, and its
// gradient (arm_objective) is that of the cost over those inputs, against finite differences.
TEST(VpcProblem, ArmSharesSumToTheCostAndDependOnTheirArmOnly) {
  vpc::test::Random rng;
  vpc::VpcOptions o;
  o.input_weight = 1e-3;
  o.input_rate_weight = 0.3;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
  set_state(p, rng);
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  p.evaluate(x, false);
  EXPECT_NEAR(p.arm_cost(0) + p.arm_cost(1), p.cost(), 1e-12 * p.cost());
  EXPECT_GT(p.arm_cost(0), 0.0);
  EXPECT_GT(p.arm_cost(1), 0.0);
  const vpc::Index nb = p.task(1).model.dof() * o.horizon, off = p.x_offset(1);
  for (vpc::Index a = 0; a < 2; ++a) {
    const vpc::Index other = 1 - a;
    p.evaluate(x, false);
    const double share = p.arm_cost(a);
    vpc::VecX y = x;
    y.segment(p.x_offset(other), nb) = rng.vector(nb, -0.15, 0.15);
    p.evaluate(y, false);
    EXPECT_EQ(p.arm_cost(a), share) << "arm " << a;
    EXPECT_NE(p.arm_cost(other), 0.0);
  }
  std::vector<double> grad(static_cast<std::size_t>(nb));
  p.arm_objective(1, x.data(), grad.data());
  const Eigen::MatrixXd g_num = vpc::test::numerical_jacobian(
      [&](const Eigen::VectorXd& v) {
        vpc::VecX y = x;
        y.segment(off, nb) = v;
        return Eigen::VectorXd::Constant(1, p.arm_objective(1, y.data(), nullptr));
      },
      vpc::VecX(x.segment(off, nb)), 1e-7);
  EXPECT_MATRIX_NEAR_REL(Eigen::Map<vpc::VecX>(grad.data(), nb).transpose(), g_num, 1e-6);
  EXPECT_THROW(p.arm_cost(2), vpc::InvalidArgument);
}

// Central differences over a range of columns match the analytic gradients there and leave the
// other columns zero; a range outside the variables is refused, naming it.
TEST(VpcProblem, CentralDifferencesOverSomeColumnsMatchTheAnalyticOnesThere) {
  vpc::test::Random rng;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), {});
  set_state(p, rng);
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  p.evaluate(x, true);
  const vpc::VecX g = p.cost_gradient();
  const vpc::MatX J = p.constraint_jacobian();
  p.set_gradient_mode(vpc::GradientMode::CentralDifference);
  const vpc::Index off = p.x_offset(1), nb = p.variables() - off;
  p.set_difference_columns(off, nb);
  p.evaluate(x, true);
  EXPECT_LE((p.cost_gradient().tail(nb) - g.tail(nb)).cwiseAbs().maxCoeff(),
            1e-6 * (1 + g.cwiseAbs().maxCoeff()));
  EXPECT_LE((p.constraint_jacobian().rightCols(nb) - J.rightCols(nb)).cwiseAbs().maxCoeff(),
            1e-6 * (1 + J.cwiseAbs().maxCoeff()));
  EXPECT_EQ(p.cost_gradient().head(off).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(p.constraint_jacobian().leftCols(off).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(g.head(off).cwiseAbs().maxCoeff(), 0.0);
  p.set_difference_columns(0, p.variables());
  p.evaluate(x, true);
  EXPECT_LE((p.cost_gradient() - g).cwiseAbs().maxCoeff(), 1e-6 * (1 + g.cwiseAbs().maxCoeff()));
  try {
    p.set_difference_columns(off, nb + 1);
    ADD_FAILURE() << "a range beyond the variables was accepted";
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("set_difference_columns"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0 .. 70"), std::string::npos) << e.what();
  }
}

// A line search revisits points: the cache must follow x, never return a stale prediction.
// The input-rate term rho sum_j |u_j - u_{j-1}|^2 is quadratic: its share of the Gauss-Newton
// Hessian must be its exact Hessian, here the differences of its gradients.
TEST(VpcProblem, GaussNewtonHessianHasTheExactHessianOfTheInputRateTerm) {
  vpc::VpcOptions with, without;
  with.input_rate_weight = 0.7;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), with);
  vpc::VpcProblem q(two_arm_tasks(), paper_obstacle(), without);
  vpc::test::Random rng, same;  // one seed: p and q get the same state
  set_state(p, rng);
  set_state(q, same);
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  Eigen::MatrixXd Hp, Hq;
  p.gauss_newton_hessian(x, Hp);
  q.gauss_newton_hessian(x, Hq);
  const vpc::Index n = p.variables();
  // Gradient of the rate term alone: the difference of the two problems' gradients.
  auto rate_gradient = [&](const vpc::VecX& v) {
    std::vector<double> gp(static_cast<std::size_t>(n)), gq(static_cast<std::size_t>(n));
    p.objective(v.data(), gp.data());
    q.objective(v.data(), gq.data());
    return vpc::VecX(Eigen::Map<vpc::VecX>(gp.data(), n) - Eigen::Map<vpc::VecX>(gq.data(), n));
  };
  const vpc::VecX g0 = rate_gradient(x);
  double worst = 0.0;
  for (vpc::Index i = 0; i < n; ++i) {
    vpc::VecX xi = x;
    xi(i) += 1.0;  // exact for a quadratic
    const vpc::VecX column = rate_gradient(xi) - g0;
    worst = std::max(worst, (column - (Hp - Hq).col(i)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-8);
  EXPECT_GT((Hp - Hq).cwiseAbs().maxCoeff(), 1.0);  // the term is there: 4 rho on its diagonal
}

TEST(VpcProblem, CacheIsKeyedOnThePoint) {
  vpc::test::Random rng;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), vpc::VpcOptions{});
  set_state(p, rng);
  const vpc::VecX x1 = rng.vector(p.variables(), -0.1, 0.1);
  vpc::VecX x2 = x1;
  x2(3) += 1e-3;
  const double f1 = p.objective(x1.data(), nullptr);
  const double f2 = p.objective(x2.data(), nullptr);
  EXPECT_NE(f1, f2);
  EXPECT_EQ(p.objective(x1.data(), nullptr), f1);
  std::vector<double> g(static_cast<std::size_t>(p.variables()));
  EXPECT_EQ(p.objective(x1.data(), g.data()), f1);  // gradient requested after a value-only call
  EXPECT_NE(Eigen::Map<vpc::VecX>(g.data(), p.variables()).norm(), 0.0);
}

namespace {

// Largest difference between p's and a fresh problem's values (and gradients) at x, both at
// p's state.
double difference_from_fresh(vpc::VpcProblem& p,
                             const std::vector<vpc::VecX>& q,
                             const std::vector<vpc::VecX>& s,
                             const std::vector<vpc::VecX>& z,
                             const vpc::VecX& x,
                             bool gradients) {
  vpc::VpcProblem fresh(two_arm_tasks(), paper_obstacle(), p.options());
  fresh.set_state(q, s, z, 0.0);
  p.evaluate(x, gradients);
  fresh.evaluate(x, gradients);
  double d = std::abs(p.cost() - fresh.cost());
  d = std::max(d, (p.constraint_values() - fresh.constraint_values()).cwiseAbs().maxCoeff());
  if (gradients) {
    d = std::max(d, (p.cost_gradient() - fresh.cost_gradient()).cwiseAbs().maxCoeff());
    d = std::max(d, (p.constraint_jacobian() - fresh.constraint_jacobian()).cwiseAbs().maxCoeff());
  }
  return d;
}

}  // namespace

// An arm's prediction is reused where its own inputs are those of its last prediction (an arm
// held fixed while the other is solved): every value and gradient is then exactly a fresh
// problem's, whichever arm moved, after a value-only prediction, after a new state, and after a
// point that throws.
TEST(VpcProblem, AnArmsPredictionIsReusedOnlyAtItsOwnInputsAndState) {
  vpc::test::Random rng;
  vpc::VpcOptions o;
  o.input_rate_weight = 1e-4;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
  std::vector<vpc::VecX> q, s, z;
  for (vpc::Index a = 0; a < p.arms(); ++a) {
    q.push_back(vpc::VecX::Constant(7, -0.2));
    s.push_back(p.task(a).s_star + vpc::VecX::Constant(p.task(a).s_star.size(), 0.03));
    z.push_back(p.task(a).z_star);
  }
  p.set_state(q, s, z, 0.0);
  const vpc::Index nb = p.task(0).model.dof() * o.horizon;
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, x, true), 0.0);
  vpc::VecX y = x;  // arm 2 moves, arm 1 is reused
  y.segment(p.x_offset(1), nb) = rng.vector(nb, -0.15, 0.15);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, y, true), 0.0);
  vpc::VecX w = y;  // arm 1 moves without gradients, then gradients are asked at the same point
  w.segment(p.x_offset(0), nb) = rng.vector(nb, -0.15, 0.15);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, w, false), 0.0);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, w, true), 0.0);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, x, true), 0.0);  // back to the first point
  // A new state with the same inputs: nothing is reused.
  const double before = p.cost();
  q[1](1) += 0.05;
  s[0] *= 1.01;
  p.set_state(q, s, z, 0.0);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, x, true), 0.0);
  EXPECT_NE(p.cost(), before);
  // A non-finite input throws, again at the same point, and leaves no stale prediction.
  vpc::VecX bad = x;
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.evaluate(bad, true), vpc::InvalidArgument);
  EXPECT_THROW(p.evaluate(bad, true), vpc::InvalidArgument);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, x, true), 0.0);
}

// A trial point whose prediction puts a target point behind its camera is penalised, not
// thrown, and never counts as feasible.
TEST(VpcProblem, UndefinedPredictionIsPenalisedAndInfeasible) {
  vpc::VpcOptions o;
  o.model = vpc::PredictionModel::Global;
  o.depth = vpc::DepthPolicy::Real;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
  vpc::test::Random rng;
  set_state(p, rng);
  // Swing every joint of arm 1 at the later-step bound: the camera turns by radians.
  vpc::VecX x = vpc::VecX::Zero(p.variables());
  x.segment(7, 28).setConstant(5.0);
  ASSERT_FALSE(p.evaluate(x, false)) << "expected a target point behind the camera";
  const double f = p.objective(x.data(), nullptr);
  EXPECT_GT(f, 1e7);
  EXPECT_TRUE(std::isfinite(f));
  vpc::Index worst = 0;
  EXPECT_TRUE(std::isinf(p.max_violation(x, true, &worst)));
  EXPECT_EQ(worst, vpc::VpcProblem::kPredictionRow);
  // At zero input the same problem is well defined.
  EXPECT_TRUE(p.evaluate(vpc::VecX::Zero(p.variables()), false));
  EXPECT_LT(p.objective(vpc::VecX::Zero(p.variables()).eval().data(), nullptr), 1e7);
}

TEST(VpcProblem, BadOptionsThrowNamingTheField) {
  auto expect_field = [](vpc::VpcOptions o, const std::string& field) {
    try {
      vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  vpc::VpcOptions o;
  o.horizon = 0;
  expect_field(o, "horizon");
  o = {};
  o.dt = -0.05;
  expect_field(o, "dt");
  o = {};
  o.d_min = -0.1;
  expect_field(o, "d_min");
  o = {};
  o.terminal_tolerance = -1;
  expect_field(o, "terminal_tolerance");
  o = {};
  o.input_rate_weight = std::nan("");
  expect_field(o, "input_rate_weight");
  o = {};
  o.image_min = vpc::Vec2(4, -4);
  o.image_max = vpc::Vec2(-4, 4);
  expect_field(o, "image bounds");
  o = {};
  o.velocity_bound_first = 0;
  expect_field(o, "velocity_bound_first");
  EXPECT_THROW(vpc::VpcProblem({}, {}, vpc::VpcOptions{}), vpc::InvalidArgument);
  auto tasks = two_arm_tasks();
  tasks[1].z_star.resize(3);
  EXPECT_THROW(vpc::VpcProblem(tasks, {}, vpc::VpcOptions{}), vpc::InvalidArgument);
  (void)kPi;
}

TEST(VpcProblem, IndicesOutOfRangeThrowNamingTheRange) {
  const vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), vpc::VpcOptions{});
  EXPECT_NO_THROW((void)p.task(1));
  EXPECT_EQ(p.x_offset(1), 7 * p.options().horizon);
  EXPECT_EQ(p.arm_variables(0), 7 * p.options().horizon);
  EXPECT_EQ(p.x_offset(1) + p.arm_variables(1), p.variables());
  auto expect_message = [](auto f, const std::string& text) {
    try {
      f();
      ADD_FAILURE() << "no exception, expected: " << text;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect_message([&] { (void)p.task(2); }, "arm 2 out of range; expected 0 .. 1");
  expect_message([&] { (void)p.x_offset(-1); }, "VpcProblem::x_offset");
  expect_message([&] { (void)p.arm_variables(2); }, "VpcProblem::arm_variables");
  expect_message([&] { (void)p.q_offset(5); }, "(the problem has 2 arms)");
  expect_message([&] { (void)p.row(p.rows()); }, "row " + std::to_string(p.rows()));
  expect_message([&] { (void)p.row_label(-1); }, "VpcProblem::row");
}

}  // namespace
