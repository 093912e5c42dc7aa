/// @file
/// @brief One arm of VpcProblem (internal): its task, its measured state, its predictor and the
/// work space of its evaluations.
#pragma once

#include <utility>

#include <vpc/control/vpc_options.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>

namespace vpc::detail {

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
};

}  // namespace vpc::detail
