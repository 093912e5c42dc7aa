// The NLopt adapter maps every outcome to a status and never throws (small problems with known
// answers).
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/control/nlopt_solver.hpp>

namespace {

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
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10});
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
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10});
  EXPECT_EQ(out.status, vpc::SolverStatus::CallbackError);
  EXPECT_EQ(out.message, "poisoned objective");
}

TEST(NloptSolver, NonFiniteConstraintIsAStatus) {
  vpc::NloptSolver solver(2, 1, vpc::SolverOptions{});
  Quadratic p;
  p.nan_in_constraint = true;
  std::vector<double> x{0, 0};
  const auto out = solver.solve(p, x, {-10, -10}, {10, 10});
  EXPECT_EQ(out.status, vpc::SolverStatus::CallbackError);
  EXPECT_NE(out.message.find("non-finite"), std::string::npos) << out.message;
}

TEST(NloptSolver, EvaluationCapAndReversedBounds) {
  vpc::SolverOptions o;
  o.max_evaluations = 1;
  vpc::NloptSolver solver(2, 1, o);
  Quadratic p;
  std::vector<double> x{0, 0};
  EXPECT_EQ(solver.solve(p, x, {-10, -10}, {10, 10}).status, vpc::SolverStatus::MaxEvaluations);
  vpc::NloptSolver solver2(2, 1, vpc::SolverOptions{});
  std::vector<double> y{0, 0};
  EXPECT_EQ(solver2.solve(p, y, {1, 1}, {-1, -1}).status, vpc::SolverStatus::InvalidArguments);
}

TEST(NloptSolver, BadOptionsThrowAtConstruction) {
  vpc::SolverOptions o;
  o.max_time_s = 0;
  EXPECT_THROW(vpc::NloptSolver(2, 1, o), vpc::InvalidArgument);
  o = {};
  o.max_evaluations = 0;
  EXPECT_THROW(vpc::NloptSolver(2, 1, o), vpc::InvalidArgument);
  EXPECT_THROW(vpc::NloptSolver(0, 1, vpc::SolverOptions{}), vpc::InvalidArgument);
}

}  // namespace
