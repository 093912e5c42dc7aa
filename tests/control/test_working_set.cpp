// Row screening (solver/working_set.hpp): the guard row bounds every row it stands for, the box
// rows are left out only far from the box, and a crossing is caught.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "support/solver_view_setup.hpp"

namespace {

using vpc::test::plan_at;
using vpc::test::some_plan;
using vpc::test::TwoArmsAtRest;

TEST(WorkingSet, GuardIsAnUpperBoundOfEveryRowLeftOutAndInactiveWhereTheyWereLeftOut) {
  TwoArmsAtRest s;
  vpc::VpcProblem& p = s.problem;
  const vpc::VecX x0 = some_plan(p);
  s.reset(x0, true);
  const double margin = 0.5;
  s.select(x0, margin);
  ASSERT_TRUE(s.ws.has_guard());
  // At the point of selection the guard is at most margin / 2 above rows all below -margin.
  EXPECT_LT(s.ws.guard(p.evaluate(x0, false), nullptr), -margin / 2);
  // Along a ray of growing plans the guard stays above the largest row it aggregates.
  for (double t : {0.0, 0.5, 1.0, 2.0, 4.0}) {
    vpc::VecX x = x0 * (1.0 + t);
    for (vpc::Index i = 0; i < x.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      x(i) = std::min(std::max(x(i), 1.5 * p.lower_bounds()[k]), 1.5 * p.upper_bounds()[k]);
    }
    const vpc::Evaluation& e = p.evaluate(x, false);
    const double guard = s.ws.guard(e, nullptr);
    double largest = -std::numeric_limits<double>::infinity();
    for (vpc::Index r = 0; r < p.rows(); ++r) {
      if (s.ws.guarded(r)) largest = std::max(largest, p.row(r).scale * e.c(r));
    }
    EXPECT_GE(guard, largest) << "t = " << t;
    EXPECT_LE(guard, largest + margin / 2 + 1e-12) << "t = " << t;
  }
}

// The box rows are left out only when asked, in two groups (the first inputs', the later
// inputs'), each only while every input of it is farther than the margin from both its bounds; a
// point that then crosses the box is caught, and the bound rows near it join the selection.
TEST(WorkingSet, BoxRowsAreLeftOutOnlyFarFromTheBoxAndACrossingIsCaught) {
  TwoArmsAtRest s;
  vpc::VpcProblem& p = s.problem;
  const vpc::Index n = p.variables();
  const double margin = 0.5;
  const vpc::VecX far = plan_at(p, 0.2);  // scaled values -0.8 and -1.2 per input
  s.reset(far, true);
  s.select(far, margin, false);
  EXPECT_EQ(s.ws.box_rows_left_out(), 0);
  const vpc::Index with_box = s.ws.rows();
  s.select(far, margin, true);
  EXPECT_EQ(s.ws.rows(), with_box - 2 * n);
  EXPECT_EQ(s.ws.box_rows_left_out(), 2 * n);
  // A first input within the margin of its bound: the first inputs' rows stay, every one of them,
  // and the later inputs' rows are still left out.
  const vpc::Index first = 14;  // first inputs of both arms
  vpc::VecX near = far;
  near(3) = 0.6 * p.upper_bounds()[3];
  s.select(near, margin, true);
  EXPECT_EQ(s.ws.box_rows_left_out(), 2 * (n - first));
  EXPECT_EQ(s.ws.rows(), with_box - 2 * (n - first));
  // A later input (arm 2's third step) within the margin: the later inputs' rows stay.
  const vpc::Index later = p.x_offset(1) + 2 * 7 + 1;
  near = far;
  near(later) = -0.7 * p.upper_bounds()[static_cast<std::size_t>(later)];
  s.select(near, margin, true);
  EXPECT_EQ(s.ws.box_rows_left_out(), 2 * first);
  // Both groups near: every box row stays.
  near(3) = 0.6 * p.upper_bounds()[3];
  s.select(near, margin, true);
  EXPECT_EQ(s.ws.box_rows_left_out(), 0);
  EXPECT_EQ(s.ws.rows(), with_box);
  // Left out, a point beyond one bound is a violated dropped row, and that bound's row joins.
  s.select(far, margin, true);
  ASSERT_EQ(s.ws.box_rows_left_out(), 2 * n);
  EXPECT_FALSE(s.ws.dropped_violated(p.evaluate(far, false), far, 1e-6));
  vpc::VecX crossed = far;
  crossed(5) = p.upper_bounds()[5] + 1e-3;
  EXPECT_TRUE(s.ws.dropped_violated(p.evaluate(crossed, false), crossed, 1e-6));
  EXPECT_EQ(s.ws.add_near_active(p.evaluate(crossed, false), crossed, margin), 1);
  EXPECT_EQ(s.ws.rows(), with_box - 2 * n + 1);
  EXPECT_FALSE(s.ws.dropped_violated(p.evaluate(crossed, false), crossed, 1e-6));
}

// Joint-limit rows are linear, so one is kept only if some point of the box can make it
// active: at the zero plan, the row of step s is reachable iff c + T_s (0.2 + v (s - 1)) >= 0
// (the first input's bound, then the later ones', v = min(5, the joint's URDF velocity limit)),
// with or without move blocking. Unreachable rows are left out with no guard.
TEST(WorkingSet, AJointRowStaysExactlyWhenTheBoxCanReachIt) {
  for (const int nc : {0, 2}) {
    SCOPED_TRACE("Nc " + std::to_string(nc));
    vpc::VpcOptions o;
    o.control_horizon = nc;
    TwoArmsAtRest s(o);
    vpc::VpcProblem& p = s.problem;
    const vpc::VecX x = vpc::VecX::Zero(p.variables());
    s.reset(x, true);
    s.select(x, 0.5);
    const vpc::Evaluation& e = p.evaluate(x, false);
    int kept = 0, left_out = 0;
    for (vpc::Index r = 0; r < p.rows(); ++r) {
      const vpc::RowInfo& info = p.row(r);
      if (info.kind != vpc::RowKind::JointUpper && info.kind != vpc::RowKind::JointLower) continue;
      const double later = std::min(5.0, p.task(info.arm).model.velocity_limits()(info.index));
      const double reach = 0.05 * (0.2 + later * static_cast<double>(info.step - 1));
      const bool reachable = e.c(r) + reach >= 0.0;
      EXPECT_EQ(s.ws.selected(r), reachable) << p.row_label(r);
      EXPECT_FALSE(s.ws.guarded(r)) << p.row_label(r);
      (reachable ? kept : left_out) += 1;
    }
    EXPECT_GT(kept, 0);
    EXPECT_GT(left_out, 0);
  }
}

}  // namespace
