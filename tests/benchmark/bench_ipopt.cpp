// IPOPT as a peer of the controller's solver, on the same problems: at each state that
// BM_ControllerStep/<scenario> replays (bench_recording.hpp), IPOPT solves the same VpcProblem
// (the scenario's options, the measured state of the recording) from the same start:
//
//   BM_ControllerStepIpopt/<scenario>     scenario in 5.2 ... 5.5
//
// The NLP given to IPOPT: min J(x) (VpcProblem::objective, exact gradient) s.t. every row
// c(x) <= 0 (terminal rows included; exact, dense Jacobian) and the velocity bounds of eq. (13)
// as box bounds; a limited-memory (L-BFGS) Hessian of the Lagrangian; tol 1e-6, acceptable_tol
// 1e-4 after 5 acceptable iterations, constr_viol_tol 1e-6, at most 100 iterations, monotone
// barrier updates, no deadline; no options file is read.
// The start is the controller's warm start at that state: the plan the loop had at the previous
// step, shifted by one input (MoveBlocking::shift) and made admissible; zero where the loop had
// no plan. Only IpoptApplication::OptimizeTNLP() is timed.
//
// Counters, per solve: iterations (IPOPT's, mean), evals (objective evaluations at a new point,
// mean), solved (fraction that IPOPT reports Solve_Succeeded or Solved_To_Acceptable_Level),
// cost (mean), max_violation (largest violation of a row other than the terminal ones or of the
// box, over the solves, natural units; as BM_ControllerStep's), with_terminal_violation (the
// same with the terminal rows), variables, rows; reached (fraction of solves whose iterate comes
// within a relative 1e-4 of the controller's cost at that state, the step BM_ControllerStep
// times, at a point feasible within 1e-6), reached_iterations and reached_ms (mean iterations
// and time to that point over the solves that reach it; -1: none).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <vpc/control/vpc_controller.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/admissible.hpp>

#include "bench_recording.hpp"

namespace {

// The VpcProblem at one state as an IPOPT TNLP (dense Jacobian, no Hessian).
class ProblemNlp : public Ipopt::TNLP {
 public:
  explicit ProblemNlp(vpc::VpcProblem& p) : p_(p), x0_(vpc::VecX::Zero(p.variables())) {}

  void set_start(const vpc::VecX& x0) { x0_ = x0; }
  // The controller's cost at this state (NaN: none): the solve records when it first reaches
  // it, within a relative 1e-4, at a point within 1e-6 of feasible.
  void set_reference(double cost, std::chrono::steady_clock::time_point start) {
    reference_ = cost;
    start_ = start;
    reached_iteration_ = -1;
    reached_s_ = 0.0;
  }
  int reached_iteration() const { return reached_iteration_; }
  double reached_s() const { return reached_s_; }
  const vpc::VecX& solution() const { return x_; }
  bool solved() const { return solved_; }
  int evaluations() const { return evaluations_; }

  bool get_nlp_info(Ipopt::Index& n,
                    Ipopt::Index& m,
                    Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(p_.variables());
    m = static_cast<Ipopt::Index>(p_.rows());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    evaluations_ = 0;
    solved_ = false;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n,
                       Ipopt::Number* x_l,
                       Ipopt::Number* x_u,
                       Ipopt::Index m,
                       Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = p_.lower_bounds()[static_cast<std::size_t>(i)];
      x_u[i] = p_.upper_bounds()[static_cast<std::size_t>(i)];
    }
    for (Ipopt::Index r = 0; r < m; ++r) {
      g_l[r] = -1e19;  // IPOPT's nlp_lower_bound_inf: no lower bound
      g_u[r] = 0.0;
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n,
                          bool init_x,
                          Ipopt::Number* x,
                          bool init_z,
                          Ipopt::Number*,
                          Ipopt::Number*,
                          Ipopt::Index,
                          bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = x0_(i);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = evaluate(x).cost;
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    const Values e = evaluate(x);
    for (Ipopt::Index i = 0; i < n; ++i) g[i] = e.cost_gradient(i);
    return true;
  }
  bool eval_g(
      Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    const Values e = evaluate(x);
    for (Ipopt::Index r = 0; r < m; ++r) g[r] = e.c(r);
    return true;
  }
  bool eval_jac_g(Ipopt::Index n,
                  const Ipopt::Number* x,
                  bool,
                  Ipopt::Index m,
                  Ipopt::Index,
                  Ipopt::Index* i_row,
                  Ipopt::Index* j_col,
                  Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index r = 0; r < m; ++r) {
        for (Ipopt::Index c = 0; c < n; ++c) {
          i_row[r * n + c] = r;
          j_col[r * n + c] = c;
        }
      }
      return true;
    }
    const Values e = evaluate(x);
    for (Ipopt::Index r = 0; r < m; ++r) {
      for (Ipopt::Index c = 0; c < n; ++c) values[r * n + c] = e.J(r, c);
    }
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode,
                             Ipopt::Index iter,
                             Ipopt::Number obj_value,
                             Ipopt::Number inf_pr,
                             Ipopt::Number,
                             Ipopt::Number,
                             Ipopt::Number,
                             Ipopt::Number,
                             Ipopt::Number,
                             Ipopt::Number,
                             Ipopt::Index,
                             const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (reached_iteration_ < 0 && std::isfinite(reference_) && inf_pr <= 1e-6 &&
        obj_value <= reference_ + 1e-4 * std::abs(reference_) + 1e-12) {
      reached_iteration_ = iter;
      reached_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status,
                         Ipopt::Index n,
                         const Ipopt::Number* x,
                         const Ipopt::Number*,
                         const Ipopt::Number*,
                         Ipopt::Index,
                         const Ipopt::Number*,
                         const Ipopt::Number*,
                         Ipopt::Number,
                         const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const vpc::VecX>(x, n);
    solved_ = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  }

 private:
  // Every evaluation with gradients: IPOPT asks for the cost, the rows and their gradients at
  // the same points, and the problem caches one point. The objective is the one SLSQP gets
  // (VpcProblem::objective: the cost, penalised where a prediction is undefined).
  struct Values {
    double cost;
    const vpc::VecX& cost_gradient;
    const vpc::VecX& c;
    const vpc::MatX& J;
  };
  Values evaluate(const Ipopt::Number* x) {
    const Eigen::Map<const vpc::VecX> xm(x, p_.variables());
    if (evaluations_ == 0 || xm != last_) {
      ++evaluations_;
      last_ = xm;
    }
    const vpc::Evaluation& e = p_.evaluate(xm, true);
    const double cost = p_.objective(x, nullptr);  // the cached point
    return {cost, e.cost_gradient, e.c, e.J};
  }

  vpc::VpcProblem& p_;
  vpc::VecX x0_, x_, last_;
  bool solved_ = false;
  int evaluations_ = 0;
  double reference_ = std::numeric_limits<double>::quiet_NaN();
  std::chrono::steady_clock::time_point start_;
  int reached_iteration_ = -1;
  double reached_s_ = 0.0;
};

// The controller's cost at each kept state: the step BM_ControllerStep times (untimed here).
std::vector<double> controller_costs(const vpc::bench::Recording& rec,
                                     const vpc::bench::WarmStarts& warm) {
  vpc::VpcController controller(rec.tasks, rec.scenario.obstacles, rec.scenario.controller,
                                rec.scenario.solver);
  std::vector<double> costs;
  for (std::size_t j = 0; j < rec.kept.size(); ++j) {
    if (warm[j]) {
      controller.set_warm_start(warm[j]->plan, warm[j]->coupled, warm[j]->stalled);
    } else {
      controller.reset();
    }
    const vpc::LoopRecord& r = rec.records[rec.kept[j]];
    const vpc::StepResult res = controller.step(vpc::bench::measurement(r), r.t);
    costs.push_back(res.source == vpc::CommandSource::Solution
                        ? res.cost
                        : std::numeric_limits<double>::quiet_NaN());
  }
  return costs;
}

void bm_ipopt(benchmark::State& state, std::size_t scenario) {
  try {
    const vpc::bench::Recording& rec = vpc::bench::recording(scenario);
    const vpc::VpcOptions& options = rec.scenario.controller;
    vpc::VpcProblem problem(rec.tasks, rec.scenario.obstacles, options);
    const vpc::bench::WarmStarts& warm = vpc::bench::warm_starts(scenario, options.horizon);
    ProblemNlp* const peer = new ProblemNlp(problem);
    const Ipopt::SmartPtr<Ipopt::TNLP> nlp = peer;  // owns it
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetNumericValue("tol", 1e-6);
    app->Options()->SetNumericValue("acceptable_tol", 1e-4);
    app->Options()->SetIntegerValue("acceptable_iter", 5);
    app->Options()->SetNumericValue("constr_viol_tol", 1e-6);
    app->Options()->SetIntegerValue("max_iter", 100);
    // Monotone barrier updates: in a trial on these problems, the adaptive strategy took 1.8x
    // the time for the same 100 iterations (its quality function solves the KKT system more).
    app->Options()->SetStringValue("mu_strategy", "monotone");
    if (app->Initialize("") != Ipopt::Solve_Succeeded) {  // "": no ipopt.opt file read
      state.SkipWithError("IpoptApplication::Initialize failed");
      return;
    }
    const bool real = options.depth == vpc::DepthPolicy::Real;
    const std::vector<double> reference = controller_costs(rec, warm);
    double reached = 0.0, reached_iterations = 0.0, reached_ms = 0.0;
    double iterations = 0.0, evaluations = 0.0, cost = 0.0, violation = 0.0, terminal = 0.0;
    int solves = 0, solved = 0;
    std::size_t j = 0;
    std::vector<vpc::VecX> q, s, z;
    for (auto _ : state) {
      const std::size_t i = rec.kept[j];
      const vpc::LoopRecord& r = rec.records[i];
      q = r.q;
      s = r.s;
      z = r.z;
      if (!real) {
        for (std::size_t a = 0; a < z.size(); ++a) z[a] = rec.tasks[a].z_star;
      }
      problem.set_state(q, s, z, r.t);
      problem.set_terminal_active(true);
      vpc::VecX x0 = vpc::VecX::Zero(problem.variables());
      if (warm[j]) {
        for (vpc::Index a = 0; a < problem.arms(); ++a) {
          const vpc::Index off = problem.x_offset(a), nb = problem.arm_variables(a);
          problem.blocking().shift(warm[j]->plan.segment(off, nb), problem.task(a).model.dof(),
                                   x0.segment(off, nb));
        }
      }
      vpc::detail::make_admissible(problem, x0);
      peer->set_start(x0);
      const auto start = std::chrono::steady_clock::now();
      peer->set_reference(reference[j], start);
      const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
      const auto stop = std::chrono::steady_clock::now();
      state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
      ++solves;
      solved += peer->solved() ? 1 : 0;
      const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
      iterations += Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
      evaluations += peer->evaluations();
      if (peer->reached_iteration() >= 0) {
        reached += 1.0;
        reached_iterations += peer->reached_iteration();
        reached_ms += 1e3 * peer->reached_s();
      }
      if (peer->solution().size() == problem.variables()) {
        const vpc::VecX& x = peer->solution();
        cost += problem.evaluate(x, false).cost;
        violation = std::max(violation, problem.max_violation(x, false).value);
        terminal = std::max(terminal, problem.max_violation(x, true).value);
      }
      if (vpc::bench::verbose()) {
        std::fprintf(stderr, "BM_ControllerStepIpopt/%s: t = %.2f s: status %d, %.1f ms\n",
                     vpc::bench::kScenarios[scenario].tag, r.t, static_cast<int>(status),
                     1e3 * std::chrono::duration<double>(stop - start).count());
      }
      j = (j + 1) % rec.kept.size();
    }
    const double n = std::max(solves, 1);
    state.counters["iterations"] = iterations / n;
    state.counters["evals"] = evaluations / n;
    state.counters["solved"] = solved / n;
    state.counters["cost"] = cost / n;
    state.counters["max_violation"] = violation;
    state.counters["with_terminal_violation"] = terminal;
    state.counters["reached"] = reached / n;
    state.counters["reached_iterations"] = reached > 0 ? reached_iterations / reached : -1.0;
    state.counters["reached_ms"] = reached > 0 ? reached_ms / reached : -1.0;
    state.counters["variables"] = static_cast<double>(problem.variables());
    state.counters["rows"] = static_cast<double>(problem.rows());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

const bool kIpoptRegistered = [] {
  for (std::size_t s = 0; s < vpc::bench::kScenarioCount; ++s) {
    const std::string name = std::string("BM_ControllerStepIpopt/") + vpc::bench::kScenarios[s].tag;
    vpc::bench::with_spread(
        benchmark::RegisterBenchmark(name.c_str(), [s](benchmark::State& st) { bm_ipopt(st, s); }))
        ->UseManualTime()
        ->Iterations(vpc::bench::replayed_states())
        ->Repetitions(1)  // a solve takes 1-4 s: one pass over the states
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
