/// @file
/// @brief The task of one control step: the arms and their targets (ArmTask) and the quantities
/// of the optimal control problem of eq. (10)-(18) (VpcOptions), with their validation.
///
/// VpcOptions{} is the configuration behind the project's section 5.2-5.5 results: the paper's
/// figures (Np = 5, T_s = 50 ms, 0.2 / 5 rad/s, image bounds +-4, d_min = 0.1 m, local RK4 with
/// z*, every input free) plus two small terms of the cost that make the receding-horizon solves
/// converge in a few iterations. The paper's literal problem is vpc::paper_exact()
/// (control/controller_options.hpp).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpc/constraints/pair_rules.hpp>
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
  int control_horizon = 0;  ///< Nc, 0 <= Nc <= Np: the free inputs; input j >= Nc repeats
                            ///< input Nc - 1 (move blocking). 0: every input free (Nc = Np),
                            ///< the paper's problem.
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
  DepthPolicy depth = DepthPolicy::Desired;           ///< depth used by the predictor (z*).
  bool joint_limits = true;                           ///< eq. (14) on every predicted state.
  bool image_bounds = true;                           ///< eq. (15) on every predicted feature.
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
inline void validate(const VpcOptions& o) {
  const char* w = "VpcOptions";
  VPC_CHECK(o.horizon >= 1, w, "horizon = " + std::to_string(o.horizon) + "; expected >= 1");
  VPC_CHECK(o.control_horizon >= 0 && o.control_horizon <= o.horizon, w,
            "control_horizon = " + std::to_string(o.control_horizon) + "; expected 1 .. horizon (" +
                std::to_string(o.horizon) + "), or 0 for every input free");
  VPC_CHECK(std::isfinite(o.dt) && o.dt > 0, w,
            "dt = " + to_text(o.dt) + "; expected a finite period > 0 s");
  VPC_CHECK(std::isfinite(o.velocity_bound_first) && o.velocity_bound_first > 0, w,
            "velocity_bound_first = " + to_text(o.velocity_bound_first) +
                "; expected a finite value > 0 rad/s");
  VPC_CHECK(std::isfinite(o.velocity_bound_later) && o.velocity_bound_later > 0, w,
            "velocity_bound_later = " + to_text(o.velocity_bound_later) +
                "; expected a finite value > 0 rad/s");
  VPC_CHECK(o.image_min.allFinite() && o.image_max.allFinite() &&
                (o.image_min.array() < o.image_max.array()).all(),
            w, "image bounds: expected finite image_min < image_max in X and Y");
  VPC_CHECK(std::isfinite(o.d_min) && o.d_min >= 0, w,
            "d_min = " + to_text(o.d_min) + "; expected a finite value >= 0 m");
  VPC_CHECK(
      std::isfinite(o.terminal_tolerance) && o.terminal_tolerance >= 0, w,
      "terminal_tolerance = " + to_text(o.terminal_tolerance) + "; expected a finite value >= 0");
  VPC_CHECK(std::isfinite(o.input_weight) && o.input_weight >= 0, w,
            "input_weight = " + to_text(o.input_weight) + "; expected a finite value >= 0");
  VPC_CHECK(
      std::isfinite(o.input_rate_weight) && o.input_rate_weight >= 0, w,
      "input_rate_weight = " + to_text(o.input_rate_weight) + "; expected a finite value >= 0");
  VPC_CHECK(std::isfinite(o.link_radius) && o.link_radius >= 0, w,
            "link_radius = " + to_text(o.link_radius) + "; expected a finite value >= 0");
  VPC_CHECK(std::isfinite(o.self_d_min) && o.self_d_min >= 0, w,
            "self_d_min = " + to_text(o.self_d_min) + "; expected a finite value >= 0 m");
  VPC_CHECK(std::isfinite(o.joint_noise_std) && o.joint_noise_std >= 0, w,
            "joint_noise_std = " + to_text(o.joint_noise_std) +
                "; expected a finite standard deviation >= 0 rad (0: exact joints)");
}

/// @brief Checks one arm's target against the options (arm is 0-based, for the message).
/// @throws vpc::InvalidArgument for a target of the wrong size, not finite, outside the image
/// bounds, or with a depth that is not > 0.
inline void validate_target(
    const char* where, Index arm, const VecX& s_star, const VecX& z_star, const VpcOptions& o) {
  const std::string a = "arm " + std::to_string(arm + 1) + ": ";
  VPC_CHECK(s_star.size() >= 2 && s_star.size() % 2 == 0, where,
            a + "s_star has " + std::to_string(s_star.size()) +
                " values; expected 2 per target point (X, Y), at least one point");
  VPC_CHECK_SIZE(where, (a + "z_star (one depth per target point)").c_str(), s_star.size() / 2,
                 z_star.size());
  VPC_CHECK(s_star.allFinite(), where, a + "s_star is not finite");
  if (o.image_bounds) {
    for (Index f = 0; f < s_star.size(); ++f) {
      VPC_CHECK(s_star(f) >= o.image_min(f % 2) && s_star(f) <= o.image_max(f % 2), where,
                a + "s_star[" + std::to_string(f) + "] = " + to_text(s_star(f)) +
                    " is outside the image bounds [" + to_text(o.image_min(f % 2)) + ", " +
                    to_text(o.image_max(f % 2)) +
                    "]: the target can never be reached; move the target or widen the bounds");
    }
  }
  VPC_CHECK(z_star.allFinite() && (z_star.array() > 0).all(), where,
            a + "z_star: expected finite depths > 0 m");
}

/// Nc of the options: control_horizon, or the horizon where it is 0.
inline Index free_inputs(const VpcOptions& o) {
  return o.control_horizon == 0 ? o.horizon : o.control_horizon;
}

/// @throws vpc::InvalidArgument for no arm, a bad target, or arms without a common base frame.
inline void validate(const std::vector<ArmTask>& tasks, const VpcOptions& o) {
  const char* w = "VpcProblem";
  VPC_CHECK(!tasks.empty(), w, "no arm; expected at least one ArmTask");
  for (std::size_t a = 0; a < tasks.size(); ++a) {
    const ArmTask& t = tasks[a];
    validate_target(w, static_cast<Index>(a), t.s_star, t.z_star, o);
    VPC_CHECK(t.model.base_link() == tasks[0].model.base_link() || !t.model.at_origin() ||
                  !tasks[0].model.at_origin(),
              w,
              "arm " + std::to_string(a + 1) + ": base link '" + t.model.base_link() +
                  "' differs from arm 1's '" + tasks[0].model.base_link() +
                  "' and neither arm is placed; expected one common base frame F_b, or each "
                  "arm's base placed in it (ArmModel::placed(world_T_base))");
    const double margin = kNoiseSigmas * o.joint_noise_std;  // VpcProblem::joint_margin()
    for (Index i = 0; o.joint_limits && margin > 0 && i < t.model.dof(); ++i) {
      const double lo = t.model.lower_limits()(i), hi = t.model.upper_limits()(i);
      VPC_CHECK(t.model.is_continuous(i) || 2.0 * margin < hi - lo, w,
                "arm " + std::to_string(a + 1) +
                    ": joint_noise_std = " + to_text(o.joint_noise_std) + " rad keeps " +
                    to_text(margin) + " rad inside each limit, which leaves no " +
                    "room inside joint " + t.model.joint_name(i) + "'s limits [" + to_text(lo) +
                    ", " + to_text(hi) + "]; expected a noise below " +
                    to_text((hi - lo) / (2.0 * kNoiseSigmas)) + " rad");
    }
  }
}

}  // namespace detail
}  // namespace vpc
