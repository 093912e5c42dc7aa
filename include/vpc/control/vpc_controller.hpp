/// @file
/// @brief The receding-horizon controller: from measured joints and features, solve the problem
/// of eq. (10)-(18) and return the first input of the optimal sequence, with a status.
///
/// step() never throws for an expected outcome (ruckig style): a bad measurement, an infeasible
/// problem, a solver fault or a time-out each give a StepStatus and a safe command.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include <vpc/control/nlopt_solver.hpp>
#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// Outcome of one controller step.
enum class StepStatus {
  Solved,              ///< a feasible optimum, terminal constraint (eq. 17) met.
  TerminalInfeasible,  ///< feasible for every other constraint; the terminal one cannot be met
                       ///< within the horizon (no convergence guarantee, the command is safe).
  TimeBudgetHit,       ///< the time budget or the evaluation cap stopped the solver first.
  Infeasible,          ///< the solver's point violates a constraint other than the terminal one.
  InvalidInput,        ///< the measurement has a wrong size or a non-finite value.
  SolverFailure,       ///< NLopt failed (roundoff, incompatible constraints, callback error, ...).
};

inline const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Solved:
      return "solved";
    case StepStatus::TerminalInfeasible:
      return "terminal infeasible";
    case StepStatus::TimeBudgetHit:
      return "time budget hit";
    case StepStatus::Infeasible:
      return "infeasible";
    case StepStatus::InvalidInput:
      return "invalid input";
    case StepStatus::SolverFailure:
      return "solver failure";
  }
  return "unknown";
}

/// Where the applied command comes from.
enum class CommandSource {
  Solution,      ///< the first input of this step's solution (re-checked feasible).
  PreviousPlan,  ///< the next input of the last feasible plan, still feasible from this state.
  Zero,          ///< zero joint velocity.
};

inline const char* to_string(CommandSource s) {
  switch (s) {
    case CommandSource::Solution:
      return "solution";
    case CommandSource::PreviousPlan:
      return "previous plan";
    case CommandSource::Zero:
      return "zero";
  }
  return "unknown";
}

/// Measured state of one arm at time t_k.
struct ArmMeasurement {
  VecX q;  ///< joints (URDF convention), size dof.
  VecX s;  ///< measured features (2N, normalised).
  VecX z;  ///< depth estimates (N, metres); used only with DepthPolicy::Real.
};

/// Options of the controller beyond the problem's.
struct ControllerOptions {
  SolverOptions solver;  ///< NLopt algorithm, time budget, evaluation cap, tolerances.
  double feasibility_tolerance =
      1e-6;                  ///< largest violation accepted at the re-check, natural units.
  bool warm_start = true;    ///< start from the previous plan shifted by one step.
  bool precondition = true;  ///< solve in variables preconditioned by the Gauss-Newton Hessian of
                             ///< the cost at the initial guess (box bounds become rows).
  double precondition_regularization = 1e-5;  ///< mu / mean diagonal of that Hessian (> 0).
};

/// Result of one controller step.
struct StepResult {
  StepStatus status = StepStatus::SolverFailure;  ///< what happened.
  CommandSource source = CommandSource::Zero;     ///< where `command` comes from.
  std::vector<VecX> command;        ///< joint velocities to apply now, one vector per arm.
  VecX plan;                        ///< the whole sequence the command was taken from (x layout).
  double cost = 0.0;                ///< cost (eq. 11) of the solver's point.
  double max_violation = 0.0;       ///< largest violation at the solver's point, re-checked by vpc
                                    ///< (natural units; terminal rows excluded).
  double terminal_violation = 0.0;  ///< violation of the terminal rows at the solver's point.
  std::string worst_constraint;     ///< label of the most violated row, if any.
  int evaluations = 0;              ///< objective evaluations, all solves of this step.
  double solve_time_s = 0.0;        ///< wall time of the step.
  SolverStatus solver_status = SolverStatus::Failure;  ///< the last NLopt run's status.
  int nlopt_code = 0;                                  ///< its raw return code.
  std::string message;                                 ///< explanation of a non-Solved status.
};

namespace detail {

/// @brief The problem in preconditioned variables u, x = x0 + P u, with P = L^-T and
/// L L^T = H + mu I the (regularised) Gauss-Newton Hessian of the cost at x0. SLSQP starts its
/// quasi-Newton model from the identity; in u that model is already close to the true curvature,
/// so the weakly determined directions of the camera pose (a small, distant target) converge in a
/// few iterations instead of dozens. The box bounds of eq. (13) become rows (scaled by 1/bound).
class PreconditionedProblem {
 public:
  explicit PreconditionedProblem(VpcProblem& p)
      : p_(p),
        n_(p.variables()),
        m_(p.rows()),
        x0_(VecX::Zero(p.variables())),
        x_(VecX::Zero(p.variables())),
        g_(VecX::Zero(p.variables())),
        P_(MatX::Identity(p.variables(), p.variables())),
        H_(p.variables(), p.variables()),
        G_(p.rows(), p.variables()) {}

  Index rows() const { return m_ + 2 * n_; }
  Index variables() const { return n_; }

  /// Sets x0 and the preconditioner from the Hessian at x0; `mu_rel` scales the regularisation.
  void reset(const Eigen::Ref<const VecX>& x0, double mu_rel) {
    x0_ = x0;
    p_.gauss_newton_hessian(x0, H_);
    const double mean = H_.diagonal().mean();
    const double mu = std::max(mu_rel * mean, 1e-12);
    H_.diagonal().array() += mu;
    llt_.compute(H_);
    if (llt_.info() != Eigen::Success) {
      P_.setIdentity();
      return;
    }
    // P = L^-T.
    P_.setIdentity();
    llt_.matrixU().solveInPlace(P_);
  }

  /// x of a point u.
  void to_x(const double* u, VecX& x) const {
    x.noalias() = P_ * Eigen::Map<const VecX>(u, n_);
    x += x0_;
  }

  double objective(const double* u, double* grad) {
    to_x(u, x_);
    const double f = p_.objective(x_.data(), grad != nullptr ? g_.data() : nullptr);
    if (grad != nullptr) Eigen::Map<VecX>(grad, n_).noalias() = P_.transpose() * g_;
    return f;
  }

  void constraints(const double* u, double* c, double* grad) {
    to_x(u, x_);
    p_.constraints(x_.data(), c, grad != nullptr ? G_.data() : nullptr);
    const auto& lb = p_.lower_bounds();
    const auto& ub = p_.upper_bounds();
    for (Index i = 0; i < n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double b = std::max(ub[k] - lb[k], 1e-12) / 2;
      c[m_ + 2 * i] = (x_(i) - ub[k]) / b;
      c[m_ + 2 * i + 1] = (lb[k] - x_(i)) / b;
    }
    if (grad != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Gu(
          grad, rows(), n_);
      Gu.topRows(m_).noalias() = G_ * P_;
      for (Index i = 0; i < n_; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const double b = std::max(ub[k] - lb[k], 1e-12) / 2;
        Gu.row(m_ + 2 * i) = P_.row(i) / b;
        Gu.row(m_ + 2 * i + 1) = -P_.row(i) / b;
      }
    }
  }

 private:
  VpcProblem& p_;
  Index n_, m_;
  VecX x0_, x_, g_;
  MatX P_, H_;
  // Row-major so that VpcProblem::constraints() can write its Jacobian straight into it.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> G_;
  Eigen::LLT<MatX> llt_;
};

}  // namespace detail

/// @brief Receding-horizon VPC of several arms (paper section 4.1): only the first input of the
/// optimal sequence is applied, and the problem is solved again at the next period.
class VpcController {
 public:
  /// @throws vpc::InvalidArgument for bad options or tasks (see VpcProblem).
  VpcController(std::vector<ArmTask> tasks,
                std::vector<Obstacle> obstacles,
                const VpcOptions& options,
                const ControllerOptions& controller = {})
      : problem_(std::move(tasks), std::move(obstacles), options),
        preconditioned_(problem_),
        solver_(static_cast<unsigned>(problem_.variables()),
                static_cast<unsigned>(controller.precondition ? preconditioned_.rows()
                                                              : problem_.rows()),
                controller.solver),
        options_(controller) {
    VPC_CHECK(std::isfinite(controller.precondition_regularization) &&
                  controller.precondition_regularization > 0,
              "VpcController", "precondition_regularization: expected a finite value > 0");
    VPC_CHECK(
        std::isfinite(controller.feasibility_tolerance) && controller.feasibility_tolerance >= 0,
        "VpcController", "feasibility_tolerance: expected a finite value >= 0");
    const std::size_t n = static_cast<std::size_t>(problem_.variables());
    x_.assign(n, 0.0);
    u_.assign(n, 0.0);
    free_lower_.assign(n, -HUGE_VAL);
    free_upper_.assign(n, HUGE_VAL);
    xv_.resize(problem_.variables());
    x0_.assign(n, 0.0);
    plan_.assign(n, 0.0);
    for (Index a = 0; a < problem_.arms(); ++a) {
      q_.push_back(VecX::Zero(problem_.task(a).model.dof()));
      s_.push_back(problem_.task(a).s_star);
      z_.push_back(problem_.task(a).z_star);
    }
  }

  VpcProblem& problem() { return problem_; }
  const VpcProblem& problem() const { return problem_; }

  /// Forgets the warm start and the last feasible plan.
  void reset() { have_plan_ = false; }

  /// @brief One control step at time t from the measured state of every arm.
  /// Never throws for an expected outcome; see StepStatus and CommandSource.
  StepResult step(const std::vector<ArmMeasurement>& measurements, double t) {
    const auto start = std::chrono::steady_clock::now();
    StepResult res;
    res.command.resize(static_cast<std::size_t>(problem_.arms()));
    for (Index a = 0; a < problem_.arms(); ++a) {
      res.command[static_cast<std::size_t>(a)] = VecX::Zero(problem_.task(a).model.dof());
    }
    std::string bad;
    if (!valid(measurements, t, &bad)) {
      res.status = StepStatus::InvalidInput;
      res.message = bad;
      have_plan_ = false;
      res.solve_time_s = seconds_since(start);
      return res;
    }
    for (std::size_t a = 0; a < measurements.size(); ++a) {
      q_[a] = measurements[a].q;
      s_[a] = measurements[a].s;
      z_[a] = problem_.options().depth == DepthPolicy::Real
                  ? measurements[a].z
                  : problem_.task(static_cast<Index>(a)).z_star;
    }
    problem_.set_state(q_, s_, z_, t);
    problem_.set_terminal_active(true);
    initial_guess();

    const double budget = options_.solver.max_time_s;
    x_ = x0_;
    solver_.set_max_time(budget);
    SolverOutcome out = run_solver(x_);
    res.evaluations = out.evaluations;
    Eigen::Map<const VecX> x(x_.data(), problem_.variables());
    Index worst = -2;
    double violation = recheck(x, &worst);
    double terminal = terminal_violation(x);
    const double tol = options_.feasibility_tolerance;
    bool terminal_dropped = false;
    const bool solver_broken = out.status == SolverStatus::CallbackError ||
                               out.status == SolverStatus::InvalidArguments ||
                               out.status == SolverStatus::OutOfMemory;
    // The terminal constraint may be out of reach of the horizon: solve again without it, so that
    // the arms still make safe progress, and say so.
    if (problem_.options().terminal && !solver_broken && (violation > tol || terminal > tol)) {
      const double left = budget - seconds_since(start);
      if (left > 1e-4) {
        problem_.set_terminal_active(false);
        std::vector<double> x2 = violation <= tol ? x_ : x0_;
        solver_.set_max_time(left);
        const SolverOutcome out2 = run_solver(x2);
        solver_.set_max_time(budget);
        res.evaluations += out2.evaluations;
        Eigen::Map<const VecX> xm2(x2.data(), problem_.variables());
        Index worst2 = -2;
        const double violation2 = recheck(xm2, &worst2);
        problem_.set_terminal_active(true);
        if (violation2 <= tol || violation2 < violation) {
          x_ = x2;
          out = out2;
          worst = worst2;
          violation = violation2;
          terminal = terminal_violation(Eigen::Map<const VecX>(x_.data(), problem_.variables()));
        }
        terminal_dropped = true;
      }
    }
    Eigen::Map<const VecX> xf(x_.data(), problem_.variables());
    problem_.evaluate(xf, false);
    res.cost = problem_.cost();
    res.max_violation = violation;
    res.terminal_violation = terminal;
    res.solver_status = out.status;
    res.nlopt_code = out.nlopt_code;
    if (worst >= 0) res.worst_constraint = problem_.row_label(worst);
    if (worst == -1) res.worst_constraint = "velocity bound (eq. 13)";
    if (worst == VpcProblem::kPredictionRow) {
      res.worst_constraint = "prediction: a target point behind its camera";
    }

    const bool feasible = violation <= tol && !solver_broken && std::isfinite(res.cost);
    if (feasible) {
      res.source = CommandSource::Solution;
      plan_ = x_;
      have_plan_ = true;
      if (out.status == SolverStatus::MaxTime || out.status == SolverStatus::MaxEvaluations) {
        res.status = StepStatus::TimeBudgetHit;
        res.message = std::string("solver stopped by ") + to_string(out.status) +
                      "; its point is feasible and applied";
      } else if (problem_.options().terminal && (terminal > tol || terminal_dropped)) {
        res.status = StepStatus::TerminalInfeasible;
        res.message =
            "the terminal constraint (eq. 17) cannot be met within the horizon; "
            "applying the best safe input without it";
      } else if (out.status == SolverStatus::Converged) {
        res.status = StepStatus::Solved;
      } else {
        res.status = StepStatus::SolverFailure;
        res.message = std::string("NLopt: ") + to_string(out.status) +
                      "; its last point is feasible and applied";
      }
    } else {
      if (out.status == SolverStatus::MaxTime || out.status == SolverStatus::MaxEvaluations) {
        res.status = StepStatus::TimeBudgetHit;
      } else if (out.status == SolverStatus::Converged) {
        res.status = StepStatus::Infeasible;
      } else {
        res.status = StepStatus::SolverFailure;
      }
      res.message = std::string("NLopt: ") + to_string(out.status) +
                    (out.message.empty() ? "" : " (" + out.message + ")") + "; largest violation " +
                    std::to_string(violation) +
                    (res.worst_constraint.empty() ? "" : " at " + res.worst_constraint);
      fallback();
      res.source = fallback_source_;
    }
    for (Index a = 0; a < problem_.arms(); ++a) {
      const Index n = problem_.task(a).model.dof();
      res.command[static_cast<std::size_t>(a)] =
          res.source == CommandSource::Zero
              ? VecX::Zero(n)
              : VecX(Eigen::Map<const VecX>(plan_.data() + problem_.x_offset(a), n));
    }
    res.plan = res.source == CommandSource::Zero
                   ? VecX::Zero(problem_.variables())
                   : VecX(Eigen::Map<const VecX>(plan_.data(), problem_.variables()));
    res.solve_time_s = seconds_since(start);
    return res;
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  bool valid(const std::vector<ArmMeasurement>& m, double t, std::string* why) const {
    if (!std::isfinite(t)) {
      *why = "[vpc] VpcController::step: time t is not finite";
      return false;
    }
    if (static_cast<Index>(m.size()) != problem_.arms()) {
      *why = "[vpc] VpcController::step: measurements: expected " +
             std::to_string(problem_.arms()) + " arms, got " + std::to_string(m.size());
      return false;
    }
    for (std::size_t a = 0; a < m.size(); ++a) {
      const ArmTask& task = problem_.task(static_cast<Index>(a));
      const std::string arm = "[vpc] VpcController::step: arm " + std::to_string(a + 1) + ": ";
      if (m[a].q.size() != task.model.dof() || !m[a].q.allFinite()) {
        *why = arm + "q: expected " + std::to_string(task.model.dof()) +
               " finite joint values, got " + std::to_string(m[a].q.size()) +
               (m[a].q.allFinite() ? "" : " with a non-finite one");
        return false;
      }
      if (m[a].s.size() != task.s_star.size() || !m[a].s.allFinite()) {
        *why = arm + "s: expected " + std::to_string(task.s_star.size()) +
               " finite feature coordinates, got " + std::to_string(m[a].s.size());
        return false;
      }
      if (problem_.options().depth == DepthPolicy::Real &&
          (m[a].z.size() != task.z_star.size() || !m[a].z.allFinite() ||
           !(m[a].z.array() > 0).all())) {
        *why = arm + "z: expected " + std::to_string(task.z_star.size()) +
               " finite depths > 0 (real-depth policy)";
        return false;
      }
    }
    return true;
  }

  // One NLopt run from x (overwritten with the solver's point, in x coordinates).
  SolverOutcome run_solver(std::vector<double>& x) {
    if (!options_.precondition) {
      return solver_.solve(problem_, x, problem_.lower_bounds(), problem_.upper_bounds());
    }
    try {
      preconditioned_.reset(Eigen::Map<const VecX>(x.data(), problem_.variables()),
                            options_.precondition_regularization);
    } catch (const std::exception& e) {
      SolverOutcome out;
      out.status = SolverStatus::CallbackError;
      out.message = e.what();
      return out;
    }
    std::fill(u_.begin(), u_.end(), 0.0);
    const SolverOutcome out = solver_.solve(preconditioned_, u_, free_lower_, free_upper_);
    preconditioned_.to_x(u_.data(), xv_);
    if (xv_.allFinite()) {
      // The bounds of eq. (13) are rows here, met by SLSQP only to its tolerance: project the
      // point onto the box (a move of that tolerance), so that the applied command is never
      // outside it; every constraint is then re-checked at the projected point.
      for (Index i = 0; i < problem_.variables(); ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        x[k] = std::min(std::max(xv_(i), problem_.lower_bounds()[k]), problem_.upper_bounds()[k]);
      }
    }
    return out;
  }

  double recheck(const Eigen::Ref<const VecX>& x, Index* worst) {
    try {
      return problem_.max_violation(x, false, worst);
    } catch (const std::exception&) {
      *worst = -2;
      return std::numeric_limits<double>::infinity();
    }
  }

  double terminal_violation(const Eigen::Ref<const VecX>& x) {
    if (!problem_.options().terminal) return 0.0;
    problem_.evaluate(x, false);
    double worst = 0.0;
    for (Index r = 0; r < problem_.rows(); ++r) {
      if (problem_.row(r).kind == RowKind::Terminal) {
        worst = std::max(worst, problem_.constraint_values()(r));
      }
    }
    return worst;
  }

  // x0_ = the last plan shifted by one step (the last input repeated), inside the bounds.
  void initial_guess() {
    const Index np = problem_.options().horizon;
    std::fill(x0_.begin(), x0_.end(), 0.0);
    if (!options_.warm_start || !have_plan_) return;
    for (Index a = 0; a < problem_.arms(); ++a) {
      const Index n = problem_.task(a).model.dof();
      const Index off = problem_.x_offset(a);
      for (Index j = 0; j < np; ++j) {
        const Index src = std::min(j + 1, np - 1);
        for (Index i = 0; i < n; ++i) {
          const std::size_t k = static_cast<std::size_t>(off + j * n + i);
          x0_[k] = std::min(std::max(plan_[static_cast<std::size_t>(off + src * n + i)],
                                     problem_.lower_bounds()[k]),
                            problem_.upper_bounds()[k]);
        }
      }
    }
  }

  // The remainder of the last feasible plan if it is still feasible from this state, else zero.
  void fallback() {
    fallback_source_ = CommandSource::Zero;
    if (!have_plan_) return;
    const Index np = problem_.options().horizon;
    std::vector<double> shifted(plan_.size(), 0.0);
    for (Index a = 0; a < problem_.arms(); ++a) {
      const Index n = problem_.task(a).model.dof();
      const Index off = problem_.x_offset(a);
      for (Index j = 0; j + 1 < np; ++j) {
        for (Index i = 0; i < n; ++i) {
          shifted[static_cast<std::size_t>(off + j * n + i)] =
              plan_[static_cast<std::size_t>(off + (j + 1) * n + i)];
        }
      }
    }
    Index worst = -2;
    const double v = recheck(Eigen::Map<const VecX>(shifted.data(), problem_.variables()), &worst);
    if (v <= options_.feasibility_tolerance) {
      plan_ = shifted;
      fallback_source_ = CommandSource::PreviousPlan;
    } else {
      have_plan_ = false;
    }
  }

  VpcProblem problem_;
  detail::PreconditionedProblem preconditioned_;
  NloptSolver solver_;
  ControllerOptions options_;
  std::vector<double> x_, x0_, plan_, u_, free_lower_, free_upper_;
  VecX xv_;
  bool have_plan_ = false;
  CommandSource fallback_source_ = CommandSource::Zero;
  std::vector<VecX> q_, s_, z_;
};

}  // namespace vpc
