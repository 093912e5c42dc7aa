/// @file
/// @brief The task of one control step: the arms and their targets (ArmTask) and the quantities
/// of the optimal control problem of eq. (10)-(18) (VpcOptions), with their validation.
///
/// VpcOptions{} is the library's controller: the paper's figures (Np = 5, T_s = 50 ms, 0.2 / 5
/// rad/s, image bounds +-4, d_min = 0.1 m, local RK4) with the measured depth, 3 free inputs
/// (the later two repeat the third) and two small terms of the cost that make the receding-horizon
/// solves converge in a few iterations. The section 5.2-5.5 scenario files keep the paper's z* and
/// every input free; the paper's literal problem is vpc::paper_exact()
/// (control/controller_options.hpp).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpc/constraints/pair_rules.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>

namespace vpc {

/// One controlled arm: its model, the target it must reach in its camera's image.
struct ArmTask {
  /// The arm `model`, its target S* and z*, and (optionally) its link pairs left out of
  /// self-collision.
  ArmTask(ArmModel<double> model_,
          VecX s_star_,
          VecX z_star_,
          std::optional<std::vector<DisabledPair>> self_disabled_ = std::nullopt)
      : model(std::move(model_)),
        s_star(std::move(s_star_)),
        z_star(std::move(z_star_)),
        self_disabled(std::move(self_disabled_)) {}

  ArmModel<double> model;  ///< chain from its base link (placed in F_b by the model's
                           ///< world_T_base()) to the camera frame.
  VecX s_star;             ///< desired features S* (2N, normalised).
  VecX z_star;             ///< desired depths z* of the N points (metres, > 0).
  /// The URDF link pairs of this arm never checked for self-collision (an SRDF's
  /// disable_collisions list, parsers/srdf.hpp); empty: computed from the model
  /// (geometry/self_collision.hpp).
  std::optional<std::vector<DisabledPair>> self_disabled;
};

/// @brief The quantities of the problem of eq. (10)-(18): horizon, period, bounds, distances,
/// cost weights, then the model and which constraint groups are on.
struct VpcOptions {
  int horizon = 5;          ///< Np >= 1: predicted states, over which cost and rows run.
  int control_horizon = 3;  ///< Nc, 0 <= Nc <= Np: the free inputs; input j >= Nc repeats
                            ///< input Nc - 1 (move blocking). 0: every input free (Nc = Np),
                            ///< the paper's problem. 3: 3/5 of the paper's variables, and a
                            ///< step 0.7-0.8 times as long (docs/controller.md, "Defaults").
  double dt = 0.05;         ///< T_s, seconds, > 0.
  double velocity_bound_first = 0.2;  ///< |dq| bound on the first input, rad/s (eq. 13), > 0.
  double velocity_bound_later = 5.0;  ///< |dq| bound on the later inputs, rad/s (eq. 13), > 0.
  Vec2 image_min = Vec2(-4.0, -4.0);  ///< S_min (X, Y), normalised (eq. 15).
  Vec2 image_max = Vec2(4.0, 4.0);    ///< S_max (X, Y), normalised (eq. 15).
  double d_min = 0.1;                 ///< smallest allowed distance, metres, >= 0 (eq. 16).
  double terminal_tolerance = 0.5;    ///< delta_tc: bound on |S(k+Np) - S*| per camera (eq. 17).
  double input_weight = 1e-7;         ///< lambda of lambda |x|^2 added to eq. (11), >= 0: makes
                                      ///< the minimiser unique along the arms' redundancy.
  double input_rate_weight = 1e-4;    ///< rho of rho sum_{j>=1} |u_j - u_{j-1}|^2 per arm added
                                      ///< to eq. (11), >= 0: ties the later inputs to the first;
                                      ///< zero on a constant plan, so the goal is unchanged.
  PredictionModel model = PredictionModel::LocalRK4;  ///< predictor (paper section 5: local RK4).
  /// Depth used by the predictor: each point's measured depth (ArmMeasurement::z), which
  /// predicts a camera's turn out of its image plane where z* does not; Desired: the target's z*,
  /// the paper's section 5 model, for a camera that measures no depth.
  DepthPolicy depth = DepthPolicy::Real;
  bool joint_limits = true;        ///< eq. (14) on every predicted state.
  bool image_bounds = true;        ///< eq. (15) on every predicted feature.
  bool arm_distances = true;       ///< eq. (16) between every link pair of different arms.
  bool obstacle_distances = true;  ///< eq. (16) between every link and every obstacle.
  bool terminal = true;            ///< eq. (17) on the last predicted state.
  CollisionModel collision_model = CollisionModel::Capsules;  ///< the shapes of eq. (16).
  double link_radius = 0.0;  ///< radius of the paper's segments, metres (0: bare segments).
  /// Rows between the links of one arm that can meet (with the robot's own shapes; the pairs
  /// checked are ArmTask::self_disabled's complement, or computed from the model).
  bool self_collision = true;
  double self_d_min = 0.0;  ///< clearance between two links of one arm, metres, >= 0.
  /// Clearances per pair (links of two arms, of one arm, or a link and an obstacle) and pairs left
  /// out (a base link on its table), later rules first (constraints/pair_rules.hpp).
  std::vector<PairRule> clearances;
  /// Standard deviation of the noise on each measured joint, rad, >= 0 (independent per joint
  /// and per measurement). The rows then keep every predicted joint detail::kNoiseSigmas (5) of
  /// it inside its limits and every distance 5 of its own deviation above d_min, so that the true
  /// state meets eq. (14) and (16) although the plan starts from the noisy one; the check of the
  /// measured state allows as much beyond (VpcProblem::joint_margin(), distance_margins()).
  /// 0: exact joints, the paper's rows.
  double joint_noise_std = 0.0;
};

namespace detail {

/// VpcOptions::joint_noise_std: the margins are this many standard deviations (a true state
/// beyond a limit then has a probability of about 3e-7 per row at a step where it is active).
inline constexpr double kNoiseSigmas = 5.0;

/// @throws vpc::InvalidArgument naming the first option out of its range.
VPC_INLINE void validate(const VpcOptions& o);

/// @brief Checks one arm's target against the options (arm is 0-based, for the message).
/// @throws vpc::InvalidArgument for a target of the wrong size, not finite, outside the image
/// bounds, or with a depth that is not > 0.
VPC_INLINE void validate_target(
    const char* where, Index arm, const VecX& s_star, const VecX& z_star, const VpcOptions& o);

/// Nc of the options: control_horizon, or the horizon where it is 0.
inline Index free_inputs(const VpcOptions& o) {
  return o.control_horizon == 0 ? o.horizon : o.control_horizon;
}

/// @throws vpc::InvalidArgument for no arm, a bad target, or arms without a common base frame.
VPC_INLINE void validate(const std::vector<ArmTask>& tasks, const VpcOptions& o);

}  // namespace detail
}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/problem/vpc_options.hxx>
#endif
