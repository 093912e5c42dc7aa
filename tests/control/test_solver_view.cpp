// The problem as the solver sees it (detail::SolverView): preconditioned variables, a working
// set of rows and one guard row that aggregates every row left out. Its values and gradients
// against central finite differences, and the guard's bound on the rows it aggregates.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace {

using vpc::test::pr2_arm;
using vpc::test::pr2_urdf;
using vpc::test::target_at;

// The two PR2 arms of section 5.2 at q = 0, the paper's point obstacle near the right arm.
struct TwoArmsAtRest {
  vpc::VpcProblem problem;
  static vpc::VpcProblem make() {
    const vpc::VecX q_star = vpc::pr2_paper_q_star_5_2();
    std::vector<vpc::ArmTask> tasks;
    for (int a = 0; a < 2; ++a) {
      vpc::ArmModel<double> m = pr2_arm(a == 0 ? "r" : "l");
      const vpc::SquareTarget t = target_at(m, pr2_urdf(q_star, a));
      tasks.push_back({m, t.s_star, t.z_star});
    }
    return vpc::VpcProblem(
        tasks, {vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")}, {});
  }
  TwoArmsAtRest() : problem(make()) {
    std::vector<vpc::VecX> q, s, z;
    for (vpc::Index a = 0; a < 2; ++a) {
      const vpc::ArmTask& t = problem.task(a);
      q.push_back(vpc::VecX::Zero(7));
      // Features of a camera a little off the goal: s* shifted, inside the image.
      s.push_back(t.s_star +
                  vpc::VecX::Constant(t.s_star.size(), 0.05 * static_cast<double>(a + 1)));
      z.push_back(t.z_star);
    }
    problem.set_state(q, s, z, 0.0);
  }
};

// A plan of moderate velocities inside the box: later inputs 0.5 rad/s, first 0.1 rad/s.
vpc::VecX some_plan(const vpc::VpcProblem& p) {
  vpc::VecX x(p.variables());
  for (vpc::Index i = 0; i < x.size(); ++i) {
    const double b = p.upper_bounds()[static_cast<std::size_t>(i)];
    x(i) = 0.5 * b * std::sin(0.7 * static_cast<double>(i) + 0.3);
  }
  return x;
}

// Largest errors of the view's gradients at u against central differences, and the largest
// differences (their scale): over every row, over the last row alone (the guard, when there is
// one) and for the objective.
struct GradientErrors {
  double rows = 0, rows_scale = 0, last = 0, last_scale = 0, objective = 0, objective_scale = 0;
};
GradientErrors gradient_errors(vpc::detail::SolverView& view, const std::vector<double>& u) {
  const vpc::Index n = static_cast<vpc::Index>(u.size()), m = view.rows();
  std::vector<double> c(static_cast<std::size_t>(m)), G(static_cast<std::size_t>(m * n));
  std::vector<double> g(static_cast<std::size_t>(n));
  view.constraints(u.data(), c.data(), G.data());
  view.objective(u.data(), g.data());
  const double h = 1e-6;
  GradientErrors e;
  for (vpc::Index i = 0; i < n; ++i) {
    std::vector<double> up = u, um = u, cp(c.size()), cm(c.size());
    up[static_cast<std::size_t>(i)] += h;
    um[static_cast<std::size_t>(i)] -= h;
    view.constraints(up.data(), cp.data(), nullptr);
    view.constraints(um.data(), cm.data(), nullptr);
    for (vpc::Index r = 0; r < m; ++r) {
      const std::size_t k = static_cast<std::size_t>(r);
      const double fd = (cp[k] - cm[k]) / (2 * h);
      const double err = std::abs(fd - G[static_cast<std::size_t>(r * n + i)]);
      e.rows = std::max(e.rows, err);
      e.rows_scale = std::max(e.rows_scale, std::abs(fd));
      if (r == m - 1) {
        e.last = std::max(e.last, err);
        e.last_scale = std::max(e.last_scale, std::abs(fd));
      }
    }
    const double fd =
        (view.objective(up.data(), nullptr) - view.objective(um.data(), nullptr)) / (2 * h);
    e.objective = std::max(e.objective, std::abs(fd - g[static_cast<std::size_t>(i)]));
    e.objective_scale = std::max(e.objective_scale, std::abs(fd));
  }
  return e;
}

TEST(SolverView, GuardRowAndWorkingSetMatchFiniteDifferencesInPreconditionedVariables) {
  TwoArmsAtRest s;
  vpc::detail::SolverView view(s.problem);
  const vpc::VecX x0 = some_plan(s.problem);
  view.reset(x0, true, 1e-5);
  view.select_near_active(x0, 0.5);
  ASSERT_TRUE(view.has_guard());
  const vpc::Index n = view.variables(), m = view.rows();
  ASSERT_LT(m, view.max_rows());  // rows were left out, and one guard row stands for them
  // A point u away from 0 (x away from x0), so that P and the KS weights both matter.
  std::vector<double> u(static_cast<std::size_t>(n));
  for (vpc::Index i = 0; i < n; ++i)
    u[static_cast<std::size_t>(i)] = 0.02 * std::cos(1.3 * static_cast<double>(i));
  const GradientErrors e = gradient_errors(view, u);  // the guard row is the last
  EXPECT_LE(e.rows, 1e-6 * std::max(1.0, e.rows_scale));
  EXPECT_LE(e.objective, 1e-6 * std::max(1.0, e.objective_scale));
  EXPECT_LE(e.last, 1e-6 * std::max(1.0, e.last_scale));
}

// P is read column by column through x = x0 + P u at the unit vectors u = e_i.
vpc::MatX preconditioner(const vpc::detail::SolverView& view, const vpc::VecX& x0) {
  const vpc::Index n = x0.size();
  vpc::MatX P(n, n);
  std::vector<double> u(static_cast<std::size_t>(n), 0.0);
  vpc::VecX x(n);
  for (vpc::Index i = 0; i < n; ++i) {
    u[static_cast<std::size_t>(i)] = 1.0;
    view.to_x(u.data(), x);
    P.col(i) = x - x0;
    u[static_cast<std::size_t>(i)] = 0.0;
  }
  return P;
}

// P = L^-T whitens the Gauss-Newton Hessian regularised by mu_rel mean(diag H) and damped, arm by
// arm, by kappa f_a mean(diag H_aa), f_a the arm's cost share at x0: P^T (H + D) P = I.
TEST(SolverView, PreconditionerWhitensTheGaussNewtonHessianDampedByEachArmsCostShare) {
  TwoArmsAtRest s;
  vpc::VpcProblem& p = s.problem;
  vpc::detail::SolverView view(p);
  const vpc::VecX x0 = some_plan(p);
  const double mu_rel = 1e-5, kappa = 0.5;
  vpc::MatX H;
  p.gauss_newton_hessian(x0, H);
  const vpc::Index n = p.variables();
  vpc::MatX regularised = H;
  regularised.diagonal().array() += mu_rel * H.diagonal().mean();
  p.evaluate(x0, false);
  const double f0 = p.arm_cost(0), f1 = p.arm_cost(1);
  ASSERT_GT(std::min(f0, f1), 1e-3);  // the features are off their goal: the damping matters
  // Two different shares, so that damping arm by arm differs from damping by the mean share.
  ASSERT_GT(std::abs(f1 - f0), 0.05 * (f0 + f1));
  // The regularised H, each arm's diagonal block damped by kappa share(a) mean(diag H_aa).
  auto damped_by = [&](auto share) {
    vpc::MatX D = regularised;
    for (vpc::Index a = 0; a < 2; ++a) {
      const vpc::Index off = p.x_offset(a), nb = n / 2;
      D.diagonal().segment(off, nb).array() +=
          kappa * share(a) * H.diagonal().segment(off, nb).mean();
    }
    return D;
  };
  const vpc::MatX damped = damped_by([&](vpc::Index a) { return a == 0 ? f0 : f1; });
  const vpc::MatX by_mean_share = damped_by([&](vpc::Index) { return 0.5 * (f0 + f1); });
  const vpc::MatX I = vpc::MatX::Identity(n, n);

  view.reset(x0, true, mu_rel);  // no damping by default
  const vpc::MatX P0 = preconditioner(view, x0);
  EXPECT_LE((P0.transpose() * regularised * P0 - I).norm(), 1e-8 * static_cast<double>(n));

  view.reset(x0, true, mu_rel, kappa);
  const vpc::MatX P = preconditioner(view, x0);
  EXPECT_LE((P.transpose() * damped * P - I).norm(), 1e-8 * static_cast<double>(n));
  EXPECT_GT((P0.transpose() * damped * P0 - I).norm(), 1e-2);       // the damping changed P
  EXPECT_GT((P.transpose() * by_mean_share * P - I).norm(), 1e-3);  // and by each arm's share
  // The damped P keeps the arms' blocks apart: x of arm a moves only with u of arm a.
  EXPECT_EQ(P.block(0, n / 2, n / 2, n / 2).norm(), 0.0);
  EXPECT_EQ(P.block(n / 2, 0, n / 2, n / 2).norm(), 0.0);
}

TEST(SolverView, GuardIsAnUpperBoundOfEveryRowLeftOutAndInactiveWhereTheyWereLeftOut) {
  TwoArmsAtRest s;
  vpc::detail::SolverView view(s.problem);
  const vpc::VecX x0 = some_plan(s.problem);
  view.reset(x0, true, 1e-5);
  const double margin = 0.5;
  view.select_near_active(x0, margin);
  ASSERT_TRUE(view.has_guard());
  // At the point of selection the guard is at most margin / 2 above rows all below -margin.
  EXPECT_LT(view.guard_value(x0), -margin / 2);
  // Along a ray of growing plans the guard stays above the largest row it aggregates.
  vpc::VpcProblem& p = s.problem;
  for (double t : {0.0, 0.5, 1.0, 2.0, 4.0}) {
    vpc::VecX x = x0 * (1.0 + t);
    for (vpc::Index i = 0; i < x.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      x(i) = std::min(std::max(x(i), 1.5 * p.lower_bounds()[k]), 1.5 * p.upper_bounds()[k]);
    }
    const double guard = view.guard_value(x);
    p.evaluate(x, false);
    double largest = -std::numeric_limits<double>::infinity();
    for (vpc::Index r = 0; r < p.rows(); ++r) {
      if (view.guarded(r)) largest = std::max(largest, p.row(r).scale * p.constraint_values()(r));
    }
    EXPECT_GE(guard, largest) << "t = " << t;
    EXPECT_LE(guard, largest + margin / 2 + 1e-12) << "t = " << t;
  }
}

}  // namespace

namespace {

// A plan at `fraction` of every input's bound (alternating signs).
vpc::VecX plan_at(const vpc::VpcProblem& p, double fraction) {
  vpc::VecX x(p.variables());
  for (vpc::Index i = 0; i < x.size(); ++i) {
    x(i) = (i % 2 == 0 ? fraction : -fraction) * p.upper_bounds()[static_cast<std::size_t>(i)];
  }
  return x;
}

}  // namespace

// The box rows are left out only when asked, in two groups (the first inputs', the later
// inputs'), each only while every input of it is farther than the margin from both its bounds; a
// point that then crosses the box is caught, and the bound rows near it join the selection.
TEST(SolverView, BoxRowsAreLeftOutOnlyFarFromTheBoxAndACrossingIsCaught) {
  TwoArmsAtRest s;
  vpc::detail::SolverView view(s.problem);
  const vpc::Index n = view.variables();
  const double margin = 0.5;
  const vpc::VecX far = plan_at(s.problem, 0.2);  // scaled values -0.8 and -1.2 per input
  view.reset(far, true, 1e-5);
  view.select_near_active(far, margin, false);
  EXPECT_FALSE(view.box_left_out());
  const vpc::Index with_box = view.rows();
  view.select_near_active(far, margin, true);
  EXPECT_TRUE(view.box_left_out());
  EXPECT_EQ(view.rows(), with_box - 2 * n);
  EXPECT_EQ(view.box_rows_left_out(), 2 * n);
  // A first input within the margin of its bound: the first inputs' rows stay, every one of them,
  // and the later inputs' rows are still left out.
  vpc::Index first = 0;  // first inputs of all arms
  for (vpc::Index a = 0; a < s.problem.arms(); ++a) first += s.problem.task(a).model.dof();
  vpc::VecX near = far;
  near(3) = 0.6 * s.problem.upper_bounds()[3];
  view.select_near_active(near, margin, true);
  EXPECT_FALSE(view.box_left_out());
  EXPECT_EQ(view.box_rows_left_out(), 2 * (n - first));
  EXPECT_EQ(view.rows(), with_box - 2 * (n - first));
  // A later input (arm 2's third step) within the margin: the later inputs' rows stay.
  const vpc::Index later = s.problem.x_offset(1) + 2 * s.problem.task(1).model.dof() + 1;
  near = far;
  near(later) = -0.7 * s.problem.upper_bounds()[static_cast<std::size_t>(later)];
  view.select_near_active(near, margin, true);
  EXPECT_EQ(view.box_rows_left_out(), 2 * first);
  // Both groups near: every box row stays.
  near(3) = 0.6 * s.problem.upper_bounds()[3];
  view.select_near_active(near, margin, true);
  EXPECT_EQ(view.box_rows_left_out(), 0);
  EXPECT_EQ(view.rows(), with_box);
  // Left out, a point beyond one bound is a violated dropped row, and that bound's row joins.
  view.select_near_active(far, margin, true);
  ASSERT_TRUE(view.box_left_out());
  EXPECT_FALSE(view.dropped_violated(far, 1e-6));
  vpc::VecX crossed = far;
  crossed(5) = s.problem.upper_bounds()[5] + 1e-3;
  EXPECT_TRUE(view.dropped_violated(crossed, 1e-6));
  EXPECT_EQ(view.add_near_active(crossed, margin), 1);
  EXPECT_FALSE(view.box_left_out());
  EXPECT_EQ(view.rows(), with_box - 2 * n + 1);
  EXPECT_FALSE(view.dropped_violated(crossed, 1e-6));  // that row is no longer dropped
}

namespace {

// The arm each row constrains alone, -1 for an arm-arm distance row.
vpc::Index owner(const vpc::VpcProblem& p, vpc::Index r) {
  const vpc::RowInfo& info = p.row(r);
  if (info.kind != vpc::RowKind::Distance) return info.arm;
  const vpc::DistancePair& pair = p.distance_set().pair(info.index);
  return pair.kind == vpc::DistancePairKind::ArmArm ? -1 : pair.arm_a;
}

}  // namespace

// Restricted to one arm, the view's variables are that arm's preconditioned inputs, its objective
// is that arm's share of the cost, its rows are that arm's rows of the selection, its box rows
// and a guard for its own rows left out; the other arm's inputs stay at x0. Values and gradients
// against central differences.
TEST(SolverView, OneArmsBlockHasItsInputsItsShareAndItsRowsAndMatchesFiniteDifferences) {
  TwoArmsAtRest s;
  vpc::VpcProblem& p = s.problem;
  vpc::detail::SolverView view(p);
  const vpc::VecX x0 = some_plan(p);
  view.reset(x0, true, 1e-5);
  view.select_near_active(x0, 0.5);
  for (vpc::Index a = 0; a < 2; ++a) {
    SCOPED_TRACE("arm " + std::to_string(a));
    view.set_block(a);
    const vpc::Index nb = view.block_variables(), off = p.x_offset(a);
    ASSERT_EQ(nb, 35);
    vpc::Index kept = 0;
    bool guarded = false;
    for (vpc::Index r = 0; r < p.rows(); ++r) {
      if (owner(p, r) != a) continue;
      if (view.selected(r)) ++kept;
      if (view.guarded(r)) guarded = true;
    }
    ASSERT_TRUE(guarded);
    EXPECT_EQ(view.rows(), kept + 2 * nb + 1);
    std::vector<double> u(static_cast<std::size_t>(nb));
    for (vpc::Index i = 0; i < nb; ++i)
      u[static_cast<std::size_t>(i)] = 0.02 * std::cos(1.3 * static_cast<double>(i + a));
    vpc::VecX x(p.variables());
    view.to_x(u.data(), x);
    EXPECT_EQ((x - x0).head(off).norm() + (x - x0).tail(70 - off - nb).norm(), 0.0);
    EXPECT_GT((x - x0).segment(off, nb).norm(), 0.0);
    p.evaluate(x, false);
    EXPECT_DOUBLE_EQ(view.objective(u.data(), nullptr), p.arm_cost(a));
    const GradientErrors e = gradient_errors(view, u);
    // P_aa is large along the weakly determined directions (values in the thousands here), so
    // the truncation error of the differences is a few 1e-6 of the largest value.
    EXPECT_GT(e.objective_scale, 0.0);
    EXPECT_LE(e.rows, 1e-5 * std::max(1.0, e.rows_scale));
    EXPECT_LE(e.objective, 1e-5 * std::max(1.0, e.objective_scale));
  }
  // Lifted, the view is the whole problem again; the arms are apart: no coupling row near active.
  view.set_block(-1);
  EXPECT_EQ(view.block_variables(), 70);
  EXPECT_FALSE(view.coupling_selected());
  EXPECT_FALSE(view.coupling_violated(x0, 1e-6));
}

TEST(SolverView, ARestrictionToAnArmOutOfRangeOrWithoutPreconditioningIsRefused) {
  TwoArmsAtRest s;
  vpc::detail::SolverView view(s.problem);
  const vpc::VecX x0 = some_plan(s.problem);
  view.reset(x0, false, 1e-5);
  EXPECT_THROW(view.set_block(0), vpc::InvalidArgument);
  view.reset(x0, true, 1e-5);
  EXPECT_THROW(view.set_block(2), vpc::InvalidArgument);
  EXPECT_THROW(view.set_block(-2), vpc::InvalidArgument);
  view.set_block(1);
  EXPECT_EQ(view.block(), 1);
}
