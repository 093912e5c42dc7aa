// The NLopt adapter maps every outcome to a status and never throws (small problems with known
// answers).
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/solver/nlopt_solver.hpp>

namespace {

constexpr double kBudget = 10.0;  // seconds: no run here comes near it

// min (x0 - 1)^2 + (x1 - 2)^2  s.t.  x0 + x1 - 2 <= 0: optimum (0.5, 1.5).
struct Quadratic {
  bool throw_in_objective = false;
  bool nan_in_constraint = false;
  vpc::Index rows() const { return 1; }
  double objective(const double* x, double* g) {
    if (throw_in_objective) throw std::runtime_error("poisoned objective");
    if (g != nullptr) {
      g[0] = 2 * (x[0] - 1);
      g[1] = 2 * (x[1] - 2);
    }
    return (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2);
  }
  void constraints(const double* x, double* c, double* g) {
    c[0] = nan_in_constraint ? std::nan("") : x[0] + x[1] - 2;
    if (g != nullptr) g[0] = g[1] = 1;
  }
};

TEST(NloptSolver, SolvesAConstrainedQuadratic) {
  vpc::NloptSolver solver(2, 1, vpc::SolverOptions{});
  Quadratic p;
  std::vector<double> x{0, 0};
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10}, kBudget);
  EXPECT_EQ(out.status, vpc::SolverStatus::Converged) << out.nlopt_code;
  EXPECT_NEAR(x[0], 0.5, 1e-6);
  EXPECT_NEAR(x[1], 1.5, 1e-6);
  EXPECT_GT(out.evaluations, 0);
}

TEST(NloptSolver, CallbackExceptionIsAStatus) {
  vpc::NloptSolver solver(2, 1, vpc::SolverOptions{});
  Quadratic p;
  p.throw_in_objective = true;
  std::vector<double> x{0, 0};
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10}, kBudget);
  EXPECT_EQ(out.status, vpc::SolverStatus::CallbackError);
  EXPECT_EQ(out.message, "poisoned objective");
}

TEST(NloptSolver, NonFiniteConstraintIsAStatus) {
  vpc::NloptSolver solver(2, 1, vpc::SolverOptions{});
  Quadratic p;
  p.nan_in_constraint = true;
  std::vector<double> x{0, 0};
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10}, kBudget);
  EXPECT_EQ(out.status, vpc::SolverStatus::CallbackError);
  EXPECT_NE(out.message.find("non-finite"), std::string::npos) << out.message;
}

TEST(NloptSolver, EvaluationCapAndReversedBounds) {
  vpc::SolverOptions o;
  o.max_evaluations = 1;
  vpc::NloptSolver solver(2, 1, o);
  Quadratic p;
  std::vector<double> x{0, 0};
  EXPECT_EQ(solver.solve(p, x, {-10, -10}, {10, 10}, kBudget).status,
            vpc::SolverStatus::MaxEvaluations);
  vpc::NloptSolver solver2(2, 1, vpc::SolverOptions{});
  std::vector<double> y{0, 0};
  EXPECT_EQ(solver2.solve(p, y, {1, 1}, {-1, -1}, kBudget).status,
            vpc::SolverStatus::InvalidArguments);
}

// A problem given by two functions, for the faults that need their own objective or constraints.
template <class F, class C>
struct Functions {
  F f;
  C c;
  vpc::Index m;
  vpc::Index rows() const { return m; }
  double objective(const double* x, double* g) { return f(x, g); }
  void constraints(const double* x, double* r, double* g) { c(x, r, g); }
};
template <class F, class C>
Functions<F, C> functions(F f, C c, vpc::Index m) {
  return {f, c, m};
}

// A gradient that points uphill (a poisoned derivative): every line search fails, the run ends at
// the evaluation cap with a finite point, and nothing claims convergence.
TEST(NloptSolver, UphillGradientEndsAtTheCapWithAFinitePoint) {
  vpc::SolverOptions o;
  o.max_evaluations = 50;
  vpc::NloptSolver solver(2, 1, o);
  auto p = functions(
      [](const double* x, double* g) {
        if (g != nullptr) {
          g[0] = -2 * (x[0] - 1);
          g[1] = -2 * (x[1] - 2);
        }
        return (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2);
      },
      [](const double* x, double* r, double* g) {
        r[0] = x[0] + x[1] - 2;
        if (g != nullptr) g[0] = g[1] = 1;
      },
      1);
  std::vector<double> x{0, 0};
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10}, kBudget);
  EXPECT_EQ(out.status, vpc::SolverStatus::MaxEvaluations) << out.nlopt_code;
  EXPECT_EQ(out.evaluations, 50);
  EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
}

// x0 <= -1 and x0 >= 1: the linearised constraints cannot hold together. SLSQP relaxes them, its
// subproblem becomes singular, and NLopt says roundoff limited.
TEST(NloptSolver, IncompatibleConstraintsAreRoundoffLimited) {
  vpc::NloptSolver solver(2, 2, vpc::SolverOptions{});
  auto p = functions(
      [](const double* x, double* g) {
        if (g != nullptr) {
          g[0] = 2 * x[0];
          g[1] = 2 * x[1];
        }
        return x[0] * x[0] + x[1] * x[1];
      },
      [](const double* x, double* r, double* g) {
        r[0] = x[0] + 1;
        r[1] = 1 - x[0];
        if (g != nullptr) {
          g[0] = 1;
          g[1] = 0;
          g[2] = -1;
          g[3] = 0;
        }
      },
      2);
  std::vector<double> x{0, 0};
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10}, kBudget);
  EXPECT_EQ(out.status, vpc::SolverStatus::RoundoffLimited) << out.nlopt_code;
  EXPECT_TRUE(std::isfinite(x[0]) && std::isfinite(x[1]));
}

// A run with no time left returns at once, its point untouched: the caller's deadline is past.
TEST(NloptSolver, NoTimeLeftIsMaxTimeWithoutAnEvaluation) {
  Quadratic p;
  vpc::NloptSolver solver(2, 1, vpc::SolverOptions{});
  std::vector<double> x = {3, 4};
  for (const double budget : {0.0, -1.0}) {
    const auto out = solver.solve(p, x, {-10, -10}, {10, 10}, budget);
    EXPECT_EQ(out.status, vpc::SolverStatus::MaxTime);
    EXPECT_EQ(out.evaluations, 0);
    EXPECT_EQ(x, (std::vector<double>{3, 4}));
  }
}

// A clock of the test's own: it stands still but where a problem advances it.
struct TestClock {
  double now = 0.0;
  vpc::StepClock clock() {
    return [this] { return now; };
  }
};

// Quadratic whose every evaluation takes `pause` seconds on a test clock (an expensive iteration).
struct SlowQuadratic : Quadratic {
  TestClock* clock = nullptr;
  double pause = 2e-3;
  double objective(const double* x, double* g) {
    clock->now += pause;
    return Quadratic::objective(x, g);
  }
};

// A run reads the time on its deadline's clock, before each evaluation: with 2 ms per evaluation
// and 5 ms to its deadline, it evaluates at 0, 2 and 4 ms and stops before the evaluation at 6 ms,
// with MaxTime and the best point so far, on any machine. The longest time between two
// evaluations is the iteration the next runs keep back: given that iteration + 1 ms, NLopt gets
// 1 ms and stops after the first evaluation. A budget shorter than that iteration does not start,
// however many runs skip it (IterationEstimate). A run measures it again, and of two
// measurements the lower is the estimate.
TEST(NloptSolver, ARunStopsAtItsClocksDeadlineAndKeepsTheLastRunsLongestIterationBack) {
  TestClock t;
  const vpc::StepClock clock = t.clock();
  SlowQuadratic p;
  p.clock = &t;
  vpc::NloptSolver solver(2, 1, vpc::SolverOptions{});
  EXPECT_EQ(solver.iteration_s(), 0.0);
  std::vector<double> x = {0, 0};
  const auto first =
      solver.solve(p, x, {-10, -10}, {10, 10}, vpc::Deadline{&clock, 5e-3, &clock}, 100);
  EXPECT_EQ(first.status, vpc::SolverStatus::MaxTime);
  EXPECT_EQ(first.evaluations, 3);
  EXPECT_NEAR(first.time_s, 6e-3, 1e-12);  // the clock's time when the run stopped
  EXPECT_LE(x[0] + x[1], 2.0 + 1e-9);      // a point it evaluated, feasible
  const double iteration = solver.iteration_s();
  EXPECT_NEAR(iteration, 2e-3, 1e-12);
  x = {0, 0};
  const auto second =
      solver.solve(p, x, {-10, -10}, {10, 10}, vpc::Deadline{&clock, t.now + 3e-3, &clock}, 100);
  EXPECT_EQ(second.status, vpc::SolverStatus::MaxTime);
  EXPECT_EQ(second.evaluations, 1);
  for (int i = 0; i < 3; ++i) {
    const auto skipped =
        solver.solve(p, x, {-10, -10}, {10, 10}, vpc::Deadline{&clock, t.now + 1e-3, &clock}, 100);
    EXPECT_EQ(skipped.status, vpc::SolverStatus::MaxTime);
    EXPECT_EQ(skipped.evaluations, 0);
  }
  EXPECT_EQ(solver.iteration_s(), iteration);
  EXPECT_TRUE(solver.fits(solver.iteration_s(), 1));  // a caller's check before a run
  EXPECT_FALSE(solver.fits(0.5 * solver.iteration_s(), 1));
  p.pause = 1e-4;
  x = {0, 0};
  const auto third =
      solver.solve(p, x, {-10, -10}, {10, 10}, vpc::Deadline{&clock, t.now + kBudget, &clock}, 100);
  ASSERT_EQ(third.status, vpc::SolverStatus::Converged);
  EXPECT_NEAR(solver.iteration_s(), 1e-4, 1e-12);  // the lower of the two measured
}

// The evaluation cap of a run is the lower of its argument and SolverOptions::max_evaluations; a
// cap below one returns at once with MaxEvaluations, the point untouched. A run stopped by it
// ends at the same point whatever the clock says.
TEST(NloptSolver, AnEvaluationCapStopsARunAtTheSamePointOnAnyClock) {
  Quadratic p;
  vpc::SolverOptions o;
  o.max_evaluations = 2;
  vpc::NloptSolver solver(2, 1, o);
  std::vector<double> x = {3, 4};
  const auto none = solver.solve(p, x, {-10, -10}, {10, 10}, vpc::Deadline{}.in(kBudget), 0);
  EXPECT_EQ(none.status, vpc::SolverStatus::MaxEvaluations);
  EXPECT_EQ(none.evaluations, 0);
  EXPECT_EQ(x, (std::vector<double>{3, 4}));
  const auto capped = solver.solve(p, x, {-10, -10}, {10, 10}, vpc::Deadline{}.in(kBudget), 50);
  EXPECT_EQ(capped.status, vpc::SolverStatus::MaxEvaluations);
  EXPECT_EQ(capped.evaluations, 2);
  TestClock t;
  const vpc::StepClock clock = t.clock();
  vpc::NloptSolver other(2, 1, o);
  std::vector<double> y = {3, 4};
  const auto again = other.solve(p, y, {-10, -10}, {10, 10}, vpc::Deadline{&clock, kBudget}, 50);
  EXPECT_EQ(again.evaluations, 2);
  EXPECT_EQ(x, y);
}

// Quadratic's row repeated `k` times: the same problem, with more rows.
struct RepeatedRows : Quadratic {
  int k = 1;
  vpc::Index rows() const { return k; }
  void constraints(const double* x, double* c, double* g) {
    for (int r = 0; r < k; ++r)
      Quadratic::constraints(x, c + r, g == nullptr ? nullptr : g + 2 * r);
  }
};

// The iteration kept back grows with the rows of SLSQP's least-squares subproblem (the rows and
// the 2n bound rows), never shrinks below the measured one; an iteration assumed before the
// first run counts like a measured one (so that run keeps it back too) and is ignored once one
// is measured; a run a caller does not start leaves the only measurement as it is.
TEST(NloptSolver, TheIterationKeptBackGrowsWithTheRowsAndAnAssumedOneCountsBeforeTheFirstRun) {
  vpc::NloptSolver solver(2, 16, vpc::SolverOptions{});
  solver.assume_iteration(1e-3, 1);  // n = 2: 1 + 4 rows in the subproblem
  EXPECT_EQ(solver.iteration_s(), 1e-3);
  EXPECT_DOUBLE_EQ(solver.iteration_s(1), 1e-3);
  EXPECT_DOUBLE_EQ(solver.iteration_s(0), 1e-3);
  EXPECT_DOUBLE_EQ(solver.iteration_s(6), 2e-3);  // 6 + 4 rows
  EXPECT_TRUE(solver.fits(1.5e-3, 1));
  EXPECT_FALSE(solver.fits(1.5e-3, 6));
  RepeatedRows p;
  p.k = 6;
  std::vector<double> x = {0, 0};
  const auto skipped = solver.solve(p, x, {-10, -10}, {10, 10}, 1.5e-3);  // 1 row would start
  EXPECT_EQ(skipped.status, vpc::SolverStatus::MaxTime);
  EXPECT_EQ(skipped.evaluations, 0);
  TestClock t;
  const vpc::StepClock clock = t.clock();
  SlowQuadratic timed;  // 1 ms per evaluation on the test clock, 6 rows as p
  timed.clock = &t;
  timed.pause = 1e-3;
  struct Timed6 : RepeatedRows {
    SlowQuadratic* q = nullptr;
    double objective(const double* x, double* g) { return q->objective(x, g); }
  } run6;
  run6.k = 6;
  run6.q = &timed;
  const auto run =
      solver.solve(run6, x, {-10, -10}, {10, 10}, vpc::Deadline{&clock, kBudget, &clock}, 60);
  ASSERT_EQ(run.status, vpc::SolverStatus::Converged) << run.nlopt_code;
  EXPECT_NEAR(x[0], 0.5, 1e-6);
  const double measured = solver.iteration_s();
  EXPECT_NEAR(measured, 1e-3, 1e-12);
  solver.assume_iteration(1.0, 1);
  EXPECT_EQ(solver.iteration_s(), measured);
  EXPECT_DOUBLE_EQ(solver.iteration_s(6), measured);  // measured with 6 rows
  EXPECT_DOUBLE_EQ(solver.iteration_s(16), measured * 20.0 / 10.0);
  solver.skip();  // a caller's run that did not start: a measured estimate stays
  EXPECT_DOUBLE_EQ(solver.iteration_s(), measured);
}

TEST(NloptSolver, BadOptionsThrowAtConstruction) {
  vpc::SolverOptions o;
  o.max_evaluations = 0;
  EXPECT_THROW(vpc::NloptSolver(2, 1, o), vpc::InvalidArgument);
  EXPECT_THROW(vpc::NloptSolver(0, 1, vpc::SolverOptions{}), vpc::InvalidArgument);
}

}  // namespace
