/// @file
/// @brief One arm of VpcProblem (internal): its task, its measured state, its predictor and the
/// work space of its evaluations.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

#include <vpc/control/evaluation.hpp>
#include <vpc/control/move_blocking.hpp>
#include <vpc/control/vpc_options.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>

namespace vpc::detail {

/// The limit-push term of VpcProblem::set_limit_push(): its weight w and margin, the joint rows'
/// noise margin (VpcProblem::joint_margin()), the horizon and the period.
struct LimitPush {
  double weight = 0.0, margin = 0.0, joint_margin = 0.0;
  Index horizon = 1;
  double dt = 0.0;
};

/// One arm of VpcProblem: its task, predictor and work space. The predictor integrates the Np
/// applied inputs (`applied`); `jacobian()` is its sensitivity in the arm's Nc free inputs.
struct ProblemArm {
  ProblemArm(ArmTask t, Index np, Index nc)
      : task(std::move(t)),
        predictor(task.model, task.s_star.size() / 2, np),
        step_data(task.model),
        q0(VecX::Zero(task.model.dof())),
        s0(task.s_star),
        z0(task.z_star),
        e(task.s_star.size()),
        applied(VecX::Zero(task.model.dof() * np)),
        predicted_x(VecX::Zero(task.model.dof() * nc)),
        J_free(nc < np ? MatX::Zero(task.s_star.size() * np, task.model.dof() * nc) : MatX()),
        drift(VecX::Zero(task.s_star.size())),
        blocked(nc < np) {}
  const MatX& jacobian() const { return blocked ? J_free : predictor.jacobian(); }

  /// Its joint-limit rows (eq. 14) from row r of ev over the horizon: q - (q_max - margin) and
  /// (q_min + margin) - q per non-continuous joint, with their gradients in its inputs. Returns
  /// the row after them.
  Index add_joint_limit_rows(const VpcOptions& o,
                             const MoveBlocking& blocking,
                             double margin,
                             bool with_gradients,
                             Evaluation& ev,
                             Index r) const {
    const Index n = task.model.dof(), np = o.horizon, nc = blocking.control_horizon();
    const VecX& Q = predictor.joints();
    for (Index j = 0; j < np; ++j) {
      for (Index i = 0; i < n; ++i) {
        if (task.model.is_continuous(i)) continue;
        ev.c(r) = Q(j * n + i) - (task.model.upper_limits()(i) - margin);
        ev.c(r + 1) = (task.model.lower_limits()(i) + margin) - Q(j * n + i);
        for (Index b = 0; with_gradients && b < nc; ++b) {
          const double d = o.dt * static_cast<double>(blocking.uses(b, j));
          ev.J(r, x_offset + b * n + i) = d;
          ev.J(r + 1, x_offset + b * n + i) = -d;
        }
        r += 2;
      }
    }
    return r;
  }

  /// Its image-bound rows (eq. 15) from row r of ev over the horizon: S - S_max and S_min - S per
  /// predicted feature, with their gradients in its Nc free inputs. Returns the row after them.
  Index add_image_rows(
      const VpcOptions& o, Index nc, bool with_gradients, Evaluation& ev, Index r) const {
    const Index n = task.model.dof(), m = task.s_star.size();
    const VecX& S = predictor.features();
    for (Index j = 0; j < o.horizon; ++j) {
      for (Index f = 0; f < m; ++f) {
        ev.c(r) = S(j * m + f) - o.image_max(f % 2);
        ev.c(r + 1) = o.image_min(f % 2) - S(j * m + f);
        if (with_gradients) {
          ev.J.row(r).segment(x_offset, n * nc) = jacobian().row(j * m + f);
          ev.J.row(r + 1).segment(x_offset, n * nc) = -jacobian().row(j * m + f);
        }
        r += 2;
      }
    }
    return r;
  }

  /// Its terminal row (eq. 17), row r of ev, in the smooth form of |e| <= delta:
  /// sqrt(|e|^2 + eps^2) - sqrt(delta^2 + eps^2) <= 0, the same set, differentiable at e = 0 and
  /// with a gradient bounded by the sensitivity. `e` keeps the last predicted feature error.
  void set_terminal_row(
      const VpcOptions& o, Index nc, double eps, bool with_gradients, Evaluation& ev, Index r) {
    const Index n = task.model.dof(), m = task.s_star.size(), np = o.horizon;
    e = predictor.features().segment((np - 1) * m, m) - task.s_star;
    const double norm = std::sqrt(e.squaredNorm() + eps * eps);
    const double delta = o.terminal_tolerance;
    ev.c(r) = norm - std::sqrt(delta * delta + eps * eps);
    if (with_gradients) {
      ev.J.row(r).segment(x_offset, n * nc).noalias() =
          (1.0 / norm) * e.transpose() * jacobian().middleRows((np - 1) * m, m);
    }
  }

  /// The input-rate term rho sum_{b>=1} |u_b - u_{b-1}|^2 over the arm's Nc free inputs xa,
  /// added into `share`, its gradient into g (contiguous) if not null.
  void add_rate_term(
      const Eigen::Ref<const VecX>& xa, double rho, Index nc, double& share, double* g) const {
    const Index n = task.model.dof();
    for (Index j = 1; rho > 0.0 && j < nc; ++j) {
      const auto d = xa.segment(j * n, n) - xa.segment((j - 1) * n, n);
      share += rho * d.squaredNorm();
      if (g == nullptr) continue;
      Eigen::Map<VecX>(g + j * n, n) += 2.0 * rho * d;
      Eigen::Map<VecX>(g + (j - 1) * n, n) -= 2.0 * rho * d;
    }
  }
  /// The exact Hessian of rate_term(), 2 rho D^T D, added into H at x_offset.
  void add_rate_hessian(double rho, Index nc, MatX& H) const {
    const Index n = task.model.dof();
    for (Index j = 1; rho > 0.0 && j < nc; ++j) {
      const Index b = x_offset + j * n, c = b - n;
      for (Index i = 0; i < n; ++i) {
        H(b + i, b + i) += 2.0 * rho;
        H(c + i, c + i) += 2.0 * rho;
        H(b + i, c + i) -= 2.0 * rho;
        H(c + i, b + i) -= 2.0 * rho;
      }
    }
  }

  /// @brief The limit-push term at the last prediction: w (margin - d)^2 for every predicted
  /// joint of a limited joint whose distance d to a bound of its row (its limits, joint_margin
  /// inside) is below the margin; its gradient in the arm's free inputs added into g (contiguous)
  /// if not null, with dQ(k+j+1)/du_b = T_s uses(b, j).
  double limit_push(const LimitPush& p, const MoveBlocking& blocking, double* g) const {
    const Index n = task.model.dof(), nc = blocking.control_horizon();
    double term = 0.0;
    for (Index j = 0; j < p.horizon; ++j) {
      for (Index i = 0; i < n; ++i) {
        double sign = 0.0;
        const double depth = push_depth(p, i, predictor.joints()(j * n + i), &sign);
        term += p.weight * depth * depth;
        for (Index b = 0; g != nullptr && depth > 0.0 && b < nc; ++b) {
          g[b * n + i] +=
              2.0 * p.weight * depth * sign * p.dt * static_cast<double>(blocking.uses(b, j));
        }
      }
    }
    return term;
  }
  /// The exact Hessian of limit_push() in the free inputs, added into H at x_offset.
  void limit_push_hessian(const LimitPush& p, const MoveBlocking& blocking, MatX& H) const {
    const Index n = task.model.dof(), nc = blocking.control_horizon();
    for (Index j = 0; j < p.horizon; ++j) {
      for (Index i = 0; i < n; ++i) {
        double sign = 0.0;
        if (push_depth(p, i, predictor.joints()(j * n + i), &sign) <= 0.0) continue;
        for (Index b = 0; b < nc; ++b) {
          for (Index c = 0; c < nc; ++c) {
            H(x_offset + b * n + i, x_offset + c * n + i) +=
                2.0 * p.weight * p.dt * p.dt *
                static_cast<double>(blocking.uses(b, j) * blocking.uses(c, j));
          }
        }
      }
    }
  }

  ArmTask task;
  FeaturePredictor<double> predictor;
  ArmData<double> step_data;
  Index x_offset = 0, q_offset = 0;
  VecX q0, s0, z0;
  VecX e;        // feature error of one predicted step (work space)
  VecX applied;  // the Np applied inputs of the last prediction
  // The last prediction: its free inputs, whether it has sensitivities, its status; invalid
  // after set_state() and set_target().
  VecX predicted_x;
  MatX J_free;  // sensitivities in the free inputs (Nc < Np only)
  VecX drift;   // the target's image velocity (set_feature_drift())
  bool blocked, moving = false;
  bool predicted = false, predicted_gradients = false;
  PredictionStatus status = PredictionStatus::Ok;

 private:
  // How far joint i at q is inside the push margin of its rows (0 outside it, and for a
  // continuous joint), and on which side (+1 the upper bound, -1 the lower one).
  double push_depth(const LimitPush& p, Index i, double q, double* sign) const {
    if (task.model.is_continuous(i)) return 0.0;
    const double up = p.margin - (task.model.upper_limits()(i) - p.joint_margin - q);
    const double lo = p.margin - (q - task.model.lower_limits()(i) - p.joint_margin);
    *sign = up >= lo ? 1.0 : -1.0;
    return std::max({up, lo, 0.0});
  }
};

}  // namespace vpc::detail
