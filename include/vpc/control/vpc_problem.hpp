/// @file
/// @brief The paper's optimal control problem over the horizon (eq. 10-18): the decision vector,
/// the cost (eq. 11), every constraint row (eq. 13-17) and their exact gradients, for any number
/// of arms. No solver here: control/nlopt_solver.hpp solves it, control/vpc_controller.hpp runs it.
///
/// Decision vector x: the Nc free joint velocities of every arm (control/move_blocking.hpp),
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
#include <vpc/control/collision_setup.hpp>
#include <vpc/control/constraint_rows.hpp>
#include <vpc/control/evaluation.hpp>
#include <vpc/control/move_blocking.hpp>
#include <vpc/control/vpc_options.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/detail/problem_arm.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>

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
  VpcProblem(std::vector<ArmTask> tasks, std::vector<Obstacle> obstacles, const VpcOptions& options)
      : options_(options),
        blocking_((detail::validate(options), options.horizon), detail::free_inputs(options)) {
    detail::validate(tasks, options);
    Index x_off = 0, q_off = 0;
    for (ArmTask& t : tasks) {
      auto slot =
          std::make_unique<Slot>(std::move(t), options.horizon, blocking_.control_horizon());
      slot->x_offset = x_off;
      slot->q_offset = q_off;
      x_off += slot->task.model.dof() * blocking_.control_horizon();
      q_off += slot->task.model.dof();
      slots_.push_back(std::move(slot));
    }
    nx_ = x_off;
    nq_ = q_off;
    eval_.arm_cost = VecX::Zero(arms());
    eval_.cost_gradient = VecX::Zero(nx_);
    cached_x_ = VecX::Zero(nx_);
    for (const auto& s : slots_) {
      const VecX& limit = s->task.model.velocity_limits();
      for (Index b = 0; b < blocking_.control_horizon(); ++b) {
        const double bound = b == 0 ? options.velocity_bound_first : options.velocity_bound_later;
        for (Index i = 0; i < s->task.model.dof(); ++i) {
          lower_.push_back(-std::min(bound, limit(i)));  // the URDF's limit, where it is smaller
          upper_.push_back(std::min(bound, limit(i)));
        }
      }
    }
    for (const auto& s : slots_) {
      links_.push_back(detail::arm_link_geometry(s->task.model, options_));
      if (!options_.self_collision || options_.collision_model == CollisionModel::PaperSegments) {
        self_disabled_.emplace_back();
      } else if (s->task.self_disabled) {
        self_disabled_.push_back(*s->task.self_disabled);
      } else {
        self_disabled_.push_back(
            disabled_self_pairs(s->task.model, links_.back(), options_.self_d_min));
      }
    }
    set_obstacles(std::move(obstacles));
  }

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
  const RowInfo& row(Index r) const {
    VPC_CHECK(r >= 0 && r < rows(), "VpcProblem::row",
              "row " + std::to_string(r) + " out of range; expected 0 .. " +
                  std::to_string(rows() - 1) + " (the problem has " + std::to_string(rows()) +
                  " constraint rows)");
    return rows_[static_cast<std::size_t>(r)];
  }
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
  std::string row_label(Index r) const {
    const RowInfo& info = row(r);
    std::string s = std::string(to_string(info.kind)) + " of arm " + std::to_string(info.arm + 1);
    if (info.kind == RowKind::Distance) {
      s = "distance " + distances_->label(info.index);
    } else if (info.kind == RowKind::JointUpper || info.kind == RowKind::JointLower) {
      s += " (" + task(info.arm).model.joint_name(info.index) + ")";
    } else if (info.kind != RowKind::Terminal) {
      s += " (feature " + std::to_string(info.index) + ")";
    }
    return s + " at step " + std::to_string(info.step);
  }

  /// @brief Sets the measured state of every arm and the current time (invalidates the cache).
  /// Sizes must match; values are used as given (the controller validates them first).
  void set_state(const std::vector<VecX>& q,
                 const std::vector<VecX>& s,
                 const std::vector<VecX>& z,
                 double t) {
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      slots_[a]->q0 = q[a];
      slots_[a]->s0 = s[a];
      slots_[a]->z0 = z[a];
      slots_[a]->predicted = false;
    }
    t_ = t;
    mark_margins_stale();
    invalidate();
  }

  /// @brief Replaces arm a's target, with the same number of points (invalidates the cache).
  /// @throws vpc::InvalidArgument for an arm out of range or a target validate_target() refuses.
  void set_target(Index a, const VecX& s_star, const VecX& z_star) {
    Slot& s = *slots_[checked_arm("VpcProblem::set_target", a)];
    VPC_CHECK_SIZE("VpcProblem::set_target", "s_star (the arm's target points, 2 per point)",
                   s.task.s_star.size(), s_star.size());
    detail::validate_target("VpcProblem::set_target", a, s_star, z_star, options_);
    s.task.s_star = s_star;
    s.task.z_star = z_star;
    s.predicted = false;
    invalidate();
  }

  /// @brief Sets arm a's target image velocity d (2N, 1/s): the predictions add it to the
  /// features' velocity (a moving target, FeaturePredictor::predict()); zero for a static one.
  /// Invalidates the cache.
  /// @throws vpc::InvalidArgument for an arm out of range, a wrong size or a non-finite value.
  void set_feature_drift(Index a, const Eigen::Ref<const VecX>& d) {
    Slot& s = *slots_[checked_arm("VpcProblem::set_feature_drift", a)];
    VPC_CHECK_SIZE("VpcProblem::set_feature_drift", "d (2 per target point)", s.drift.size(),
                   d.size());
    VPC_CHECK_FINITE(d, "VpcProblem::set_feature_drift", "d", "a finite image velocity (1/s)");
    s.drift = d;
    s.moving = !d.isZero(0.0);
    s.predicted = false;
    invalidate();
  }
  /// Arm a's target image velocity (set_feature_drift()).
  const VecX& feature_drift(Index a) const { return slot("VpcProblem::feature_drift", a).drift; }

  /// @brief Adds to each arm's share of the cost w (margin - d)^2 for every predicted joint whose
  /// distance d to a bound of its row is below `margin` (detail::LimitPush), which pushes the
  /// joints back from their limits; it moves no goal whose joints are `margin` inside them. The
  /// stall escape of VpcController turns it on; w = 0 (the default, the paper's cost) is off.
  /// Invalidates the cache. @throws vpc::InvalidArgument for w or margin not finite and >= 0.
  void set_limit_push(double w, double margin) {
    VPC_CHECK(std::isfinite(w) && w >= 0.0 && std::isfinite(margin) && margin >= 0.0,
              "VpcProblem::set_limit_push",
              "w = " + detail::to_text(w) + ", margin = " + detail::to_text(margin) +
                  "; expected finite values >= 0 (w = 0: off)");
    limit_push_ = w;
    limit_margin_ = margin;
    invalidate();
  }
  /// The weight of the limit-push term (set_limit_push(); 0: off).
  double limit_push() const { return limit_push_; }

  /// @brief Replaces the obstacles; the distance rows follow (rows() may change). Allocates.
  /// @throws vpc::InvalidArgument as DistanceSet.
  void set_obstacles(std::vector<Obstacle> obstacles) {
    std::vector<const ArmModel<double>*> models;
    for (const auto& s : slots_) models.push_back(&s->task.model);
    distances_ =
        std::make_unique<DistanceSet>(models, links_, std::move(obstacles),
                                      detail::distance_set_options(options_, self_disabled_));
    std::vector<const ArmTask*> tasks;
    for (const auto& s : slots_) tasks.push_back(&s->task);
    rows_ = detail::constraint_rows(tasks, *distances_, options_);
    d_.setZero(distances_->size());
    d_min_.setZero(distances_->size());
    J_d_q_.setZero(distances_->size(), nq_);
    distance_margin_.setZero(distances_->size());
    mark_margins_stale();
    eval_.c.setZero(rows());
    eval_.J.setZero(rows(), nx_);
    step_data_ptrs_.assign(slots_.size(), nullptr);
    invalidate();
  }

  /// @brief Checks the measured state itself (set_state()) against the constraints it must
  /// already meet: joint limits (eq. 14), image bounds on the measured features (eq. 15) and
  /// d_min on the current configuration (eq. 16), each to `tol` (joints and distances also to
  /// their noise margins). The predictions cannot repair a state that is already outside, so the
  /// controller stops instead of solving.
  /// @return true if the state is inside; otherwise false and `why` says which constraint, by how
  /// much, and what to do (building it allocates; the inside case does not).
  bool state_inside(double tol, std::string* why) {
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      const Slot& s = *slots_[a];
      const ArmModel<double>& model = s.task.model;
      const std::string arm = "arm " + std::to_string(a + 1) + ": ";
      for (Index i = 0; options_.joint_limits && i < model.dof(); ++i) {
        if (model.is_continuous(i)) continue;
        const double q = s.q0(i), allowed = tol + joint_margin();
        if (q > model.upper_limits()(i) + allowed || q < model.lower_limits()(i) - allowed) {
          *why = arm + "joint " + model.joint_name(i) + " = " + detail::to_text(q) +
                 " rad is outside its limits [" + detail::to_text(model.lower_limits()(i)) + ", " +
                 detail::to_text(model.upper_limits()(i)) + "] by more than " +
                 detail::to_text(allowed) +
                 " rad; bring the arm back inside its limits before starting the controller";
          return false;
        }
      }
      for (Index f = 0; options_.image_bounds && f < s.s0.size(); ++f) {
        const double v = s.s0(f);
        if (v > options_.image_max(f % 2) + tol || v < options_.image_min(f % 2) - tol) {
          *why = arm + "measured feature " + std::to_string(f) + " (" + (f % 2 == 0 ? "X" : "Y") +
                 ") = " + detail::to_text(v) + " is outside the image bounds [" +
                 detail::to_text(options_.image_min(f % 2)) + ", " +
                 detail::to_text(options_.image_max(f % 2)) +
                 "]; the target must be in view (widen image_min/image_max if it is)";
          return false;
        }
      }
    }
    if (distances_->size() == 0) return true;
    distances_at_state();
    for (Index p = 0; p < distances_->size(); ++p) {
      if (d_(p) < d_min_(p) - tol - distance_margin_(p)) {
        *why = "distance " + distances_->label(p) + " = " + detail::to_text(d_(p)) +
               " m is already below its clearance d_min = " + detail::to_text(d_min_(p)) +
               " m; move the arms apart, or lower its clearance or leave the pair out "
               "(VpcOptions::d_min, clearances), before starting the controller";
        return false;
      }
    }
    return true;
  }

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
  const Evaluation& evaluate(const Eigen::Ref<const VecX>& x, bool with_gradients) {
    if (cache_valid_ && (!with_gradients || eval_.gradients) &&
        std::memcmp(x.data(), cached_x_.data(), sizeof(double) * static_cast<std::size_t>(nx_)) ==
            0) {
      return eval_;
    }
    evaluate_at(x, with_gradients);
    return eval_;
  }

  /// @brief Gauss-Newton approximation of the cost's Hessian at x: 2 sum_j J_j^T J_j over the
  /// predicted features, plus the exact Hessians of the input terms (2 lambda I, 2 rho D^T D);
  /// block diagonal per arm. Written into H (variables() square).
  void gauss_newton_hessian(const Eigen::Ref<const VecX>& x, MatX& H) {
    evaluate(x, true);
    H.setZero(nx_, nx_);
    for (const auto& sp : slots_) {
      const Index n = sp->task.model.dof() * blocking_.control_horizon();
      H.block(sp->x_offset, sp->x_offset, n, n).noalias() =
          2.0 * sp->jacobian().transpose() * sp->jacobian();
    }
    H.diagonal().array() += 2.0 * options_.input_weight;
    for (const auto& sp : slots_) {
      sp->add_rate_hessian(options_.input_rate_weight, blocking_.control_horizon(), H);
      if (limit_push_ > 0.0) sp->limit_push_hessian(push(), blocking_, H);
    }
  }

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
  Violation max_violation(const Eigen::Ref<const VecX>& x, bool include_terminal) {
    const Evaluation& e = evaluate(x, false);
    Violation v;
    if (!e.valid) {
      v.value = std::numeric_limits<double>::infinity();
      v.row = Violation::kPrediction;
      return v;
    }
    const auto worse = [&v](double value, Index where) {
      if (!(value <= v.value)) {
        v.value = std::isfinite(value) ? value : std::numeric_limits<double>::infinity();
        v.row = where;
      }
    };
    for (Index i = 0; i < nx_; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      worse(std::max(lower_[k] - x(i), x(i) - upper_[k]), Violation::kBox);
    }
    for (Index r = 0; r < rows(); ++r) {
      if (include_terminal || rows_[static_cast<std::size_t>(r)].kind != RowKind::Terminal) {
        worse(e.c(r), r);
      }
    }
    return v;
  }

  /// @brief The objective a solver minimises: J(x), plus kInvalidPredictionPenalty where a
  /// predicted target point went behind its camera (possible with the global model or real depth
  /// at the large trial steps of a line search), so that SLSQP's merit line search rejects the
  /// trial point and shortens its step instead of stopping. Gradient into grad if not null.
  double objective(const double* x, double* grad) {
    const Evaluation& e = evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
    if (grad != nullptr) Eigen::Map<VecX>(grad, nx_) = e.cost_gradient;
    return penalised(e.cost, e.valid);
  }
  /// @brief Arm a's share of objective(): its gradient (when grad is not null) has arm a's
  /// arm_variables(a) inputs only, since the share depends on no other input.
  double arm_objective(Index a, const double* x, double* grad) {
    const Slot& s = slot("VpcProblem::arm_objective", a);
    const Evaluation& e = evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
    const Index nb = arm_variables(a);
    if (grad != nullptr) Eigen::Map<VecX>(grad, nb) = e.cost_gradient.segment(s.x_offset, nb);
    return penalised(e.arm_cost(a), e.valid);
  }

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
  void distances_at_state() {
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      forward_kinematics(slots_[a]->task.model, slots_[a]->q0, slots_[a]->step_data);
      step_data_ptrs_[a] = &slots_[a]->step_data;
    }
    distances_->compute(step_data_ptrs_, t_, d_, &d_min_, J_d_q_);
    invalidate();  // d_ and the step data are work space of the evaluations
    if (options_.joint_noise_std > 0.0) {
      distance_margin_ =
          (detail::kNoiseSigmas * options_.joint_noise_std) * J_d_q_.rowwise().norm();
    }
    margins_current_ = true;
  }

  std::size_t checked_arm(const char* where, Index a) const {
    VPC_CHECK(a >= 0 && a < arms(), where,
              "arm " + std::to_string(a) + " out of range; expected 0 .. " +
                  std::to_string(arms() - 1) + " (the problem has " + std::to_string(arms()) +
                  " arms)");
    return static_cast<std::size_t>(a);
  }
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
  void predict(Slot& s, const Eigen::Ref<const VecX>& xa, bool with_gradients) {
    if (s.predicted && (s.predicted_gradients || !with_gradients) &&
        std::memcmp(xa.data(), s.predicted_x.data(),
                    sizeof(double) * static_cast<std::size_t>(xa.size())) == 0) {
      return;
    }
    const Index n = s.task.model.dof();
    s.predicted = false;  // until predict() returns (it throws on a non-finite input)
    blocking_.expand(xa, n, s.applied);
    s.status =
        s.predictor.predict(options_.model, options_.depth, s.s0, s.z0, s.task.z_star, s.q0,
                            s.applied, options_.dt, with_gradients, s.moving ? &s.drift : nullptr);
    if (with_gradients && s.blocked)
      blocking_.compress_columns(s.predictor.jacobian(), n, s.J_free);
    s.predicted_x = xa;
    s.predicted = true;
    s.predicted_gradients = with_gradients;
  }

  void evaluate_at(const Eigen::Ref<const VecX>& x, bool with_gradients) {
    cache_valid_ = false;  // until the evaluation completes (a prediction can throw)
    cached_x_ = x;
    Evaluation& ev = eval_;
    ev.valid = true;
    ev.cost = 0.0;
    ev.arm_cost.setZero();
    ev.gradients = with_gradients;
    if (with_gradients) {
      ev.cost_gradient.setZero();
      ev.J.setZero();
    }
    const Index np = options_.horizon, nc = blocking_.control_horizon();
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      Slot& s = *slots_[a];
      const Index n = s.task.model.dof(), m = s.task.s_star.size();
      const auto xa = x.segment(s.x_offset, n * nc);
      predict(s, xa, with_gradients);
      if (s.status != PredictionStatus::Ok) ev.valid = false;
      double& share = ev.arm_cost(static_cast<Index>(a));
      auto g = ev.cost_gradient.segment(s.x_offset, n * nc);
      for (Index j = 0; j < np; ++j) {  // eq. (11)
        s.e = s.predictor.features().segment(j * m, m) - s.task.s_star;
        share += s.e.squaredNorm();
        if (with_gradients)
          g.noalias() += 2.0 * s.jacobian().middleRows(j * m, m).transpose() * s.e;
      }
      share += options_.input_weight * xa.squaredNorm();
      if (with_gradients) g += 2.0 * options_.input_weight * xa;
      if (limit_push_ > 0.0) {
        share += s.limit_push(push(), blocking_, with_gradients ? g.data() : nullptr);
      }
      s.add_rate_term(xa, options_.input_rate_weight, nc, share,
                      with_gradients ? g.data() : nullptr);
      ev.cost += share;
    }
    evaluate_rows(with_gradients);
    // Very large trial inputs (long horizons at 5 rad/s) can overflow the prediction: such a
    // point is invalid like one behind a camera; its rows are made violated and finite, and the
    // non-finite derivatives zero, so that the solver's line search backs off instead of failing.
    // The Jacobian is checked through its sum, which is not finite if an entry is not, at a ninth
    // of the cost of allFinite().
    if (!std::isfinite(ev.cost) || !ev.c.allFinite() ||
        (with_gradients && (!ev.cost_gradient.allFinite() || !std::isfinite(ev.J.sum())))) {
      ev.valid = false;
      ev.c = ev.c.unaryExpr([](double v) { return std::isfinite(v) ? v : kInvalidRowValue; });
      if (with_gradients) {
        const auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
        ev.cost_gradient = ev.cost_gradient.unaryExpr(finite);
        ev.J = ev.J.unaryExpr(finite);
      }
    }
    cache_valid_ = true;
  }

  // The rows in the order of detail::constraint_rows(), from the arms' current predictions.
  void evaluate_rows(bool with_gradients) {
    Evaluation& ev = eval_;
    const Index np = options_.horizon, nc = blocking_.control_horizon();
    const double dt = options_.dt;
    if (!margins_current_ && distances_->size() > 0) distances_at_state();
    Index r = 0;
    for (const auto& sp : slots_) {
      const Slot& s = *sp;
      if (options_.joint_limits) {
        r = s.add_joint_limit_rows(options_, blocking_, joint_margin(), with_gradients, ev, r);
      }
      if (options_.image_bounds) r = s.add_image_rows(options_, nc, with_gradients, ev, r);
    }
    const Index nd = distances_->size();
    for (Index j = 0; nd > 0 && j < np; ++j) {
      for (std::size_t a = 0; a < slots_.size(); ++a) {
        Slot& s = *slots_[a];
        const Index n = s.task.model.dof();
        forward_kinematics(s.task.model, s.predictor.joints().segment(j * n, n), s.step_data);
        step_data_ptrs_[a] = &s.step_data;
      }
      distances_->compute(step_data_ptrs_, t_ + static_cast<double>(j + 1) * dt, d_, &d_min_,
                          J_d_q_);
      ev.c.segment(r, nd) = (d_min_.array() + distance_margin_.array() - d_.array()).matrix();
      for (const auto& sp : slots_) {  // d q_a(k+j+1) / d u_a(b) = T_s uses(b, j) I
        const Index n = sp->task.model.dof();
        for (Index b = 0; with_gradients && b < nc; ++b) {
          const Index uses = blocking_.uses(b, j);
          if (uses == 0) continue;
          ev.J.block(r, sp->x_offset + b * n, nd, n) =
              (-dt * static_cast<double>(uses)) * J_d_q_.middleCols(sp->q_offset, n);
        }
      }
      r += nd;
    }
    for (const auto& sp : slots_) {
      if (!options_.terminal) break;
      if (!terminal_active_) {
        ev.c(r++) = -1.0;
        continue;
      }
      sp->set_terminal_row(options_, nc, kTerminalEps, with_gradients, ev, r++);
    }
    VPC_ASSERT(r == rows(), "row count");
  }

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
