// Shared set-up of the tests of the solver's view of the problem (solver/working_set.hpp,
// solver/preconditioner.hpp, solver/solver_view.hpp): the two PR2 arms of section 5.2 at q = 0
// with the paper's point obstacle, features a little off their goal, and a plan inside the box.
#pragma once

#include <cmath>
#include <vector>

#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/preconditioner.hpp>
#include <vpc/solver/solver_view.hpp>
#include <vpc/solver/working_set.hpp>

#include "support/pr2_setup.hpp"

namespace vpc::test {

/// The two arms at rest, with their working set, preconditioner and view.
struct TwoArmsAtRest {
  VpcProblem problem;
  detail::WorkingSet ws;
  detail::Preconditioner pre;
  detail::SolverView view;

  static VpcProblem make(const VpcOptions& options) {
    return VpcProblem(TwoPr2Arms().tasks,
                      {Obstacle::sphere(Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")}, options);
  }
  explicit TwoArmsAtRest(const VpcOptions& options = section5_options())
      : problem(make(options)), ws(problem), pre(problem.variables()), view(problem, ws) {
    std::vector<VecX> q, s, z;
    for (Index a = 0; a < 2; ++a) {
      const ArmTask& t = problem.task(a);
      q.push_back(VecX::Zero(7));
      // Features of a camera a little off the goal: s* shifted, inside the image.
      s.push_back(t.s_star + VecX::Constant(t.s_star.size(), 0.05 * static_cast<double>(a + 1)));
      z.push_back(t.z_star);
    }
    problem.set_state(q, s, z, 0.0);
  }
  /// The view from x0, preconditioned (mu_rel, damping) or not, over every arm (-1) or one.
  void reset(const VecX& x0, bool precondition, Index arm = -1, double damping = 0.0) {
    const MatX* P = precondition ? &pre.compute(problem, x0, 1e-5, damping) : nullptr;
    view.reset(x0, P, arm);
  }
  /// The working set at x (screening margin, box rows left out or not).
  void select(const VecX& x, double margin, bool leave_box = false) {
    ws.select_near_active(problem.evaluate(x, false), x, margin, leave_box);
  }
};

/// A plan of moderate velocities inside the box: later inputs 0.5 rad/s, first 0.1 rad/s.
inline VecX some_plan(const VpcProblem& p) {
  VecX x(p.variables());
  for (Index i = 0; i < x.size(); ++i) {
    const double b = p.upper_bounds()[static_cast<std::size_t>(i)];
    x(i) = 0.5 * b * std::sin(0.7 * static_cast<double>(i) + 0.3);
  }
  return x;
}

/// A plan at `fraction` of every input's bound (alternating signs).
inline VecX plan_at(const VpcProblem& p, double fraction) {
  VecX x(p.variables());
  for (Index i = 0; i < x.size(); ++i) {
    x(i) = (i % 2 == 0 ? fraction : -fraction) * p.upper_bounds()[static_cast<std::size_t>(i)];
  }
  return x;
}

}  // namespace vpc::test
