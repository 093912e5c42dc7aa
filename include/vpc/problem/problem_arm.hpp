/// @file
/// @brief One arm of VpcProblem (internal): its task, its measured state, its predictor and the
/// work space of its evaluations.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>
#include <vpc/problem/evaluation.hpp>
#include <vpc/problem/move_blocking.hpp>
#include <vpc/problem/vpc_options.hpp>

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
                             Index r) const;

  /// Its image-bound rows (eq. 15) from row r of ev over the horizon: S - S_max and S_min - S per
  /// predicted feature, with their gradients in its Nc free inputs. Returns the row after them.
  Index add_image_rows(
      const VpcOptions& o, Index nc, bool with_gradients, Evaluation& ev, Index r) const;

  /// Its terminal row (eq. 17), row r of ev, in the smooth form of |e| <= delta:
  /// sqrt(|e|^2 + eps^2) - sqrt(delta^2 + eps^2) <= 0, the same set, differentiable at e = 0 and
  /// with a gradient bounded by the sensitivity. `e` keeps the last predicted feature error.
  void set_terminal_row(
      const VpcOptions& o, Index nc, double eps, bool with_gradients, Evaluation& ev, Index r);

  /// The input-rate term rho sum_{b>=1} |u_b - u_{b-1}|^2 over the arm's Nc free inputs xa,
  /// added into `share`, its gradient into g (contiguous) if not null.
  void add_rate_term(
      const Eigen::Ref<const VecX>& xa, double rho, Index nc, double& share, double* g) const;
  /// The exact Hessian of rate_term(), 2 rho D^T D, added into H at x_offset.
  void add_rate_hessian(double rho, Index nc, MatX& H) const;

  /// @brief The limit-push term at the last prediction: w (margin - d)^2 for every predicted
  /// joint of a limited joint whose distance d to a bound of its row (its limits, joint_margin
  /// inside) is below the margin; its gradient in the arm's free inputs added into g (contiguous)
  /// if not null, with dQ(k+j+1)/du_b = T_s uses(b, j).
  double limit_push(const LimitPush& p, const MoveBlocking& blocking, double* g) const;
  /// The exact Hessian of limit_push() in the free inputs, added into H at x_offset.
  void limit_push_hessian(const LimitPush& p, const MoveBlocking& blocking, MatX& H) const;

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
  MatX J_free;                // sensitivities in the free inputs (Nc < Np only)
  VecX drift;                 // the target's image velocity (set_feature_drift())
  double image_weight = 1.0;  // of the image term of eq. (11) (VpcProblem::set_image_weight())
  bool blocked, moving = false;
  bool predicted = false, predicted_gradients = false;
  PredictionStatus status = PredictionStatus::Ok;

 private:
  // How far joint i at q is inside the push margin of its rows (0 outside it, and for a
  // continuous joint), and on which side (+1 the upper bound, -1 the lower one).
  double push_depth(const LimitPush& p, Index i, double q, double* sign) const;
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/problem/problem_arm.hxx>
#endif
