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
#include <limits>
#include <memory>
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
  StateInfeasible,     ///< the measured state already violates a joint limit, an image bound or
                       ///< d_min: the command is zero (no prediction can repair it safely).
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
    case StepStatus::StateInfeasible:
      return "state infeasible";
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
      1e-6;                          ///< largest violation accepted at the re-check, natural units.
  bool warm_start = true;            ///< start from the previous plan shifted by one step.
  bool warm_start_unshifted = true;  ///< with warm_start: also try the previous plan as it was
                                     ///< (not shifted) and start from it when it meets every row
                                     ///< and costs less. Where the first input's bound is the
                                     ///< tighter (the paper's 0.2 against 5 rad/s), a shifted
                                     ///< plan's new first input is cut to it and its prediction
                                     ///< is far off while the arms catch up with the plan.
  bool precondition = true;  ///< solve in variables preconditioned by the Gauss-Newton Hessian of
                             ///< the cost at the initial guess (box bounds become rows).
  double precondition_regularization = 1e-5;  ///< mu / mean diagonal of that Hessian (> 0).
  double precondition_damping = 0.02;  ///< kappa (>= 0): each arm's block of that Hessian also
                                       ///< gets kappa f_a times its mean diagonal, f_a the arm's
                                       ///< cost share at the initial guess (Levenberg-Marquardt
                                       ///< damping, vanishing as the arm converges); 0 for none.
  GradientMode gradients = GradientMode::Analytic;  ///< CentralDifference: the naive baseline.
  bool screening = false;  ///< give the solver only the rows near active, and one guard row (a
                           ///< KS aggregate, an upper bound) for all the others; every row is
                           ///< re-checked. On in the §5.2-5.5 files, with the input-rate term;
                           ///< with the paper's cost alone it can slow convergence
                           ///< (docs/benchmarks.md, "Levers").
  double screening_margin = 0.5;  ///< keep rows whose scaled value is >= -margin (> 0).
  bool screening_box = true;      ///< with screening, from a warm start: leave out the box
                                  ///< rows of the first inputs while all of them are farther
                                  ///< than the margin from their bounds, and those of the
                                  ///< later inputs likewise (a crossing is re-checked and
                                  ///< re-solved).
  bool separate_arms = true;      ///< with screening and preconditioning, and two arms or more:
                                  ///< where no row coupling two arms (an arm-arm distance) is
                                  ///< near active at the start, solve each arm alone on its own
                                  ///< rows, join the points and check the coupling rows there;
                                  ///< if one is violated, solve the whole problem instead. Not
                                  ///< tried after a step whose coupled solve ended with a
                                  ///< coupling row near active (StepResult::coupled).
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
  std::string worst_constraint;     ///< label of the most violated row, when the violation
                                    ///< exceeds the feasibility tolerance.
  int evaluations = 0;              ///< objective evaluations, all solves of this step.
  bool coupled = false;  ///< the plan is a solution with a row coupling two arms within the
                         ///< screening margin of active: the next step solves the whole problem
                         ///< at once (ControllerOptions::separate_arms).
  double solve_time_s = 0.0;                           ///< wall time of the step.
  SolverStatus solver_status = SolverStatus::Failure;  ///< the last NLopt run's status.
  int nlopt_code = 0;                                  ///< its raw return code.
  std::string message;                                 ///< explanation of a non-Solved status.
};

namespace detail {

/// @brief The problem as the solver sees it: in preconditioned variables u, x = x0 + P u (or
/// x = u without preconditioning), and with only a working set of its rows.
///
/// Preconditioning: P = L^-T, with L L^T = H + mu I the (regularised) Gauss-Newton Hessian of the
/// cost at x0. SLSQP starts its quasi-Newton model from the identity; in u that model is already
/// close to the true curvature, so the weakly determined directions of the camera pose (a small,
/// distant target) converge in a few iterations instead of dozens. The box bounds of eq. (13)
/// then become rows (scaled by 1/bound), rows 0..2n-1 of the bound set.
///
/// Screening: SLSQP's cost per iteration grows with the number of rows it is given, active or
/// not, and most rows of eq. (14)-(16) are far from active (a feature 3 units inside the image, a
/// joint 1 rad from its limit). select_near_active() keeps the rows whose scaled value is within
/// `margin` of active at a point and stands for all the others with one guard row, their
/// Kreisselmeier-Steinhauser aggregate KS(g) >= max g: the solver's points meet every row left
/// out, and where the guard is inactive the solver's point is a point of the whole problem (the
/// rows left out are strictly inactive there). Where the guard binds, the controller adds the
/// rows near active and solves again (VpcController::run_solver); every row is re-checked.
class SolverView {
 public:
  explicit SolverView(VpcProblem& p)
      : p_(p),
        n_(p.variables()),
        m_(p.rows()),
        x0_(VecX::Zero(p.variables())),
        x_(VecX::Zero(p.variables())),
        g_(VecX::Zero(p.variables())),
        P_(MatX::Identity(p.variables(), p.variables())),
        H_(p.variables(), p.variables()),
        G_(p.rows() + 2 * p.variables(), p.variables()),
        keep_row_(static_cast<std::size_t>(p.rows()), 1),
        keep_bound_(static_cast<std::size_t>(2 * p.variables()), 1),
        half_range_(p.variables()),
        weight_(VecX::Zero(p.rows())),
        gx_(VecX::Zero(p.variables())),
        block_n_(p.variables()) {
    selected_.reserve(static_cast<std::size_t>(m_));
    owner_.resize(static_cast<std::size_t>(m_));
    for (Index r = 0; r < m_; ++r) {
      const RowInfo& info = p.row(r);
      Index owner = info.arm;
      if (info.kind == RowKind::Distance) {
        const DistancePair& pair = p.distance_set().pair(info.index);
        owner = pair.kind == DistancePairKind::ArmArm ? -1 : pair.arm_a;
      }
      owner_[static_cast<std::size_t>(r)] = owner;
    }
    selected_bounds_.reserve(static_cast<std::size_t>(2 * n_));
    first_input_.assign(static_cast<std::size_t>(n_), 0);
    for (Index a = 0; a < p.arms(); ++a) {
      for (Index i = 0; i < p.task(a).model.dof(); ++i) {
        first_input_[static_cast<std::size_t>(p.x_offset(a) + i)] = 1;
      }
    }
    for (Index i = 0; i < n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      half_range_(i) = std::max(p.upper_bounds()[k] - p.lower_bounds()[k], 1e-12) / 2;
    }
    select_all();
  }

  /// Rows the solver gets now (selected problem rows, then selected bound rows).
  Index rows() const {
    return static_cast<Index>(selected_.size()) + static_cast<Index>(selected_bounds_.size()) +
           (guarded_ ? 1 : 0);
  }
  /// The most rows it can get: every problem row and, preconditioned, the 2n bound rows.
  Index max_rows() const { return m_ + 2 * n_; }
  Index variables() const { return n_; }
  bool preconditioned() const { return preconditioned_; }
  Index selected_problem_rows() const { return static_cast<Index>(selected_.size()); }

  /// @brief Restricts the view to arm a's inputs (a >= 0) or lifts the restriction (a = -1);
  /// a restriction holds until lifted (reset() and the selections keep it).
  ///
  /// Restricted, the solver's variables are u_a, the preconditioned inputs of arm a alone
  /// (x = x0 with arm a's inputs x0_a + P_aa u_a), the objective is arm a's share of the cost,
  /// and the rows are those of arm a: its own rows in the selection, its box rows, and a guard for
  /// its own rows left out. The rows that couple two arms (arm-arm distances) are not given to
  /// the solver at all: the controller checks them at the joined point (VpcController::
  /// run_separated). The cost is a sum of the arms' shares and the Gauss-Newton Hessian is block
  /// diagonal, so P_aa is arm a's block of P and the arms' solves are independent.
  /// @throws vpc::InvalidArgument for an arm out of range, or a >= 0 without preconditioning.
  void set_block(Index a) {
    VPC_CHECK(a >= -1 && a < p_.arms(), "SolverView::set_block",
              "arm " + std::to_string(a) + "; expected -1 (none) or 0 .. " +
                  std::to_string(p_.arms() - 1));
    VPC_CHECK(a < 0 || preconditioned_, "SolverView::set_block",
              "a restriction to one arm needs preconditioned variables (reset with precondition)");
    block_arm_ = a;
    block_offset_ = a < 0 ? 0 : p_.x_offset(a);
    block_n_ = a < 0 ? n_ : p_.arm_variables(a);
    rebuild_selection();
  }
  /// The arm of the restriction, -1 for none.
  Index block() const { return block_arm_; }
  /// The solver's variables: every input, or those of the arm of the restriction.
  Index block_variables() const { return block_n_; }
  /// Whether a row that couples two arms is in the working set (a separated solve needs none).
  bool coupling_selected() const {
    for (Index r = 0; r < m_; ++r) {
      const std::size_t k = static_cast<std::size_t>(r);
      if (owner_[k] < 0 && keep_row_[k] == kKept) return true;
    }
    return false;
  }
  /// Whether a row that couples two arms is within `margin` of active (scaled value >= -margin)
  /// in the problem's current evaluation.
  bool coupling_near_active(double margin) const {
    const VecX& c = p_.constraint_values();
    for (Index r = 0; r < m_; ++r) {
      if (owner_[static_cast<std::size_t>(r)] < 0 && !(p_.row(r).scale * c(r) < -margin)) {
        return true;
      }
    }
    return false;
  }
  /// Whether a row that couples two arms is violated at x by more than `tol` (natural units).
  /// Evaluates the problem at x.
  bool coupling_violated(const Eigen::Ref<const VecX>& x, double tol) {
    p_.evaluate(x, false);
    const VecX& c = p_.constraint_values();
    for (Index r = 0; r < m_; ++r) {
      if (owner_[static_cast<std::size_t>(r)] < 0 && !(c(r) <= tol)) return true;
    }
    return false;
  }

  /// @brief Sets x0 and, if `precondition`, P from the Gauss-Newton Hessian H at x0; otherwise
  /// x = u. Keeps the current selection.
  ///
  /// P = L^-T with L L^T = H + mu_rel mean(diag H) I + sum_a damping f_a mean(diag H_aa) I_a:
  /// `mu_rel` regularises every input, and `damping` adds to arm a's block a Levenberg-Marquardt
  /// term in proportion to its cost share f_a at x0 (VpcProblem::arm_cost). The Gauss-Newton
  /// Hessian leaves out the curvature sum_i r_i d2r_i, which grows with the residuals, so far
  /// from the target (the cold first step, the approach) it is the poorest model SLSQP could
  /// start from: undamped, both arms' cold solves of §5.2 ran to the evaluation cap, damped they
  /// converge in about half of it. The term vanishes as the arm converges, where mu_rel alone
  /// keeps the small, distant target's directions well scaled (docs/benchmarks.md, "Levers").
  void reset(const Eigen::Ref<const VecX>& x0,
             bool precondition,
             double mu_rel,
             double damping = 0.0) {
    x0_ = x0;
    preconditioned_ = precondition;
    P_.setIdentity();
    if (!precondition) {
      x0_.setZero();
      rebuild_selection();
      return;
    }
    p_.gauss_newton_hessian(x0, H_);
    const double mean = H_.diagonal().mean();
    const double mu = std::max(mu_rel * mean, 1e-12);
    if (damping > 0.0) {
      for (Index a = 0; a < p_.arms(); ++a) {
        const double f = p_.arm_cost(a);
        if (!(std::isfinite(f) && f > 0.0)) continue;
        const Index off = p_.x_offset(a), nb = p_.arm_variables(a);
        auto d = H_.diagonal().segment(off, nb);
        d.array() += damping * f * d.mean();
      }
    }
    H_.diagonal().array() += mu;
    llt_.compute(H_);
    if (llt_.info() == Eigen::Success) llt_.matrixU().solveInPlace(P_);  // P = L^-T
    rebuild_selection();
  }

  /// Every row (no screening).
  void select_all() {
    std::fill(keep_row_.begin(), keep_row_.end(), 1);
    std::fill(keep_bound_.begin(), keep_bound_.end(), 1);
    rebuild_selection();
  }

  /// @brief Keeps the terminal rows, the joint-limit rows that some point of the box can make
  /// active, and the other rows whose scaled value at x is >= -margin; the guard row stands for
  /// the other image and distance rows. Evaluates the problem at x.
  ///
  /// Joint-limit rows are linear in x, so SLSQP's iterates meet them exactly and their bound over
  /// the box is exact: q_s <= q_s(x) + T_s sum_{l<s} (upper_l - x_l). A row that cannot become
  /// active anywhere in the box is left out with no guard; any other stays (behind a guard, its
  /// linearisation would no longer be exact, and a truncated solve could end outside).
  ///
  /// The 2n box rows (eq. 13) are general rows in u and cost SLSQP as much as all the others
  /// together. With `leave_box` they are judged in two groups, the first inputs' (the first
  /// prediction step of every arm, the paper's tight bound) and the later inputs': a group whose
  /// every input of x is farther than margin from both its bounds (scaled by the half range) is
  /// left out, with no guard. A point that then crosses the box is caught by dropped_violated()
  /// and solved again with the box rows near it. A group with an input within the margin stays
  /// whole: a box left out row by row lets SLSQP's steps run past it and the solves run again
  /// (measured, docs/benchmarks.md). So while the first inputs sit on their bound (the arms
  /// catching up with their plans), the later inputs' rows, 2 dof (Np - 1) of the 2n, can still
  /// be left out.
  void select_near_active(const Eigen::Ref<const VecX>& x, double margin, bool leave_box = false) {
    p_.evaluate(x, false);
    const VecX& c = p_.constraint_values();
    for (Index r = 0; r < m_; ++r) {
      const RowInfo& info = p_.row(r);
      char keep = kGuarded;
      if (info.kind == RowKind::JointUpper || info.kind == RowKind::JointLower) {
        keep = joint_row_reachable(x, r, c(r)) ? kKept : kUnreachable;
      } else if (info.kind == RowKind::Terminal || !(info.scale * c(r) < -margin)) {
        keep = kKept;
      }
      keep_row_[static_cast<std::size_t>(r)] = keep;
    }
    // Behind the guard row, box rows would let SLSQP wander: the two sides of a box cancel in
    // its gradient (measured, docs/benchmarks.md).
    const bool first_far = leave_box && box_farther_than(x, margin, true);
    const bool later_far = leave_box && box_farther_than(x, margin, false);
    for (Index i = 0; i < n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const char keep = (first_input_[k] ? first_far : later_far) ? 0 : 1;
      keep_bound_[2 * k] = keep;
      keep_bound_[2 * k + 1] = keep;
    }
    margin_ = margin;
    rebuild_selection();
  }

  /// Whether every box row of the view is left out of the selection (see select_near_active).
  bool box_left_out() const { return preconditioned_ && selected_bounds_.empty(); }
  /// How many of the view's 2 block_variables() box rows are left out of the selection.
  Index box_rows_left_out() const {
    return preconditioned_ ? 2 * block_n_ - static_cast<Index>(selected_bounds_.size()) : 0;
  }

  /// Whether the guard row is in the selection (some image or distance row is left out).
  bool has_guard() const { return guarded_; }
  /// Whether problem row r is in the working set.
  bool selected(Index r) const { return keep_row_[static_cast<std::size_t>(r)] == kKept; }
  /// Whether problem row r is left out behind the guard row.
  bool guarded(Index r) const { return keep_row_[static_cast<std::size_t>(r)] == kGuarded; }

  /// @brief Value of the guard row at x: the KS aggregate of every row left out behind it, an
  /// upper bound of the largest of them (scaled units). -inf without a guard. Evaluates the
  /// problem at x.
  double guard_value(const Eigen::Ref<const VecX>& x) {
    if (!guarded_) return -std::numeric_limits<double>::infinity();
    p_.evaluate(x, false);
    return aggregate(nullptr);
  }

  /// @brief Adds to the selection every dropped row whose scaled value at x is > -margin;
  /// returns how many rows were added. Evaluates the problem at x.
  Index add_near_active(const Eigen::Ref<const VecX>& x, double margin) {
    p_.evaluate(x, false);
    const VecX& c = p_.constraint_values();
    Index added = 0;
    for (Index r = 0; r < m_; ++r) {
      char& keep = keep_row_[static_cast<std::size_t>(r)];
      if (keep == kGuarded && in_block(r) && p_.row(r).scale * c(r) > -margin) {
        keep = kKept;
        ++added;
      }
    }
    for (Index i = block_offset_; i < block_offset_ + block_n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double vu = (x(i) - p_.upper_bounds()[k]) / half_range_(i);
      const double vl = (p_.lower_bounds()[k] - x(i)) / half_range_(i);
      if (!keep_bound_[2 * k] && vu > -margin) {
        keep_bound_[2 * k] = 1;
        ++added;
      }
      if (!keep_bound_[2 * k + 1] && vl > -margin) {
        keep_bound_[2 * k + 1] = 1;
        ++added;
      }
    }
    if (added > 0) rebuild_selection();
    return added;
  }

  /// Whether a row or bound left out of the selection is violated at x by more than `tol`
  /// (natural units). Evaluates the problem at x.
  bool dropped_violated(const Eigen::Ref<const VecX>& x, double tol) {
    p_.evaluate(x, false);
    const VecX& c = p_.constraint_values();
    for (Index r = 0; r < m_; ++r) {
      if (keep_row_[static_cast<std::size_t>(r)] != kKept && in_block(r) && !(c(r) <= tol)) {
        return true;
      }
    }
    if (!preconditioned_) return false;  // the box was given to the solver as bounds
    for (Index i = block_offset_; i < block_offset_ + block_n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if ((!keep_bound_[2 * k] && !(x(i) - p_.upper_bounds()[k] <= tol)) ||
          (!keep_bound_[2 * k + 1] && !(p_.lower_bounds()[k] - x(i) <= tol))) {
        return true;
      }
    }
    return false;
  }

  /// x of a point u.
  void to_x(const double* u, VecX& x) const {
    if (!preconditioned_) {
      x = Eigen::Map<const VecX>(u, n_);
      return;
    }
    if (block_arm_ < 0) {
      x.noalias() = P_ * Eigen::Map<const VecX>(u, n_);
      x += x0_;
      return;
    }
    x = x0_;
    x.segment(block_offset_, block_n_).noalias() +=
        P_.block(block_offset_, block_offset_, block_n_, block_n_) *
        Eigen::Map<const VecX>(u, block_n_);
  }

  double objective(const double* u, double* grad) {
    to_x(u, x_);
    if (block_arm_ >= 0) {
      const Index nb = block_n_;
      const double f =
          p_.arm_objective(block_arm_, x_.data(), grad != nullptr ? g_.data() : nullptr);
      if (grad != nullptr) {
        Eigen::Map<VecX>(grad, nb).noalias() =
            P_.block(block_offset_, block_offset_, nb, nb).transpose() * g_.head(nb);
      }
      return f;
    }
    const double f = p_.objective(x_.data(), grad != nullptr ? g_.data() : nullptr);
    if (grad != nullptr) {
      if (preconditioned_) {
        Eigen::Map<VecX>(grad, n_).noalias() = P_.transpose() * g_;
      } else {
        Eigen::Map<VecX>(grad, n_) = g_;
      }
    }
    return f;
  }

  void constraints(const double* u, double* c, double* grad) {
    to_x(u, x_);
    p_.evaluate(x_, grad != nullptr);
    const VecX& cv = p_.constraint_values();
    const Index ms = static_cast<Index>(selected_.size());
    for (Index k = 0; k < ms; ++k) {
      const Index r = selected_[static_cast<std::size_t>(k)];
      c[k] = p_.row(r).scale * cv(r);
    }
    const auto& lb = p_.lower_bounds();
    const auto& ub = p_.upper_bounds();
    Index k = ms;
    for (const Index b : selected_bounds_) {
      const Index i = b / 2;
      const std::size_t j = static_cast<std::size_t>(i);
      c[k++] = (b % 2 == 0 ? x_(i) - ub[j] : lb[j] - x_(i)) / half_range_(i);
    }
    if (guarded_) c[k] = aggregate(grad != nullptr ? &gx_ : nullptr);
    if (grad == nullptr) return;
    const MatX& J = p_.constraint_jacobian();
    // Only the view's columns (the arm of the restriction's): the others never reach the solver.
    const Index o = block_offset_, nb = block_n_;
    auto G = G_.topLeftCorner(ms, nb);
    for (Index q = 0; q < ms; ++q) {
      const Index r = selected_[static_cast<std::size_t>(q)];
      G.row(q) = p_.row(r).scale * J.row(r).segment(o, nb);
    }
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Gu(
        grad, rows(), nb);
    const auto Pb = P_.block(o, o, nb, nb);
    if (preconditioned_) {
      Gu.topRows(ms).noalias() = G * Pb;
    } else {
      Gu.topRows(ms) = G;
    }
    k = ms;
    for (const Index b : selected_bounds_) {
      const Index i = b / 2;
      const double sign = b % 2 == 0 ? 1.0 : -1.0;
      Gu.row(k++) = (sign / half_range_(i)) * Pb.row(i - o);
    }
    if (guarded_) {
      if (preconditioned_) {
        Gu.row(k).noalias() = gx_.segment(o, nb).transpose() * Pb;
      } else {
        Gu.row(k) = gx_.transpose();
      }
    }
  }

 private:
  void rebuild_selection() {
    selected_.clear();
    selected_bounds_.clear();
    Index dropped = 0;
    for (Index r = 0; r < m_; ++r) {
      if (!in_block(r)) continue;
      const char keep = keep_row_[static_cast<std::size_t>(r)];
      if (keep == kKept) selected_.push_back(r);
      if (keep == kGuarded) ++dropped;
    }
    if (preconditioned_) {  // otherwise the box goes to the solver as bounds
      for (Index b = 2 * block_offset_; b < 2 * (block_offset_ + block_n_); ++b) {
        if (keep_bound_[static_cast<std::size_t>(b)]) selected_bounds_.push_back(b);
      }
    }
    // KS(g) <= max g + ln(k) / rho: with rho = 2 ln(k) / margin the guard is at most margin / 2
    // above the largest row it aggregates, so it is inactive where the selection was made (every
    // row left out is below -margin there) and it binds only once one of them is within margin / 2
    // of active.
    guarded_ = dropped > 0;
    guard_rho_ = 2.0 * std::log(std::max<double>(static_cast<double>(dropped), 2.0)) / margin_;
  }

  // Whether row r is one of the view's: every row, or the rows of the arm of the restriction.
  bool in_block(Index r) const {
    return block_arm_ < 0 || owner_[static_cast<std::size_t>(r)] == block_arm_;
  }

  // Whether every first input of x (`first`), or every later one, is farther than margin (scaled
  // by its half range) from both its bounds.
  bool box_farther_than(const Eigen::Ref<const VecX>& x, double margin, bool first) const {
    for (Index i = 0; i < n_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if ((first_input_[k] != 0) != first) continue;
      const double vu = (x(i) - p_.upper_bounds()[k]) / half_range_(i);
      const double vl = (p_.lower_bounds()[k] - x(i)) / half_range_(i);
      if (!(vu < -margin && vl < -margin)) return false;
    }
    return true;
  }

  // Whether a joint-limit row r (value c at x) can become active at some point of the box.
  bool joint_row_reachable(const Eigen::Ref<const VecX>& x, Index r, double c) const {
    const RowInfo& info = p_.row(r);
    const Index off = p_.x_offset(info.arm), n = p_.task(info.arm).model.dof();
    const bool upper = info.kind == RowKind::JointUpper;
    double slack = 0.0;
    for (Index l = 0; l < info.step; ++l) {
      const Index k = off + l * n + info.index;
      const std::size_t j = static_cast<std::size_t>(k);
      slack += upper ? p_.upper_bounds()[j] - x(k) : x(k) - p_.lower_bounds()[j];
    }
    return !(c + p_.options().dt * slack < 0.0);
  }

  // The guard row: KS(g) = g_max + ln(sum_i exp(rho (g_i - g_max))) / rho over every scaled row
  // left out behind it, at the problem's last evaluated point; its gradient in x (in the view's
  // columns), if `grad` (the problem must then have been evaluated with gradients). KS(g) >= max g:
  // the guard <= 0 keeps every row it aggregates feasible, and the solver still sees a single row.
  double aggregate(VecX* grad) {
    const VecX& c = p_.constraint_values();
    double top = -std::numeric_limits<double>::infinity();
    for (Index r = 0; r < m_; ++r) {
      if (keep_row_[static_cast<std::size_t>(r)] == kGuarded && in_block(r)) {
        top = std::max(top, p_.row(r).scale * c(r));
      }
    }
    double sum = 0.0;
    for (Index r = 0; r < m_; ++r) {
      const std::size_t k = static_cast<std::size_t>(r);
      weight_(r) = keep_row_[k] != kGuarded || !in_block(r)
                       ? 0.0
                       : std::exp(guard_rho_ * (p_.row(r).scale * c(r) - top));
      sum += weight_(r);
    }
    if (grad != nullptr) {
      for (Index r = 0; r < m_; ++r) weight_(r) *= p_.row(r).scale / sum;
      // Only the view's columns: the others never reach the solver.
      grad->segment(block_offset_, block_n_).noalias() =
          p_.constraint_jacobian().middleCols(block_offset_, block_n_).transpose() * weight_;
    }
    return top + std::log(sum) / guard_rho_;
  }

  VpcProblem& p_;
  Index n_, m_;
  bool preconditioned_ = true;
  VecX x0_, x_, g_;
  MatX P_, H_;
  MatX G_;  // the selected rows of the Jacobian in the view's columns (times scale), before P
  Eigen::LLT<MatX> llt_;
  static constexpr char kGuarded = 0, kKept = 1, kUnreachable = 2;  // states of keep_row_
  std::vector<char> keep_row_, keep_bound_;
  std::vector<char> first_input_;  // 1 for an input of the first prediction step of its arm
  std::vector<Index> selected_, selected_bounds_;
  VecX half_range_;
  bool guarded_ = false;
  double margin_ = 0.5, guard_rho_ = 1.0;
  VecX weight_, gx_;          // KS weights of the rows; the guard's gradient in x
  std::vector<Index> owner_;  // the arm each row constrains alone, -1 for a row of two arms
  Index block_arm_ = -1, block_offset_ = 0, block_n_;  // the restriction to one arm (set_block)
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
        view_(problem_),
        solver_(static_cast<unsigned>(problem_.variables()),
                static_cast<unsigned>(view_.max_rows()),
                controller.solver),
        options_(controller) {
    problem_.set_gradient_mode(controller.gradients);
    VPC_CHECK(
        std::isfinite(controller.precondition_regularization) &&
            controller.precondition_regularization > 0,
        "VpcController",
        "precondition_regularization = " + detail::to_text(controller.precondition_regularization) +
            "; expected a finite value > 0 (1e-5 by default)");
    VPC_CHECK(
        std::isfinite(controller.precondition_damping) && controller.precondition_damping >= 0,
        "VpcController",
        "precondition_damping = " + detail::to_text(controller.precondition_damping) +
            "; expected a finite value >= 0 (0.02 by default, 0 for none)");
    VPC_CHECK(
        std::isfinite(controller.feasibility_tolerance) && controller.feasibility_tolerance >= 0,
        "VpcController",
        "feasibility_tolerance = " + detail::to_text(controller.feasibility_tolerance) +
            "; expected a finite value >= 0 (natural units, 1e-6 by default)");
    VPC_CHECK(std::isfinite(controller.screening_margin) && controller.screening_margin > 0,
              "VpcController",
              "screening_margin = " + detail::to_text(controller.screening_margin) +
                  "; expected a finite value > 0 (scaled row units, 0.5 by default)");
    const std::size_t n = static_cast<std::size_t>(problem_.variables());
    x_.assign(n, 0.0);
    u_.assign(n, 0.0);
    free_lower_.assign(n, -HUGE_VAL);
    free_upper_.assign(n, HUGE_VAL);
    xv_.resize(problem_.variables());
    x0_.assign(n, 0.0);
    x2_.assign(n, 0.0);
    plan_.assign(n, 0.0);
    shifted_.assign(n, 0.0);
    unshifted_.assign(n, 0.0);
    joined_.assign(n, 0.0);
    arm_x_.assign(n, 0.0);
    if (problem_.arms() > 1) {
      for (Index a = 0; a < problem_.arms(); ++a) {
        const Index nb = problem_.arm_variables(a);
        const std::size_t k = static_cast<std::size_t>(nb);
        arm_solvers_.push_back(std::make_unique<NloptSolver>(
            static_cast<unsigned>(nb), static_cast<unsigned>(view_.max_rows()), controller.solver));
        arm_u_.emplace_back(k, 0.0);
        arm_free_lower_.emplace_back(k, -HUGE_VAL);
        arm_free_upper_.emplace_back(k, HUGE_VAL);
      }
    }
    for (Index a = 0; a < problem_.arms(); ++a) {
      q_.push_back(VecX::Zero(problem_.task(a).model.dof()));
      s_.push_back(problem_.task(a).s_star);
      z_.push_back(problem_.task(a).z_star);
    }
  }

  VpcProblem& problem() { return problem_; }
  const VpcProblem& problem() const { return problem_; }

  /// Forgets the warm start and the last feasible plan.
  void reset() {
    have_plan_ = false;
    couple_next_ = false;
  }

  /// @brief Sets the last feasible plan (x layout of VpcProblem), as if the previous step had
  /// returned it: the next step warm-starts from it and may fall back on it. For replaying a
  /// recorded closed loop from any of its states (benchmarks, debugging). `coupled` is that
  /// step's StepResult::coupled, so that the replayed step takes the same path.
  /// @throws vpc::InvalidArgument if the size differs from problem().variables() or a value is
  /// not finite.
  void set_warm_start(const Eigen::Ref<const VecX>& plan, bool coupled = false) {
    VPC_CHECK_SIZE("VpcController::set_warm_start", "plan (problem().variables())",
                   problem_.variables(), plan.size());
    VPC_CHECK(plan.allFinite(), "VpcController::set_warm_start",
              "plan has a non-finite value; expected the finite plan of an earlier step");
    for (Index i = 0; i < plan.size(); ++i) plan_[static_cast<std::size_t>(i)] = plan(i);
    have_plan_ = true;
    couple_next_ = coupled;
  }

  /// Times a solve was run again because a screened-out row was violated at its point.
  long screening_resolves() const { return screening_resolves_; }
  /// Solves that started with box rows left out, all or the later inputs' (ControllerOptions::
  /// screening_box).
  long box_screened_solves() const { return box_screened_solves_; }
  /// Steps that started from the previous plan unshifted (ControllerOptions::warm_start_unshifted).
  long unshifted_starts() const { return unshifted_starts_; }
  /// Solves done arm by arm and accepted (ControllerOptions::separate_arms).
  long separated_solves() const { return separated_solves_; }
  /// Solves done arm by arm whose joined point violated a coupling row, then solved whole.
  long separated_fallbacks() const { return separated_fallbacks_; }
  /// Solves of the whole problem at once, without the arm-by-arm attempt, because the previous
  /// plan had a coupling row near active (StepResult::coupled).
  long coupled_holds() const { return coupled_holds_; }

  /// Whether a last feasible plan is held (warm start and fallback available).
  bool has_plan() const { return have_plan_; }

  /// @brief One control step at time t from the measured state of every arm.
  /// Never throws for an expected outcome; see StepStatus and CommandSource.
  StepResult step(const std::vector<ArmMeasurement>& measurements, double t) {
    StepResult res;
    step(measurements, t, res);
    return res;
  }

  /// @brief The same step, written into `res`. Reusing one StepResult across steps, a step after
  /// the first allocates nothing in vpc (NLopt's C core still allocates its own work arrays per
  /// run; docs/benchmarks.md).
  void step(const std::vector<ArmMeasurement>& measurements, double t, StepResult& res) {
    const auto start = std::chrono::steady_clock::now();
    res.status = StepStatus::SolverFailure;
    res.source = CommandSource::Zero;
    res.command.resize(static_cast<std::size_t>(problem_.arms()));
    for (Index a = 0; a < problem_.arms(); ++a) {
      res.command[static_cast<std::size_t>(a)].setZero(problem_.task(a).model.dof());
    }
    res.plan.setZero(problem_.variables());
    res.cost = 0.0;
    res.max_violation = 0.0;
    res.terminal_violation = 0.0;
    res.worst_constraint.clear();
    res.evaluations = 0;
    res.coupled = false;
    res.solver_status = SolverStatus::Failure;
    res.nlopt_code = 0;
    res.message.clear();
    if (!valid(measurements, t, &res.message)) {
      res.status = StepStatus::InvalidInput;
      have_plan_ = false;
      res.solve_time_s = seconds_since(start);
      return;
    }
    for (std::size_t a = 0; a < measurements.size(); ++a) {
      q_[a] = measurements[a].q;
      s_[a] = measurements[a].s;
      if (problem_.options().depth == DepthPolicy::Real) {
        z_[a] = measurements[a].z;
      } else {
        z_[a] = problem_.task(static_cast<Index>(a)).z_star;
      }
    }
    problem_.set_state(q_, s_, z_, t);
    bool inside = false;
    try {
      inside = problem_.state_inside(options_.feasibility_tolerance, &res.message);
    } catch (const std::exception& e) {
      // The rows cannot be evaluated at all (e.g. an obstacle's motion function failed).
      res.status = StepStatus::SolverFailure;
      res.message.assign("[vpc] VpcController::step: the constraints cannot be evaluated: ")
          .append(e.what());
      have_plan_ = false;
      res.solve_time_s = seconds_since(start);
      return;
    }
    if (!inside) {
      res.status = StepStatus::StateInfeasible;
      res.message.insert(0, "[vpc] VpcController::step: ");
      have_plan_ = false;
      res.solve_time_s = seconds_since(start);
      return;
    }
    problem_.set_terminal_active(true);
    initial_guess();

    const double budget = options_.solver.max_time_s;
    x_ = x0_;
    solver_.set_max_time(budget);
    SolverOutcome out = run_solver(x_, start);
    bool separated = separated_;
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
        x2_ = violation <= tol ? x_ : x0_;
        solver_.set_max_time(left);
        const SolverOutcome out2 = run_solver(x2_, start);
        solver_.set_max_time(budget);
        res.evaluations += out2.evaluations;
        Eigen::Map<const VecX> xm2(x2_.data(), problem_.variables());
        Index worst2 = -2;
        const double violation2 = recheck(xm2, &worst2);
        problem_.set_terminal_active(true);
        if (violation2 <= tol || violation2 < violation) {
          x_ = x2_;
          out = out2;
          separated = separated_;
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
    // Labels are built only for a violation that matters (building one allocates).
    if (violation > tol) {
      if (worst >= 0) res.worst_constraint = problem_.row_label(worst);
      if (worst == -1) res.worst_constraint = "velocity bound (eq. 13)";
      if (worst == VpcProblem::kPredictionRow) {
        res.worst_constraint = "prediction: a target point behind its camera";
      }
    }

    const bool capped =
        out.status == SolverStatus::MaxTime || out.status == SolverStatus::MaxEvaluations;
    const bool feasible = violation <= tol && !solver_broken && std::isfinite(res.cost);
    couple_next_ = false;
    if (feasible) {
      res.source = CommandSource::Solution;
      plan_ = x_;
      have_plan_ = true;
      // The problem is evaluated at x_ (above). Where the coupled solve ends with a coupling row
      // near active, the arms solved alone at the next step would cross it: measured on §5.3,
      // such steps fell back to the coupled solve. A separated solution may have one near active
      // and the next separated solve still succeed (§5.5): no hold then.
      res.coupled = couple_next_ =
          separable() && !separated && view_.coupling_near_active(options_.screening_margin);
      if (capped) {
        res.status = StepStatus::TimeBudgetHit;
        res.message.append("solver stopped by ")
            .append(to_string(out.status))
            .append("; its point is feasible and applied");
      } else if (problem_.options().terminal && (terminal > tol || terminal_dropped)) {
        res.status = StepStatus::TerminalInfeasible;
        res.message.append(
            "the terminal constraint (eq. 17) cannot be met within the horizon; "
            "applying the best safe input without it");
      } else if (out.status == SolverStatus::Converged) {
        res.status = StepStatus::Solved;
      } else {
        res.status = StepStatus::SolverFailure;
        res.message.append("NLopt: ")
            .append(to_string(out.status))
            .append("; its last point is feasible and applied");
      }
    } else {
      if (capped) {
        res.status = StepStatus::TimeBudgetHit;
      } else if (out.status == SolverStatus::Converged) {
        res.status = StepStatus::Infeasible;
      } else {
        res.status = StepStatus::SolverFailure;
      }
      res.message.append("NLopt: ").append(to_string(out.status));
      if (!out.message.empty()) res.message.append(" (").append(out.message).append(")");
      res.message.append("; largest violation ").append(detail::to_text(violation));
      if (!res.worst_constraint.empty()) res.message.append(" at ").append(res.worst_constraint);
      fallback();
      res.source = fallback_source_;
    }
    if (res.source != CommandSource::Zero) {
      const Eigen::Map<const VecX> plan(plan_.data(), problem_.variables());
      for (Index a = 0; a < problem_.arms(); ++a) {
        res.command[static_cast<std::size_t>(a)] =
            plan.segment(problem_.x_offset(a), problem_.task(a).model.dof());
      }
      res.plan = plan;
    }
    res.solve_time_s = seconds_since(start);
  }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Index of the first non-finite entry of v, or -1.
  static Index first_non_finite(const VecX& v) {
    for (Index i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v(i))) return i;
    }
    return -1;
  }

  // Checks the measurement; builds a message (and allocates) only when it is bad.
  bool valid(const std::vector<ArmMeasurement>& m, double t, std::string* why) const {
    const char* where = "[vpc] VpcController::step: ";
    if (!std::isfinite(t)) {
      *why = std::string(where) + "t = " + detail::to_text(t) + "; expected a finite time in s";
      return false;
    }
    if (static_cast<Index>(m.size()) != problem_.arms()) {
      *why = std::string(where) + "measurements: expected one per arm (" +
             std::to_string(problem_.arms()) + "), got " + std::to_string(m.size());
      return false;
    }
    for (std::size_t a = 0; a < m.size(); ++a) {
      const ArmTask& task = problem_.task(static_cast<Index>(a));
      const auto arm = [&] { return std::string(where) + "arm " + std::to_string(a + 1) + ": "; };
      const auto bad_size = [&](const char* field, Index expected, Index got, const char* what) {
        *why = arm() + field + " has " + std::to_string(got) + " values; expected " +
               std::to_string(expected) + " " + what;
        return false;
      };
      const auto bad_value = [&](const char* field, Index i, double v, const char* expected) {
        *why = arm() + field + "[" + std::to_string(i) + "] = " + detail::to_text(v) +
               "; expected " + expected + " (check the sensor that fills it)";
        return false;
      };
      if (m[a].q.size() != task.model.dof()) {
        return bad_size("q", task.model.dof(), m[a].q.size(), "joint values (rad)");
      }
      if (const Index i = first_non_finite(m[a].q); i >= 0) {
        return bad_value("q", i, m[a].q(i), "a finite joint value");
      }
      if (m[a].s.size() != task.s_star.size()) {
        return bad_size("s", task.s_star.size(), m[a].s.size(),
                        "feature coordinates (X, Y per point)");
      }
      if (const Index i = first_non_finite(m[a].s); i >= 0) {
        return bad_value("s", i, m[a].s(i), "a finite normalised coordinate (target lost?)");
      }
      if (problem_.options().depth == DepthPolicy::Real) {
        if (m[a].z.size() != task.z_star.size()) {
          return bad_size("z", task.z_star.size(), m[a].z.size(),
                          "depths, one per point (real-depth policy)");
        }
        for (Index i = 0; i < m[a].z.size(); ++i) {
          if (!(std::isfinite(m[a].z(i)) && m[a].z(i) > 0)) {
            return bad_value("z", i, m[a].z(i),
                             "a finite depth > 0 m (point in front of the camera)");
          }
        }
      }
    }
    return true;
  }

  // One solve from x (overwritten with the solver's point, in x coordinates): NLopt on the
  // screened rows, then every row checked at its point; rows found violated (with the dropped
  // rows near them) join the working set and NLopt runs again from that point, at most
  // kScreeningRounds times. Without screening, one NLopt run on every row. Where no row coupling
  // two arms is near active, each arm is solved alone first (run_separated), unless the last
  // plan came from the coupled solve with such a row near active (StepResult::coupled).
  SolverOutcome run_solver(std::vector<double>& x, std::chrono::steady_clock::time_point start) {
    separated_ = false;
    const Index n = problem_.variables();
    const Eigen::Map<const VecX> x_start(x.data(), n);
    const bool box = options_.screening_box && warm_guess_;
    try {
      view_.reset(x_start, options_.precondition, options_.precondition_regularization,
                  options_.precondition_damping);
      if (options_.screening) {
        view_.select_near_active(x_start, options_.screening_margin, box);
        if (view_.box_rows_left_out() > 0) ++box_screened_solves_;
      } else {
        view_.select_all();
      }
    } catch (const std::exception& e) {
      SolverOutcome out;
      out.status = SolverStatus::CallbackError;
      out.message = e.what();
      return out;
    }
    int evaluations = 0;
    if (separable() && !view_.coupling_selected()) {
      if (warm_guess_ && couple_next_) {
        ++coupled_holds_;
      } else {
        SolverOutcome out;
        if (run_separated(x, start, out)) return out;
        evaluations = out.evaluations;
        try {  // the coupled solve, from the same start and its own selection
          view_.select_near_active(x_start, options_.screening_margin, box);
        } catch (const std::exception& e) {
          out.status = SolverStatus::CallbackError;
          out.message = e.what();
          return out;
        }
      }
    }
    if (view_.preconditioned()) {
      std::fill(u_.begin(), u_.end(), 0.0);
    } else {
      u_ = x;
    }
    const std::vector<double>& lower =
        view_.preconditioned() ? free_lower_ : problem_.lower_bounds();
    const std::vector<double>& upper =
        view_.preconditioned() ? free_upper_ : problem_.upper_bounds();
    SolverOutcome out = solve_rounds(solver_, u_, x, lower, upper, start);
    out.evaluations += evaluations;
    return out;
  }

  // Each arm solved alone (SolverView::set_block) from x, with its own rows, then the arms'
  // points joined and the rows coupling two arms checked there. Where none of them is violated
  // (beyond the feasibility tolerance), the joined point meets every row, and where the arms'
  // solves converged and no coupling row is active there it is a solution of the whole problem
  // (the coupling rows' multipliers are zero): x becomes it and true is returned. Otherwise x is
  // untouched, `out` holds the evaluations spent, and false sends the caller to the coupled solve.
  // Each arm's SLSQP runs in a space of dof * Np variables instead of the whole problem's, and its
  // dense linear algebra costs about the cube of that (docs/benchmarks.md).
  bool run_separated(std::vector<double>& x,
                     std::chrono::steady_clock::time_point start,
                     SolverOutcome& out) {
    const Index n = problem_.variables();
    out = SolverOutcome{};
    out.status = SolverStatus::Converged;
    int evaluations = 0;
    joined_ = x;
    bool broken = false;
    for (Index a = 0; a < problem_.arms() && !broken; ++a) {
      const std::size_t k = static_cast<std::size_t>(a);
      view_.set_block(a);
      const Index off = problem_.x_offset(a), nb = view_.block_variables();
      problem_.set_difference_columns(off, nb);
      std::fill(arm_u_[k].begin(), arm_u_[k].end(), 0.0);
      arm_x_ = x;
      NloptSolver& solver = *arm_solvers_[k];
      solver.set_max_time(std::max(options_.solver.max_time_s - seconds_since(start), 1e-6));
      const SolverOutcome o =
          solve_rounds(solver, arm_u_[k], arm_x_, arm_free_lower_[k], arm_free_upper_[k], start);
      evaluations += o.evaluations;
      std::copy(arm_x_.begin() + off, arm_x_.begin() + off + nb, joined_.begin() + off);
      if (severity(o.status) > severity(out.status)) {
        out.status = o.status;
        out.nlopt_code = o.nlopt_code;
        out.message = o.message;
      }
      out.f += o.f;
      broken = is_broken(o.status);
    }
    view_.set_block(-1);
    problem_.set_difference_columns(0, n);
    out.evaluations = evaluations;
    if (broken) return false;
    bool violated = true;
    try {
      violated = view_.coupling_violated(Eigen::Map<const VecX>(joined_.data(), n),
                                         options_.feasibility_tolerance);
    } catch (const std::exception&) {
      violated = true;  // the coupled solve meets the error again and reports it
    }
    if (violated) {
      ++separated_fallbacks_;
      return false;
    }
    x = joined_;
    separated_ = true;
    ++separated_solves_;
    return true;
  }

  // Whether a step may solve the arms one by one (ControllerOptions::separate_arms).
  bool separable() const {
    return options_.separate_arms && options_.screening && options_.precondition &&
           problem_.arms() > 1;
  }

  static bool is_broken(SolverStatus s) {
    return s == SolverStatus::CallbackError || s == SolverStatus::InvalidArguments ||
           s == SolverStatus::OutOfMemory;
  }
  // Which of two arms' outcomes the joined solve reports: the worse one.
  static int severity(SolverStatus s) {
    if (is_broken(s)) return 5;
    switch (s) {
      case SolverStatus::MaxTime:
        return 4;
      case SolverStatus::MaxEvaluations:
        return 3;
      case SolverStatus::Failure:
        return 2;
      case SolverStatus::RoundoffLimited:
        return 1;
      default:
        return 0;
    }
  }

  // NLopt from u with the view's current selection, then the rounds of screening: the point
  // (x coordinates, into the box and its first input inside the joint limits) is written to x
  // after each run; a row left out and found violated, or the guard found binding, brings the
  // rows near active into the selection and NLopt runs again from u.
  SolverOutcome solve_rounds(NloptSolver& solver,
                             std::vector<double>& u,
                             std::vector<double>& x,
                             const std::vector<double>& lower,
                             const std::vector<double>& upper,
                             std::chrono::steady_clock::time_point start) {
    const Index n = problem_.variables();
    SolverOutcome out;
    int evaluations = 0;
    for (int round = 0;; ++round) {
      out = solver.solve(view_, u, lower, upper);
      evaluations += out.evaluations;
      view_.to_x(u.data(), xv_);
      if (!xv_.allFinite()) break;
      // The bounds of eq. (13) are rows when preconditioned, met by SLSQP only to its tolerance:
      // project the point onto the box (a move of that tolerance), so that the applied command is
      // never outside it; every constraint is then re-checked at the projected point.
      for (Index i = 0; i < n; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        x[k] = std::min(std::max(xv_(i), problem_.lower_bounds()[k]), problem_.upper_bounds()[k]);
      }
      limit_first_input(x);
      if (!options_.screening || is_broken(out.status) || round + 1 >= kScreeningRounds) break;
      const double left = options_.solver.max_time_s - seconds_since(start);
      if (left <= 1e-4) break;
      Index added = 0;
      try {
        // The point is a solution of the whole problem unless a left-out row is violated or
        // the guard row aggregating them bound it (then rows near active join and it re-solves).
        const bool guard_bound =
            view_.guard_value(xv_) > -std::max(kGuardSlack * options_.screening_margin, 1e-6);
        if (!guard_bound && !view_.dropped_violated(xv_, options_.feasibility_tolerance)) break;
        added = view_.add_near_active(xv_, options_.screening_margin);
      } catch (const std::exception&) {
        break;  // the re-check of step() reports it
      }
      if (added == 0) break;
      ++screening_resolves_;
      solver.set_max_time(left);
    }
    solver.set_max_time(options_.solver.max_time_s);
    out.evaluations = evaluations;
    return out;
  }

  // The joint-limit rows of eq. (14) are met by SLSQP only to its tolerance, and the applied
  // command is the first input: move it so that q0 + T_s u0 is inside the limits of every
  // non-continuous joint, then inside the velocity box again (which wins, so the applied velocity
  // bound always holds). It is a no-op for a point already inside, and moves a point the re-check
  // would accept by at most feasibility_tolerance / T_s; every constraint is re-checked
  // afterwards at the moved point. Used on the solver's point, the initial guess and the
  // fallback plan, so that every applied command keeps the next joint state inside.
  void limit_first_input(std::vector<double>& x) const {
    if (!problem_.options().joint_limits) return;
    const double dt = problem_.options().dt;
    for (Index a = 0; a < problem_.arms(); ++a) {
      const ArmModel<double>& model = problem_.task(a).model;
      const VecX& q0 = q_[static_cast<std::size_t>(a)];
      const Index off = problem_.x_offset(a);
      for (Index i = 0; i < model.dof(); ++i) {
        if (model.is_continuous(i)) continue;
        const std::size_t k = static_cast<std::size_t>(off + i);
        const double q1 = q0(i) + dt * x[k];
        if (q1 > model.upper_limits()(i)) {
          x[k] = (model.upper_limits()(i) - q0(i)) / dt;
        } else if (q1 < model.lower_limits()(i)) {
          x[k] = (model.lower_limits()(i) - q0(i)) / dt;
        }
        x[k] = std::min(std::max(x[k], problem_.lower_bounds()[k]), problem_.upper_bounds()[k]);
      }
    }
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

  // x0_ = the last plan shifted by one step (the last input repeated), inside the bounds, with its
  // first input inside the joint limits, or that plan unshifted when it is the better start
  // (warm_start_unshifted); zero without a plan.
  void initial_guess() {
    const Index np = problem_.options().horizon;
    std::fill(x0_.begin(), x0_.end(), 0.0);
    warm_guess_ = options_.warm_start && have_plan_;
    if (!warm_guess_) {
      limit_first_input(x0_);
      return;
    }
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
    limit_first_input(x0_);
    if (options_.warm_start_unshifted) prefer_unshifted();
  }

  // Replaces x0_ (the shifted plan) by the last plan unshifted (inside the bounds, its first input
  // inside the joint limits) when that one meets every row (terminal rows aside, as at the
  // re-check) and the shifted one does not, or both do and it costs less. Two evaluations
  // without gradients.
  void prefer_unshifted() {
    const std::size_t nx = plan_.size();
    for (std::size_t k = 0; k < nx; ++k) {
      unshifted_[k] =
          std::min(std::max(plan_[k], problem_.lower_bounds()[k]), problem_.upper_bounds()[k]);
    }
    limit_first_input(unshifted_);
    const double tol = options_.feasibility_tolerance;
    const auto judge = [&](const std::vector<double>& x, double* cost) {
      Index worst = -2;
      const double v = recheck(Eigen::Map<const VecX>(x.data(), problem_.variables()), &worst);
      *cost = std::isfinite(v) && std::isfinite(problem_.cost())
                  ? problem_.cost()
                  : std::numeric_limits<double>::infinity();
      return v <= tol;
    };
    double shifted_cost = 0.0, unshifted_cost = 0.0;
    const bool shifted_ok = judge(x0_, &shifted_cost);
    const bool unshifted_ok = judge(unshifted_, &unshifted_cost);
    if (unshifted_ok && (!shifted_ok || unshifted_cost < shifted_cost)) {
      x0_ = unshifted_;
      ++unshifted_starts_;
    }
  }

  // The remainder of the last feasible plan if it is still feasible from this state, else zero.
  void fallback() {
    fallback_source_ = CommandSource::Zero;
    if (!have_plan_) return;
    const Index np = problem_.options().horizon;
    std::vector<double>& shifted = shifted_;
    std::fill(shifted.begin(), shifted.end(), 0.0);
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
    limit_first_input(shifted);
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
  static constexpr int kScreeningRounds = 3;
  static constexpr double kGuardSlack = 0.1;  // guard within 10 % of the margin (or 1e-6): binds
  detail::SolverView view_;
  NloptSolver solver_;
  ControllerOptions options_;
  std::vector<double> x_, x0_, x2_, plan_, shifted_, unshifted_, u_, free_lower_, free_upper_;
  VecX xv_;
  bool have_plan_ = false;
  bool warm_guess_ = false;  // x0_ comes from a plan: the box rows may be left out (screening)
  long screening_resolves_ = 0;
  long box_screened_solves_ = 0;
  long unshifted_starts_ = 0;
  long separated_solves_ = 0;
  long separated_fallbacks_ = 0;
  long coupled_holds_ = 0;
  bool couple_next_ = false;  // the last plan had a coupling row near active (StepResult::coupled)
  bool separated_ = false;    // the last run_solver's point is the joined point of the arms' solves
  // Separated solves: one solver and one u per arm, the joined point, one arm's point.
  std::vector<std::unique_ptr<NloptSolver>> arm_solvers_;
  std::vector<std::vector<double>> arm_u_, arm_free_lower_, arm_free_upper_;
  std::vector<double> joined_, arm_x_;
  CommandSource fallback_source_ = CommandSource::Zero;
  std::vector<VecX> q_, s_, z_;
};

}  // namespace vpc
