/// @file
/// @brief The paper's optimal control problem over the horizon (eq. 10-18): the decision vector,
/// the cost (eq. 11), every constraint row (eq. 13-17) and their exact gradients, for any number
/// of arms. No solver here: solver/nlopt_solver.hpp solves it, control/vpc_controller.hpp runs it.
///
/// Decision vector x: the Nc free joint velocities of every arm (problem/move_blocking.hpp),
/// arm-major then step-major: x = [u_1(0), ..., u_1(Nc-1), u_2(0), ...]; input j of the horizon
/// applies u(min(j, Nc-1)).
///
/// Reading of the cost (eq. 11): with Np inputs dq(k) ... dq(k+Np-1) the model predicts Np states
/// S(k+1) ... S(k+Np). The paper sums from k+1 to k+Np-1 and puts the terminal constraint on
/// S(k+Np-1), which would leave the last input without any effect on the cost. We read its horizon
/// as the Np predicted states: the cost sums S(k+1) ... S(k+Np) and the terminal constraint holds
/// at S(k+Np), the last predicted state.
#pragma once

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpc/constraints/collision.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>
#include <vpc/problem/collision_setup.hpp>
#include <vpc/problem/constraint_rows.hpp>
#include <vpc/problem/evaluation.hpp>
#include <vpc/problem/move_blocking.hpp>
#include <vpc/problem/problem_arm.hpp>
#include <vpc/problem/vpc_options.hpp>

namespace vpc {

/// @brief The NLP of one control step: min J(x) s.t. c(x) <= 0, lower <= x <= upper.
///
/// Invariants: at least one arm; every arm's base is the same frame F_b; variables() and the
/// number of points of each target are fixed at construction; rows() changes only with
/// set_obstacles(). State kept between calls: the measured state (set_state()) and the distance
/// margins computed from it, the targets and obstacles, and the evaluation at the last point (a
/// cache: the cost and the rows at one point share one prediction; a new point always recomputes).
class VpcProblem {
 public:
  /// @throws vpc::InvalidArgument for bad options or inconsistent tasks, naming the field.
  VpcProblem(std::vector<ArmTask> tasks,
             std::vector<Obstacle> obstacles,
             const VpcOptions& options);

  const VpcOptions& options() const { return options_; }
  const MoveBlocking& blocking() const { return blocking_; }
  Index arms() const { return static_cast<Index>(slots_.size()); }
  Index variables() const { return nx_; }
  Index rows() const { return static_cast<Index>(rows_.size()); }
  Index total_dof() const { return nq_; }
  /// Task, offset in x and offset in q of arm a (0-based; throws InvalidArgument out of range).
  const ArmTask& task(Index a) const { return slot("VpcProblem::task", a).task; }
  Index x_offset(Index a) const { return slot("VpcProblem::x_offset", a).x_offset; }
  /// Arm a's share of x: its dof times Nc free inputs, from x_offset(a).
  Index arm_variables(Index a) const {
    return slot("VpcProblem::arm_variables", a).task.model.dof() * blocking_.control_horizon();
  }
  Index q_offset(Index a) const { return slot("VpcProblem::q_offset", a).q_offset; }
  /// What constraint row r is (0-based; throws InvalidArgument out of range).
  const RowInfo& row(Index r) const;
  const DistanceSet& distance_set() const { return *distances_; }
  /// The URDF link pairs of arm a that no self-collision row checks: ArmTask::self_disabled, or
  /// the pairs computed from the model (disabled_self_pairs()); empty when the problem has no
  /// self-collision rows (self_collision off, or CollisionModel::PaperSegments). Throws
  /// InvalidArgument for an arm out of range.
  const std::vector<DisabledPair>& self_disabled(Index a) const {
    return self_disabled_[checked_arm("VpcProblem::self_disabled", a)];
  }
  /// Box bounds of eq. (13): the first free input's, then the later ones'.
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }
  /// The measured joints of arm a (set_state()).
  const VecX& measured_joints(Index a) const { return slot("VpcProblem::measured_joints", a).q0; }
  /// How far inside its limits every joint row keeps a predicted joint: detail::kNoiseSigmas
  /// times VpcOptions::joint_noise_std (rad; 0 for exact joints).
  double joint_margin() const { return detail::kNoiseSigmas * options_.joint_noise_std; }
  /// The bounds within which the joint rows keep arm a's joint i (eq. 14): its limits, each
  /// joint_margin() inside them.
  double joint_row_lower(Index a, Index i) const {
    return row_lower(slot("VpcProblem::joint_row_lower", a), i);
  }
  double joint_row_upper(Index a, Index i) const {
    return row_upper(slot("VpcProblem::joint_row_upper", a), i);
  }
  /// How far above d_min each distance row keeps its pair of distance_set() (m): kNoiseSigmas
  /// times joint_noise_std |dd/dq| at the measured state, once per set_state(); 0 for exact joints.
  const VecX& distance_margins() {
    if (!margins_current_) distances_at_state();
    return distance_margin_;
  }

  /// Human-readable label of a row, e.g. "distance r_upper_arm|l_forearm at step 3".
  std::string row_label(Index r) const;

  /// @brief Sets the measured state of every arm and the current time (invalidates the cache).
  /// Sizes must match; values are used as given (the controller validates them first).
  void set_state(const std::vector<VecX>& q,
                 const std::vector<VecX>& s,
                 const std::vector<VecX>& z,
                 double t);

  /// @brief Replaces arm a's target, with the same number of points (invalidates the cache).
  /// @throws vpc::InvalidArgument for an arm out of range or a target validate_target() refuses.
  void set_target(Index a, const VecX& s_star, const VecX& z_star);

  /// @brief Sets arm a's target image velocity d (2N, 1/s): the predictions add it to the
  /// features' velocity (a moving target, FeaturePredictor::predict()); zero for a static one.
  /// Invalidates the cache.
  /// @throws vpc::InvalidArgument for an arm out of range, a wrong size or a non-finite value.
  void set_feature_drift(Index a, const Eigen::Ref<const VecX>& d);
  /// Arm a's target image velocity (set_feature_drift()).
  const VecX& feature_drift(Index a) const { return slot("VpcProblem::feature_drift", a).drift; }

  /// @brief Adds to each arm's share of the cost w (margin - d)^2 for every predicted joint whose
  /// distance d to a bound of its row is below `margin` (detail::LimitPush), which pushes the
  /// joints back from their limits; it moves no goal whose joints are `margin` inside them. The
  /// stall escape of VpcController turns it on; w = 0 (the default, the paper's cost) is off.
  /// Invalidates the cache. @throws vpc::InvalidArgument for w or margin not finite and >= 0.
  void set_limit_push(double w, double margin);
  /// The weight of the limit-push term (set_limit_push(); 0: off).
  double limit_push() const { return limit_push_; }

  /// @brief Multiplies arm a's image term of eq. (11), sum_j |s_j - s*|^2, by w (1, the paper's
  /// cost, by default): an arm of lower weight gives way where the arms' goals compete, as the
  /// stall escape of VpcController has the arm nearest its goal do. Invalidates the cache.
  /// @throws vpc::InvalidArgument for an arm out of range or w not finite and > 0.
  void set_image_weight(Index a, double w);
  /// Arm a's image weight (set_image_weight()).
  double image_weight(Index a) const { return slot("VpcProblem::image_weight", a).image_weight; }

  /// @brief Replaces the obstacles; the distance rows follow (rows() may change). Allocates.
  /// @throws vpc::InvalidArgument as DistanceSet.
  void set_obstacles(std::vector<Obstacle> obstacles);

  /// @brief Checks the measured state itself (set_state()) against the constraints it must
  /// already meet: joint limits (eq. 14), image bounds on the measured features (eq. 15) and
  /// d_min on the current configuration (eq. 16), each to `tol` (joints and distances also to
  /// their noise margins). The predictions cannot repair a state that is already outside, so the
  /// controller stops instead of solving.
  /// @return true if the state is inside; otherwise false and `why` says which constraint, by how
  /// much, and what to do (building it allocates; the inside case does not).
  bool state_inside(double tol, std::string* why);

  /// Disables (or re-enables) the terminal rows: they then evaluate to -1 with zero gradient.
  void set_terminal_active(bool active) {
    terminal_active_ = active;
    invalidate();
  }
  bool terminal_active() const { return terminal_active_; }

  /// @brief The cost, every row (and their gradients) at x. Cached on x: a second call at the
  /// same point returns the same evaluation without recomputing.
  /// @return the evaluation at x, valid until the next call of a non-const method.
  /// @throws vpc::InvalidArgument if a prediction cannot run (a non-finite input).
  const Evaluation& evaluate(const Eigen::Ref<const VecX>& x, bool with_gradients);

  /// @brief Gauss-Newton approximation of the cost's Hessian at x: 2 sum_j J_j^T J_j over the
  /// predicted features, plus the exact Hessians of the input terms (2 lambda I, 2 rho D^T D);
  /// block diagonal per arm. Written into H (variables() square).
  void gauss_newton_hessian(const Eigen::Ref<const VecX>& x, MatX& H);

  /// Predicted features S(k+1..k+Np) of arm a at the point of the last evaluation, 2N each.
  const VecX& predicted_features(Index a) const {
    return slot("VpcProblem::predicted_features", a).predictor.features();
  }
  /// Predicted joints Q(k+1..k+Np) of arm a at the point of the last evaluation.
  const VecX& predicted_joints(Index a) const {
    return slot("VpcProblem::predicted_joints", a).predictor.joints();
  }

  /// @brief Largest violation of the constraints at x in natural units, and where (box bounds of
  /// eq. 13 included; terminal rows skipped unless `include_terminal`).
  Violation max_violation(const Eigen::Ref<const VecX>& x, bool include_terminal);

  /// @brief The objective a solver minimises: J(x), plus kInvalidPredictionPenalty where a
  /// predicted target point went behind its camera (possible with the global model or real depth
  /// at the large trial steps of a line search), so that SLSQP's merit line search rejects the
  /// trial point and shortens its step instead of stopping. Gradient into grad if not null.
  double objective(const double* x, double* grad);
  /// @brief Arm a's share of objective(): its gradient (when grad is not null) has arm a's
  /// arm_variables(a) inputs only, since the share depends on no other input.
  double arm_objective(Index a, const double* x, double* grad);

 private:
  static constexpr double kTerminalEps = 1e-4;
  static constexpr double kInvalidPredictionPenalty = 1e8;
  static constexpr double kInvalidRowValue = 1e6;  // a non-finite row, made finite and violated
  static double penalised(double cost, bool ok) {
    if (ok) return cost;
    return std::isfinite(cost) ? cost + kInvalidPredictionPenalty : kInvalidPredictionPenalty;
  }

  using Slot = detail::ProblemArm;

  void invalidate() { cache_valid_ = false; }

  // d_ and J_d_q_ at the measured state, and from them the distance margins.
  void distances_at_state();

  std::size_t checked_arm(const char* where, Index a) const;
  const Slot& slot(const char* where, Index a) const { return *slots_[checked_arm(where, a)]; }
  double row_lower(const Slot& s, Index i) const {
    return s.task.model.lower_limits()(i) + joint_margin();
  }
  double row_upper(const Slot& s, Index i) const {
    return s.task.model.upper_limits()(i) - joint_margin();
  }
  detail::LimitPush push() const {
    return {limit_push_, limit_margin_, joint_margin(), options_.horizon, options_.dt};
  }

  // After a new state or new distance pairs: the distance margins are computed again when next
  // needed (they are zero, and stay current, for exact joints).
  void mark_margins_stale() { margins_current_ = options_.joint_noise_std == 0.0; }

  // The prediction of arm s at its free inputs xa, reused where they and its state are those of
  // its last prediction (the arm held while another arm is solved).
  void predict(Slot& s, const Eigen::Ref<const VecX>& xa, bool with_gradients);

  void evaluate_at(const Eigen::Ref<const VecX>& x, bool with_gradients);

  // The rows in the order of detail::constraint_rows(), from the arms' current predictions.
  void evaluate_rows(bool with_gradients);

  VpcOptions options_;
  MoveBlocking blocking_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<LinkGeometry<double>> links_;               // each arm's capsules, built once
  std::vector<std::vector<DisabledPair>> self_disabled_;  // each arm's unchecked link pairs
  std::unique_ptr<DistanceSet> distances_;
  std::vector<RowInfo> rows_;
  std::vector<const ArmData<double>*> step_data_ptrs_;
  Index nx_ = 0, nq_ = 0;
  double t_ = 0.0;
  bool terminal_active_ = true;
  double limit_push_ = 0.0, limit_margin_ = 0.0;  // set_limit_push()
  std::vector<double> lower_, upper_;
  // The evaluation at cached_x_ (valid while cache_valid_), and the distances' work space.
  Evaluation eval_;
  VecX cached_x_;
  bool cache_valid_ = false;
  VecX d_, d_min_;
  MatX J_d_q_;
  // The distance margins at the measured state; stale after set_state() with joint noise.
  VecX distance_margin_;
  bool margins_current_ = true;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/problem/vpc_problem.hxx>
#endif
