/// @file
/// @brief The NLopt adapter: one dense NLP, min f(x) s.t. c(x) <= 0 (one vector constraint) and
/// box bounds, solved by NLopt (LD_SLSQP by default) through its C interface.
///
/// This is the only header that includes NLopt (solver/solver_types.hpp holds the options, the
/// statuses and the outcome without it). It uses NLopt's C API, which reports every outcome
/// as a return code (the C++ wrapper of NLopt 2.7.1 throws after overwriting x); every code maps to
/// a SolverStatus, and exceptions thrown by the problem's callbacks are caught here, stop the
/// solver and come back as SolverStatus::CallbackError with their message.
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include <nlopt.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/solver/iteration_estimate.hpp>
#include <vpc/solver/solver_types.hpp>
#include <vpc/solver/step_clock.hpp>

namespace vpc {

/// NLopt's algorithm for a SolverAlgorithm.
VPC_INLINE nlopt_algorithm to_nlopt(SolverAlgorithm a);

/// @brief RAII owner of an nlopt_opt for problems of n variables and at most m rows.
///
/// The problem type provides
///   `Index rows() const`  (the rows of this run, <= m; may change between runs),
///   `double objective(const double* x, double* grad)`   (grad may be null), and
///   `void constraints(const double* x, double* c, double* grad)`  (grad: m x n row-major, may be
///   null).
/// Both may throw; the adapter catches, stops the run and reports SolverStatus::CallbackError.
/// State between runs: the NLopt object, and the iteration time measured by the runs
/// (iteration_s(), detail::IterationEstimate).
class NloptSolver {
 public:
  /// @throws vpc::InvalidArgument for n = 0, or options out of range.
  NloptSolver(unsigned n, unsigned m, const SolverOptions& options);
  ~NloptSolver() {
    if (opt_ != nullptr) nlopt_destroy(opt_);
  }
  NloptSolver(const NloptSolver&) = delete;
  NloptSolver& operator=(const NloptSolver&) = delete;

  unsigned variables() const { return n_; }
  unsigned rows() const { return m_; }
  /// One iteration's time, seconds, for the rows of the run that measured it last: see
  /// iteration_s(rows); 0 before any run has measured one and none was assumed.
  double iteration_s() const { return iteration_.seconds(); }
  /// @brief The time of one iteration of a run with `rows` rows, kept back from its budget
  /// (detail::IterationEstimate): the lower median of the last 8 runs' longest times between two
  /// evaluations (Deadline::work_now(): the thread's CPU time unless a caller gives a clock), each
  /// scaled up by the rows of SLSQP's least-squares subproblem (the rows and the 2n bound rows it
  /// keeps) where they are more; before any run, the assumed one (assume_iteration()).
  double iteration_s(unsigned rows) const { return iteration_.seconds(rows); }
  /// Whether one iteration of a run with `rows` rows fits in `seconds`.
  bool fits(double seconds, unsigned rows) const { return iteration_s(rows) <= seconds; }
  /// A run that does not start because its iteration does not fit (solve() with too short a
  /// budget, or a caller's fits() check): halves an assumed iteration, so that a guess too long
  /// for the time left delays the first run and never keeps it from starting.
  void skip() { iteration_.skip(); }
  /// @brief Before any run has measured an iteration: one of `seconds` with `rows` rows, the
  /// caller's estimate (from a smaller problem's solver, for instance), so that the first run
  /// keeps it back too. Does nothing once an iteration is known.
  void assume_iteration(double seconds, unsigned rows) { iteration_.assume(seconds, rows); }
  const SolverOptions& options() const { return options_; }

  /// @brief Runs the solver from x (overwritten with the returned point) within [lower, upper],
  /// within max_time_s seconds of std::chrono::steady_clock and options().max_evaluations
  /// evaluations: solve(problem, x, lower, upper, Deadline{}.in(max_time_s),
  /// options().max_evaluations).
  template <typename Problem>
  SolverOutcome solve(Problem& problem,
                      std::vector<double>& x,
                      const std::vector<double>& lower,
                      const std::vector<double>& upper,
                      double max_time_s) {
    return solve(problem, x, lower, upper, Deadline{}.in(max_time_s), options_.max_evaluations);
  }

  /// @brief Runs the solver from x (overwritten with the returned point: the best one NLopt
  /// found) within [lower, upper], until `deadline` on its clock and for at most
  /// `max_evaluations` objective evaluations (and options().max_evaluations). The run reads the
  /// time on the deadline's clock before each evaluation and stops before any evaluation that
  /// would start past the end of its budget, so a run ends past that end by at most one
  /// subproblem; its budget is the time left less iteration_s(rows) for the problem's rows, so a
  /// run ends past the deadline only where an iteration takes longer than that. A run stopped by
  /// the evaluation cap ends at the same point on any machine and under any load. Never throws:
  /// every outcome is a status; a time budget not longer than one iteration (or not > 0) returns
  /// x unchanged with MaxTime and no evaluation, and counts as a skip(); a cap < 1 returns x
  /// unchanged with MaxEvaluations.
  template <typename Problem>
  SolverOutcome solve(Problem& problem,
                      std::vector<double>& x,
                      const std::vector<double>& lower,
                      const std::vector<double>& upper,
                      const Deadline& deadline,
                      int max_evaluations) {
    SolverOutcome out;
    const unsigned m = static_cast<unsigned>(problem.rows());
    const int cap = std::min(max_evaluations, options_.max_evaluations);
    if (cap < 1) {
      out.status = SolverStatus::MaxEvaluations;
      out.nlopt_code = NLOPT_MAXEVAL_REACHED;
      return out;
    }
    const double start = deadline.now();
    const double budget = (deadline.at - start) - iteration_s(m);
    if (!(budget > 0)) {
      skip();
      out.status = SolverStatus::MaxTime;
      out.nlopt_code = NLOPT_MAXTIME_REACHED;
      return out;
    }
    Context<Problem> ctx;
    ctx.problem = &problem;
    ctx.solver = this;
    ctx.clock = deadline;
    ctx.end = start + budget;
    nlopt_result rc = configure(lower, upper, cap);
    if (rc > 0) rc = nlopt_set_min_objective(opt_, &Context<Problem>::objective, &ctx);
    if (rc > 0 && m > m_) rc = NLOPT_INVALID_ARGS;  // more rows than the solver was built for
    if (rc > 0 && m > 0) {
      rc = nlopt_add_inequality_mconstraint(opt_, m, &Context<Problem>::constraints, &ctx,
                                            tol_.data());
    }
    double f = HUGE_VAL;
    if (rc > 0) rc = nlopt_optimize(opt_, x.data(), &f);
    nlopt_remove_inequality_constraints(opt_);
    out.time_s = deadline.now() - start;
    out.nlopt_code = static_cast<int>(rc);
    out.f = f;
    out.evaluations = ctx.evaluations;
    if (ctx.evaluations >= 2) iteration_.measure(ctx.longest_gap_s, m);
    out.message = ctx.error;
    out.status =
        ctx.timed_out && ctx.error.empty() ? SolverStatus::MaxTime : map(rc, !ctx.error.empty());
    return out;
  }

 private:
  template <typename Problem>
  struct Context {
    Problem* problem = nullptr;
    NloptSolver* solver = nullptr;
    Deadline clock;    // the clock the run reads
    double end = 0.0;  // the clock's time at which the run's budget ends
    bool timed_out = false;
    int evaluations = 0;
    std::string error;
    double last = 0.0;           // the last evaluation's start, on Deadline::work_now()
    double longest_gap_s = 0.0;  // between two evaluations' starts

    void fail(const std::string& what) {
      if (error.empty()) error = what;
      nlopt_force_stop(solver->opt_);
    }
    static double objective(unsigned, const double* x, double* grad, void* data) {
      auto* self = static_cast<Context*>(data);
      const double now = self->clock.now();
      if (!(now < self->end)) {  // the budget is spent: stop before evaluating (NLopt keeps its
        self->timed_out = true;  // best point so far)
        nlopt_force_stop(self->solver->opt_);
        return HUGE_VAL;
      }
      const double work = self->clock.work_now();
      if (self->evaluations++ > 0) {
        self->longest_gap_s = std::max(self->longest_gap_s, work - self->last);
      }
      self->last = work;
      try {
        const double f = self->problem->objective(x, grad);
        if (!std::isfinite(f)) {
          self->fail("[vpc] objective: non-finite value");
          return HUGE_VAL;
        }
        return f;
      } catch (const std::exception& e) {
        self->fail(e.what());
      } catch (...) {
        self->fail("[vpc] objective: unknown exception");
      }
      return HUGE_VAL;
    }
    static void constraints(
        unsigned m, double* c, unsigned n, const double* x, double* grad, void* data) {
      auto* self = static_cast<Context*>(data);
      try {
        self->problem->constraints(x, c, grad);
        for (unsigned i = 0; i < m; ++i) {
          if (!std::isfinite(c[i])) {
            self->fail("[vpc] constraints: non-finite value in row " + std::to_string(i));
            break;
          }
        }
        return;
      } catch (const std::exception& e) {
        self->fail(e.what());
      } catch (...) {
        self->fail("[vpc] constraints: unknown exception");
      }
      for (unsigned i = 0; i < m; ++i) c[i] = HUGE_VAL;
      if (grad != nullptr) {
        for (unsigned i = 0; i < m * n; ++i) grad[i] = 0.0;
      }
    }
  };

  // The bounds, the evaluation cap and the tolerances of a run; no NLopt time limit (NLopt reads
  // the machine's clock, the run reads its deadline's clock).
  nlopt_result configure(const std::vector<double>& lower,
                         const std::vector<double>& upper,
                         int max_evaluations);

  static SolverStatus map(nlopt_result rc, bool callback_error);

  unsigned n_, m_;
  nlopt_opt opt_ = nullptr;
  SolverOptions options_;
  std::vector<double> tol_, lower_, upper_;
  detail::IterationEstimate iteration_;  // see iteration_s()
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/solver/nlopt_solver.hxx>
#endif
