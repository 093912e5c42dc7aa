// The optimal control problem (eq. 10-18): row layout, caching, validation, and the gradient of
// the cost and of every constraint row against finite differences.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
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
  // The defaults free 3 inputs per arm; the rows run over the 5 predicted states all the same.
  const vpc::VpcProblem defaults(two_arm_tasks(), paper_obstacle(), vpc::VpcOptions{});
  EXPECT_EQ(defaults.variables(), 2 * 7 * 3);
  vpc::VpcOptions o = vpc::test::section5_options();
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
  EXPECT_EQ(defaults.rows(), p.rows());
  EXPECT_EQ(p.variables(), 2 * 7 * 5);
  // Joint limits: 5 limited joints x 2 sides x 5 steps x 2 arms; image: 8 x 2 x 5 x 2;
  // distances: (4 x 4 arm pairs + 2 x 4 obstacle pairs) x 5 steps; terminal: 2.
  EXPECT_EQ(p.rows(), 100 + 160 + 24 * 5 + 2);
  o.joint_limits = o.image_bounds = o.terminal = false;
  o.obstacle_distances = false;
  vpc::VpcProblem q(two_arm_tasks(), paper_obstacle(), o);
  EXPECT_EQ(q.rows(), 16 * 5);
  // Box bounds: the first step and the later ones, each the smaller of the option's bound and
  // the URDF's velocity limit (2.088 rad/s for the pan joint, 3.6 for the wrist roll).
  const vpc::VecX& limit = p.task(0).model.velocity_limits();
  ASSERT_DOUBLE_EQ(limit(0), 2.088);
  ASSERT_DOUBLE_EQ(limit(6), 3.6);
  EXPECT_DOUBLE_EQ(p.upper_bounds()[0], 0.2);
  EXPECT_DOUBLE_EQ(p.lower_bounds()[6], -0.2);
  EXPECT_DOUBLE_EQ(p.upper_bounds()[7], 2.088);
  EXPECT_DOUBLE_EQ(p.lower_bounds()[13], -3.6);
  EXPECT_DOUBLE_EQ(p.upper_bounds()[35], 0.2);  // arm 2, first step
  // Two free inputs per arm: the variables shrink, the rows (over Np) do not.
  vpc::VpcOptions b;
  b.control_horizon = 2;
  vpc::VpcProblem r(two_arm_tasks(), paper_obstacle(), b);
  EXPECT_EQ(r.variables(), 2 * 7 * 2);
  EXPECT_EQ(r.rows(), p.rows());
  EXPECT_DOUBLE_EQ(r.upper_bounds()[6], 0.2);
  EXPECT_DOUBLE_EQ(r.upper_bounds()[7], 2.088);
  EXPECT_DOUBLE_EQ(r.upper_bounds()[14], 0.2);  // arm 2, first input
}

TEST(VpcProblem, GradientsMatchFiniteDifferences) {
  vpc::test::Random rng;
  for (const int nc : {0, 2}) {
    for (const auto model : {vpc::PredictionModel::LocalRK4, vpc::PredictionModel::LocalEuler,
                             vpc::PredictionModel::Global}) {
      for (const auto depth : {vpc::DepthPolicy::Desired, vpc::DepthPolicy::Real}) {
        vpc::VpcOptions o;
        o.control_horizon = nc;
        o.model = model;
        o.depth = depth;
        o.terminal_tolerance = 0.05;
        o.input_weight = depth == vpc::DepthPolicy::Real ? 1e-3 : 0.0;
        o.input_rate_weight = depth == vpc::DepthPolicy::Real ? 0.3 : 0.0;
        vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
        for (int trial = 0; trial < 2; ++trial) {
          set_state(p, rng);
          const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
          const vpc::VecX g = p.evaluate(x, true).cost_gradient;
          const vpc::MatX J = p.evaluate(x, true).J;
          const Eigen::MatrixXd g_num = vpc::test::numerical_jacobian(
              [&p](const Eigen::VectorXd& v) {
                return Eigen::VectorXd::Constant(1, p.evaluate(v, false).cost);
              },
              x, 1e-7);
          EXPECT_MATRIX_NEAR_REL(g.transpose(), g_num, 1e-6);
          const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
              [&p](const Eigen::VectorXd& v) { return vpc::VecX(p.evaluate(v, false).c); }, x,
              1e-7);
          EXPECT_MATRIX_NEAR_REL(J, J_num, 1e-6)
              << vpc::to_string(model) << "/" << vpc::to_string(depth) << " Nc " << nc;
        }
      }
    }
  }
}

// With Nc free inputs, the problem is the unblocked one at the applied inputs: input j applies
// free input min(j, Nc - 1); the cost's input terms aside, the values are the same, and the
// gradients are the unblocked ones with the columns of each free input summed.
TEST(VpcProblem, MoveBlockingIsTheUnblockedProblemAtTheAppliedInputs) {
  vpc::test::Random rng, same;
  vpc::VpcOptions full = vpc::test::section5_options(), blocked;
  full.input_weight = full.input_rate_weight = 0.0;
  blocked = full;
  blocked.control_horizon = 2;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), blocked);
  vpc::VpcProblem q(two_arm_tasks(), paper_obstacle(), full);
  set_state(p, rng);
  set_state(q, same);
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  const vpc::MoveBlocking& mb = p.blocking();
  vpc::VecX applied(q.variables());
  for (vpc::Index a = 0; a < 2; ++a) {
    mb.expand(x.segment(p.x_offset(a), p.arm_variables(a)), 7,
              applied.segment(q.x_offset(a), q.arm_variables(a)));
  }
  EXPECT_EQ(applied.segment(7 * 2, 7), x.segment(7, 7));  // input 2 of arm 1 repeats input 1
  EXPECT_EQ(applied.segment(q.x_offset(1) + 7 * 4, 7), x.segment(p.x_offset(1) + 7, 7));
  const vpc::Evaluation ep = p.evaluate(x, true);
  const vpc::Evaluation eq = q.evaluate(applied, true);
  EXPECT_NEAR(ep.cost, eq.cost, 1e-12 * eq.cost);
  EXPECT_MATRIX_NEAR(ep.c, eq.c, 1e-12);
  vpc::MatX J_free(q.rows(), p.variables());
  for (vpc::Index a = 0; a < 2; ++a) {
    mb.compress_columns(eq.J.middleCols(q.x_offset(a), q.arm_variables(a)), 7,
                        J_free.middleCols(p.x_offset(a), p.arm_variables(a)));
  }
  EXPECT_MATRIX_NEAR(ep.J, J_free, 1e-12);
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
  const vpc::Evaluation& e = p.evaluate(x, false);
  EXPECT_NEAR(e.arm_cost(0) + e.arm_cost(1), e.cost, 1e-12 * e.cost);
  EXPECT_GT(e.arm_cost(0), 0.0);
  EXPECT_GT(e.arm_cost(1), 0.0);
  const vpc::Index nb = p.arm_variables(1), off = p.x_offset(1);
  for (vpc::Index a = 0; a < 2; ++a) {
    const vpc::Index other = 1 - a;
    const double share = p.evaluate(x, false).arm_cost(a);
    vpc::VecX y = x;
    y.segment(p.x_offset(other), nb) = rng.vector(nb, -0.15, 0.15);
    EXPECT_EQ(p.evaluate(y, false).arm_cost(a), share) << "arm " << a;
    EXPECT_NE(p.evaluate(y, false).arm_cost(other), 0.0);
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
  EXPECT_THROW(p.arm_objective(2, x.data(), nullptr), vpc::InvalidArgument);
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
  const vpc::Evaluation& e = p.evaluate(x, gradients);
  const vpc::Evaluation& f = fresh.evaluate(x, gradients);
  double d = std::abs(e.cost - f.cost);
  d = std::max(d, (e.c - f.c).cwiseAbs().maxCoeff());
  if (gradients) {
    d = std::max(d, (e.cost_gradient - f.cost_gradient).cwiseAbs().maxCoeff());
    d = std::max(d, (e.J - f.J).cwiseAbs().maxCoeff());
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
  const vpc::Index nb = p.arm_variables(0);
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
  const double before = p.evaluate(x, false).cost;
  q[1](1) += 0.05;
  s[0] *= 1.01;
  p.set_state(q, s, z, 0.0);
  EXPECT_EQ(difference_from_fresh(p, q, s, z, x, true), 0.0);
  EXPECT_NE(p.evaluate(x, false).cost, before);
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
  ASSERT_FALSE(p.evaluate(x, false).valid) << "expected a target point behind the camera";
  const double f = p.objective(x.data(), nullptr);
  EXPECT_GT(f, 1e7);
  EXPECT_TRUE(std::isfinite(f));
  const vpc::Violation v = p.max_violation(x, true);
  EXPECT_TRUE(std::isinf(v.value));
  EXPECT_EQ(v.row, vpc::Violation::kPrediction);
  // At zero input the same problem is well defined.
  EXPECT_TRUE(p.evaluate(vpc::VecX::Zero(p.variables()), false).valid);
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
  o = {};
  o.control_horizon = 6;
  expect_field(o, "control_horizon = 6; expected 1 .. horizon (5), or 0");
  o.control_horizon = -1;
  expect_field(o, "control_horizon = -1");
  EXPECT_THROW(vpc::VpcProblem({}, {}, vpc::VpcOptions{}), vpc::InvalidArgument);
  auto tasks = two_arm_tasks();
  tasks[1].z_star.resize(3);
  EXPECT_THROW(vpc::VpcProblem(tasks, {}, vpc::VpcOptions{}), vpc::InvalidArgument);
  (void)kPi;
}

TEST(VpcProblem, IndicesOutOfRangeThrowNamingTheRange) {
  const vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), vpc::test::section5_options());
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

// A live target: set_target() changes the goal the cost and the terminal rows measure, keeps the
// sizes, and refuses a target of another size, outside the image or with a bad depth.
TEST(VpcProblem, SetTargetReplacesTheGoalAndRefusesABadOne) {
  vpc::test::Random rng;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), vpc::VpcOptions{});
  set_state(p, rng);
  const vpc::VecX x = rng.vector(p.variables(), -0.1, 0.1);
  const double share0 = p.evaluate(x, false).arm_cost(0);
  const double share1 = p.evaluate(x, false).arm_cost(1);
  const vpc::VecX s_star = p.task(1).s_star + vpc::VecX::Constant(8, 0.2);
  const vpc::VecX z_star = p.task(1).z_star * 1.2;
  p.set_target(1, s_star, z_star);
  EXPECT_EQ(p.task(1).s_star, s_star);
  EXPECT_EQ(p.task(1).z_star, z_star);
  EXPECT_EQ(p.evaluate(x, false).arm_cost(0), share0);  // arm 1's goal is untouched
  EXPECT_NE(p.evaluate(x, false).arm_cost(1), share1);
  auto expect_message = [&](const vpc::VecX& s, const vpc::VecX& z, const std::string& text) {
    try {
      p.set_target(1, s, z);
      ADD_FAILURE() << "accepted; expected: " << text;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect_message(vpc::VecX::Zero(6), vpc::VecX::Ones(3), "expected size 8, got 6");
  expect_message(vpc::VecX::Constant(8, 5.0), z_star, "outside the image bounds");
  expect_message(s_star, -z_star, "z_star: expected finite depths > 0 m");
  EXPECT_THROW(p.set_target(2, s_star, z_star), vpc::InvalidArgument);
  EXPECT_EQ(p.task(1).s_star, s_star);  // a refused target leaves the last one
}

// Live obstacles: set_obstacles() rebuilds the distance rows for any number of obstacles, and
// the new rows' gradients match finite differences.
TEST(VpcProblem, SetObstaclesRebuildsTheDistanceRows) {
  vpc::test::Random rng;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), vpc::VpcOptions{});
  const vpc::Index with_one = p.rows();
  p.set_obstacles({});
  EXPECT_EQ(p.rows(), with_one - 2 * 4 * 5);  // 2 arms x 4 links x 5 steps
  p.set_obstacles({vpc::Obstacle::sphere(vpc::Vec3(0.6, -0.3, 0.1), 0.05, "a"),
                   vpc::Obstacle::sphere(vpc::Vec3(0.6, 0.3, 0.1), 0.05, "b")});
  EXPECT_EQ(p.rows(), with_one + 2 * 4 * 5);
  EXPECT_EQ(p.row_label(p.rows() - 3).find("distance"), 0u) << p.row_label(p.rows() - 3);
  set_state(p, rng);
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  const vpc::MatX J = p.evaluate(x, true).J;
  const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
      [&p](const Eigen::VectorXd& v) { return vpc::VecX(p.evaluate(v, false).c); }, x, 1e-7);
  EXPECT_MATRIX_NEAR_REL(J, J_num, 1e-6);
}

// The pairs the self-collision rows leave out: computed from the model as disabled_self_pairs()
// computes them, or the task's own list; none without self-collision rows.
TEST(VpcProblem, SelfDisabledIsTheListTheRowsUse) {
  const vpc::VecX q_star = vpc::test::pr2_urdf(vpc::pr2_paper_q_star_5_2(), 0);
  vpc::ArmModel<double> model = vpc::test::pr2_arm_shapes("r");
  const vpc::SquareTarget t = vpc::test::target_at(model, q_star);
  vpc::VpcOptions o;  // Capsules, self-collision on
  const vpc::VpcProblem computed({{model, t.s_star, t.z_star}}, {}, o);
  const std::vector<vpc::DisabledPair> expected = vpc::disabled_self_pairs(
      model, vpc::link_capsules(model, vpc::CollisionModel::Capsules, o.link_radius), o.self_d_min);
  ASSERT_FALSE(expected.empty());
  ASSERT_EQ(computed.self_disabled(0).size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(computed.self_disabled(0)[i].link1, expected[i].link1);
    EXPECT_EQ(computed.self_disabled(0)[i].link2, expected[i].link2);
    EXPECT_EQ(computed.self_disabled(0)[i].reason, expected[i].reason);
  }
  const std::vector<vpc::DisabledPair> own{{"r_upper_arm_link", "r_forearm_link", "User"}};
  const vpc::VpcProblem given({{model, t.s_star, t.z_star, own}}, {}, o);
  ASSERT_EQ(given.self_disabled(0).size(), 1u);
  EXPECT_EQ(given.self_disabled(0)[0].reason, "User");
  // More pairs get rows with the shorter list.
  EXPECT_GT(given.distance_set().size(), computed.distance_set().size());
  o.collision_model = vpc::CollisionModel::PaperSegments;
  EXPECT_TRUE(vpc::VpcProblem({{model, t.s_star, t.z_star, own}}, {}, o).self_disabled(0).empty());
  o.collision_model = vpc::CollisionModel::Capsules;
  o.self_collision = false;
  EXPECT_TRUE(vpc::VpcProblem({{model, t.s_star, t.z_star}}, {}, o).self_disabled(0).empty());
  EXPECT_THROW(computed.self_disabled(1), vpc::InvalidArgument);
  EXPECT_THROW(computed.self_disabled(-1), vpc::InvalidArgument);
}

}  // namespace

// The limit-push term of the stall escape (set_limit_push): zero with w = 0 and for joints
// farther than the margin from their rows' bounds, w (margin - d)^2 summed over the horizon in
// its arm's share otherwise; its gradient against finite differences, and its share of the
// Gauss-Newton Hessian exact (it is quadratic in the predicted joints inside the margin).
TEST(VpcProblem, TheLimitPushTermHasExactDerivativesAndVanishesOutsideItsMargin) {
  for (const int nc : {0, 2}) {
    vpc::test::Random rng, same;  // one seed: p and q get the same state
    vpc::VpcOptions o;
    o.control_horizon = nc;
    o.joint_noise_std = 1e-3;  // the rows' bounds, 5 sigma inside the limits
    vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
    vpc::VpcProblem q(two_arm_tasks(), paper_obstacle(), o);
    set_state(p, rng);  // elbow and wrist flex 0.1 .. 0.4 rad from their upper limits
    set_state(q, same);
    const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
    const double base = q.evaluate(x, false).cost;
    p.set_limit_push(0.0, 0.5);
    EXPECT_EQ(p.evaluate(x, false).cost, base);
    p.set_limit_push(0.3, 1e-3);  // no predicted joint this close: no term
    EXPECT_EQ(p.evaluate(x, false).cost, base);
    p.set_limit_push(0.3, 0.5);
    EXPECT_DOUBLE_EQ(p.limit_push(), 0.3);
    const vpc::Evaluation& e = p.evaluate(x, true);
    EXPECT_GT(e.cost, base + 1e-3);
    EXPECT_NEAR(e.arm_cost.sum(), e.cost, 1e-12 * e.cost);
    const vpc::VecX g = e.cost_gradient;
    const Eigen::MatrixXd g_num = vpc::test::numerical_jacobian(
        [&p](const Eigen::VectorXd& v) {
          return Eigen::VectorXd::Constant(1, p.evaluate(v, false).cost);
        },
        x, 1e-7);
    EXPECT_MATRIX_NEAR_REL(g.transpose(), g_num, 1e-6) << "Nc " << nc;
    Eigen::MatrixXd Hp, Hq;
    p.gauss_newton_hessian(x, Hp);
    q.gauss_newton_hessian(x, Hq);
    const vpc::Index n = p.variables();
    auto push_gradient = [&](const vpc::VecX& v) {
      std::vector<double> gp(static_cast<std::size_t>(n)), gq(static_cast<std::size_t>(n));
      p.objective(v.data(), gp.data());
      q.objective(v.data(), gq.data());
      return vpc::VecX(Eigen::Map<vpc::VecX>(gp.data(), n) - Eigen::Map<vpc::VecX>(gq.data(), n));
    };
    double worst = 0.0;
    for (vpc::Index i = 0; i < n; ++i) {
      vpc::VecX up = x, down = x;
      up(i) += 1e-6;
      down(i) -= 1e-6;
      const vpc::VecX column = (push_gradient(up) - push_gradient(down)) / 2e-6;
      worst = std::max(worst, (column - (Hp - Hq).col(i)).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, 1e-5) << "Nc " << nc;
    EXPECT_GT((Hp - Hq).cwiseAbs().maxCoeff(), 1e-4);  // the term is there
    EXPECT_THROW(p.set_limit_push(-1.0, 0.5), vpc::InvalidArgument);
    EXPECT_THROW(p.set_limit_push(1.0, std::nan("")), vpc::InvalidArgument);
  }
}

// An arm's image weight (set_image_weight, the stall escape's yielding arm) multiplies its image
// term of eq. (11) and nothing else: with no input terms its share is w times the unweighted
// one, the other arm's is unchanged; the gradient against finite differences, its block of the
// Gauss-Newton Hessian w times the unweighted one; a weight not > 0, or an arm out of range,
// is refused with the function and the value.
TEST(VpcProblem, AnArmsImageWeightScalesItsImageTermWithExactDerivatives) {
  vpc::test::Random rng, same;
  vpc::VpcOptions o;
  o.input_weight = 0.0;
  o.input_rate_weight = 0.0;
  vpc::VpcProblem p(two_arm_tasks(), paper_obstacle(), o);
  vpc::VpcProblem q(two_arm_tasks(), paper_obstacle(), o);
  set_state(p, rng);
  set_state(q, same);
  const vpc::VecX x = rng.vector(p.variables(), -0.15, 0.15);
  EXPECT_EQ(p.image_weight(0), 1.0);
  p.set_image_weight(0, 0.1);
  EXPECT_EQ(p.image_weight(0), 0.1);
  const vpc::Evaluation e = p.evaluate(x, true);
  const vpc::Evaluation& base = q.evaluate(x, true);
  ASSERT_GT(base.arm_cost(0), 0.0);
  EXPECT_NEAR(e.arm_cost(0), 0.1 * base.arm_cost(0), 1e-12 * base.arm_cost(0));
  EXPECT_EQ(e.arm_cost(1), base.arm_cost(1));
  const Eigen::MatrixXd g_num = vpc::test::numerical_jacobian(
      [&p](const Eigen::VectorXd& v) {
        return Eigen::VectorXd::Constant(1, p.evaluate(v, false).cost);
      },
      x, 1e-7);
  EXPECT_MATRIX_NEAR_REL(e.cost_gradient.transpose(), g_num, 1e-6);
  Eigen::MatrixXd Hp, Hq;
  p.gauss_newton_hessian(x, Hp);
  q.gauss_newton_hessian(x, Hq);
  const vpc::Index n0 = p.arm_variables(0), n1 = p.arm_variables(1);
  EXPECT_MATRIX_NEAR_REL(Hp.topLeftCorner(n0, n0), 0.1 * Hq.topLeftCorner(n0, n0), 1e-12);
  EXPECT_MATRIX_NEAR_REL(Hp.bottomRightCorner(n1, n1), Hq.bottomRightCorner(n1, n1), 1e-12);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    try {
      p.set_image_weight(1, bad);
      ADD_FAILURE() << "w = " << bad << " accepted";
    } catch (const vpc::InvalidArgument& error) {
      EXPECT_NE(std::string(error.what()).find("set_image_weight"), std::string::npos);
      EXPECT_NE(std::string(error.what()).find("expected a finite value > 0"), std::string::npos);
    }
  }
  EXPECT_THROW(p.set_image_weight(2, 1.0), vpc::InvalidArgument);
  EXPECT_EQ(p.image_weight(1), 1.0);
}
