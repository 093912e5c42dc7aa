// The problem as the solver sees it (solver/solver_view.hpp, solver/preconditioner.hpp):
// preconditioned variables, the rows of a working set with one guard row, over every arm or one
// arm alone. Values and gradients against central finite differences, and P's whitening.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/solver_view_setup.hpp"

namespace {

using vpc::test::some_plan;
using vpc::test::TwoArmsAtRest;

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

// A point u away from 0 (x away from x0), so that P and the KS weights both matter.
std::vector<double> some_u(vpc::Index n, vpc::Index shift = 0) {
  std::vector<double> u(static_cast<std::size_t>(n));
  for (vpc::Index i = 0; i < n; ++i) {
    u[static_cast<std::size_t>(i)] = 0.02 * std::cos(1.3 * static_cast<double>(i + shift));
  }
  return u;
}

TEST(SolverView, GuardRowAndWorkingSetMatchFiniteDifferencesInPreconditionedVariables) {
  for (const int nc : {0, 2}) {
    SCOPED_TRACE("Nc " + std::to_string(nc));
    vpc::VpcOptions o;
    o.control_horizon = nc;
    TwoArmsAtRest s(o);
    const vpc::VecX x0 = some_plan(s.problem);
    s.reset(x0, true);
    s.select(x0, 0.5);
    ASSERT_TRUE(s.ws.has_guard());
    // Rows were left out, and one guard row stands for them.
    ASSERT_LT(s.view.rows(), s.problem.rows() + 2 * s.problem.variables());
    const GradientErrors e = gradient_errors(s.view, some_u(s.view.variables()));
    EXPECT_LE(e.rows, 1e-6 * std::max(1.0, e.rows_scale));
    EXPECT_LE(e.objective, 1e-6 * std::max(1.0, e.objective_scale));
    EXPECT_LE(e.last, 1e-6 * std::max(1.0, e.last_scale));  // the guard row is the last
  }
}

// Without preconditioning u = x, the solver gets the box as bounds (no box row), and the
// values and gradients are the problem's own.
TEST(SolverView, UnpreconditionedItIsTheProblemWithTheBoxAsBounds) {
  TwoArmsAtRest s;
  const vpc::VecX x0 = some_plan(s.problem);
  s.reset(x0, false);
  s.ws.select_all();
  EXPECT_EQ(s.view.rows(), s.problem.rows());
  std::vector<double> u(x0.data(), x0.data() + x0.size());
  vpc::VecX x(x0.size());
  s.view.to_x(u.data(), x);
  EXPECT_EQ(x, x0);
  EXPECT_EQ(s.view.objective(u.data(), nullptr), s.problem.evaluate(x0, false).cost);
  const GradientErrors e = gradient_errors(s.view, u);
  EXPECT_LE(e.rows, 1e-6 * std::max(1.0, e.rows_scale));
  EXPECT_LE(e.objective, 1e-6 * std::max(1.0, e.objective_scale));
}

// P = L^-T whitens the Gauss-Newton Hessian regularised by mu_rel mean(diag H) and damped, arm by
// arm, by kappa f_a mean(diag H_aa), f_a the arm's cost share at x0: P^T (H + D) P = I.
TEST(Preconditioner, WhitensTheGaussNewtonHessianDampedByEachArmsCostShare) {
  TwoArmsAtRest s;
  vpc::VpcProblem& p = s.problem;
  const vpc::VecX x0 = some_plan(p);
  const double mu_rel = 1e-5, kappa = 0.5;
  vpc::MatX H;
  p.gauss_newton_hessian(x0, H);
  const vpc::Index n = p.variables();
  vpc::MatX regularised = H;
  regularised.diagonal().array() += mu_rel * H.diagonal().mean();
  const double f0 = p.evaluate(x0, false).arm_cost(0), f1 = p.evaluate(x0, false).arm_cost(1);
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
  const vpc::MatX P0 = s.pre.compute(p, x0, mu_rel, 0.0);
  EXPECT_LE((P0.transpose() * regularised * P0 - I).norm(), 1e-8 * static_cast<double>(n));
  const vpc::MatX P = s.pre.compute(p, x0, mu_rel, kappa);
  EXPECT_LE((P.transpose() * damped * P - I).norm(), 1e-8 * static_cast<double>(n));
  EXPECT_GT((P0.transpose() * damped * P0 - I).norm(), 1e-2);       // the damping changed P
  EXPECT_GT((P.transpose() * by_mean_share * P - I).norm(), 1e-3);  // and by each arm's share
  // The damped P keeps the arms' blocks apart: x of arm a moves only with u of arm a.
  EXPECT_EQ(P.block(0, n / 2, n / 2, n / 2).norm(), 0.0);
  EXPECT_EQ(P.block(n / 2, 0, n / 2, n / 2).norm(), 0.0);
  // The view moves x by P u from x0.
  s.view.reset(x0, &P, -1);
  std::vector<double> u(static_cast<std::size_t>(n), 0.0);
  vpc::VecX x(n);
  u[3] = 1.0;
  s.view.to_x(u.data(), x);
  EXPECT_LE((x - x0 - P.col(3)).norm(), 1e-15 * P.col(3).norm());
}

// Restricted to one arm, the view's variables are that arm's preconditioned inputs, its objective
// is that arm's share of the cost, its rows are that arm's rows of the selection, its box rows
// and a guard for its own rows left out; the other arm's inputs stay at x0. Values and gradients
// against central differences.
TEST(SolverView, OneArmsBlockHasItsInputsItsShareAndItsRowsAndMatchesFiniteDifferences) {
  TwoArmsAtRest s;
  vpc::VpcProblem& p = s.problem;
  const vpc::VecX x0 = some_plan(p);
  const vpc::MatX& P = s.pre.compute(p, x0, 1e-5, 0.0);
  s.view.reset(x0, &P, -1);
  s.select(x0, 0.5);
  EXPECT_FALSE(s.ws.coupling_selected());  // the arms are apart
  for (vpc::Index a = 0; a < 2; ++a) {
    SCOPED_TRACE("arm " + std::to_string(a));
    s.view.reset(x0, &P, a);
    const vpc::Index nb = s.view.variables(), off = p.x_offset(a);
    ASSERT_EQ(nb, 35);
    vpc::Index kept = 0;
    bool guarded = false;
    for (vpc::Index r = 0; r < p.rows(); ++r) {
      if (p.row(r).arm != a) continue;
      if (s.ws.selected(r)) ++kept;
      if (s.ws.guarded(r)) guarded = true;
    }
    ASSERT_TRUE(guarded);
    EXPECT_EQ(s.view.rows(), kept + 2 * nb + 1);
    const std::vector<double> u = some_u(nb, a);
    vpc::VecX x(p.variables());
    s.view.to_x(u.data(), x);
    EXPECT_EQ((x - x0).head(off).norm() + (x - x0).tail(70 - off - nb).norm(), 0.0);
    EXPECT_GT((x - x0).segment(off, nb).norm(), 0.0);
    EXPECT_DOUBLE_EQ(s.view.objective(u.data(), nullptr), p.evaluate(x, false).arm_cost(a));
    const GradientErrors e = gradient_errors(s.view, u);
    // P_aa is large along the weakly determined directions (values in the thousands here), so
    // the truncation error of the differences is a few 1e-6 of the largest value.
    EXPECT_GT(e.objective_scale, 0.0);
    EXPECT_LE(e.rows, 1e-5 * std::max(1.0, e.rows_scale));
    EXPECT_LE(e.objective, 1e-5 * std::max(1.0, e.objective_scale));
  }
  // Lifted, the view is the whole problem again.
  s.view.reset(x0, &P, -1);
  EXPECT_EQ(s.view.variables(), 70);
}

// A restriction to an arm that does not exist is refused, naming the range.
TEST(SolverView, ARestrictionToAnArmOutOfRangeIsRefused) {
  TwoArmsAtRest s;
  const vpc::VecX x0 = some_plan(s.problem);
  for (const vpc::Index bad : {vpc::Index(2), vpc::Index(-2)}) {
    try {
      s.view.reset(x0, nullptr, bad);
      ADD_FAILURE() << "arm " << bad << " accepted";
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("expected -1 (every arm) or 0 .. 1"), std::string::npos)
          << e.what();
    }
  }
  s.view.reset(x0, nullptr, 1);
  EXPECT_EQ(s.view.variables(), 35);
}

}  // namespace
