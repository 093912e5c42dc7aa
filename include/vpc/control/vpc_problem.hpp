/// @file
/// @brief The paper's optimal control problem over the horizon (eq. 10-18): the decision vector,
/// the cost (eq. 11), every constraint row (eq. 13-17) and their exact gradients, for any number
/// of arms. No solver here: control/nlopt_solver.hpp solves it, control/vpc_controller.hpp runs it.
///
/// Decision vector x: the joint velocities of all arms over the horizon, arm-major then
/// step-major: x = [dq_1(k), ..., dq_1(k+Np-1), dq_2(k), ..., dq_2(k+Np-1), ...].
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
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/feature_predictor.hpp>

namespace vpc {

/// One controlled arm: its model, the target it must reach in its camera's image.
struct ArmTask {
  ArmModel<double> model;  ///< base link = the common F_b of every arm; tip = the camera frame.
  VecX s_star;             ///< desired features S* (2N, normalised).
  VecX z_star;             ///< desired depths z* of the N points (metres, > 0).
};

/// The constraint groups of eq. (18), each switchable, with its parameters.
struct VpcOptions {
  PredictionModel model = PredictionModel::LocalRK4;  ///< predictor (paper section 5: local RK4).
  DepthPolicy depth = DepthPolicy::Desired;           ///< depth used by the predictor (z*).
  int horizon = 5;                                    ///< Np >= 1.
  double dt = 0.05;                                   ///< T_s, seconds, > 0.
  double velocity_bound_first = 0.2;  ///< |dq| bound on the first step, rad/s (eq. 13), > 0.
  double velocity_bound_later = 5.0;  ///< |dq| bound on the later steps, rad/s (eq. 13), > 0.
  bool joint_limits = true;           ///< eq. (14) on every predicted configuration.
  bool image_bounds = true;           ///< eq. (15) on every predicted feature.
  Vec2 image_min = Vec2(-4.0, -4.0);  ///< S_min (X, Y), normalised.
  Vec2 image_max = Vec2(4.0, 4.0);    ///< S_max (X, Y), normalised.
  bool arm_distances = true;          ///< eq. (16) between every link pair of different arms.
  bool obstacle_distances = true;     ///< eq. (16) between every link and every obstacle.
  double d_min = 0.1;                 ///< smallest allowed distance, metres, >= 0.
  bool terminal = true;               ///< eq. (17) on the last predicted state.
  double terminal_tolerance = 0.5;    ///< delta_tc: bound on |S_i(k+Np) - S_i*| per camera.
  double link_radius = 0.0;           ///< radius of every link capsule, metres (0: segments).
  double input_weight = 0.0;          ///< lambda of an optional term lambda |x|^2 added to eq. (11)
                                      ///< (0: the paper's cost); it removes the redundancy's flat
                                      ///< directions.
  double input_rate_weight = 0.0;     ///< rho of an optional term rho sum_{j>=1} |u_j - u_{j-1}|^2
                                   ///< per arm added to eq. (11) (0: the paper's cost); it ties the
                                   ///< later inputs to the first and vanishes on a constant plan.
};

/// How VpcProblem computes the gradients the solver asks for.
enum class GradientMode {
  Analytic,          ///< exact forward sensitivities of the prediction (the default).
  CentralDifference  ///< central finite differences of the same code, 2 n evaluations per
                     ///< gradient: the naive baseline of the benchmarks.
};

/// Kinds of constraint row, for labels and violation reports.
enum class RowKind { JointUpper, JointLower, ImageUpper, ImageLower, Distance, Terminal };

inline const char* to_string(RowKind k) {
  switch (k) {
    case RowKind::JointUpper:
      return "joint upper limit";
    case RowKind::JointLower:
      return "joint lower limit";
    case RowKind::ImageUpper:
      return "image upper bound";
    case RowKind::ImageLower:
      return "image lower bound";
    case RowKind::Distance:
      return "distance";
    case RowKind::Terminal:
      return "terminal";
  }
  return "unknown";
}

/// What a row constrains: kind, arm, horizon step (1..Np) and index (joint, feature coordinate or
/// distance pair).
struct RowInfo {
  RowKind kind;
  Index arm;
  Index step;
  Index index;
  double scale;  ///< the row enters the solver as scale * c(x), c in natural units.
};

/// @brief The NLP of one control step: min J(x) s.t. c(x) <= 0, lower <= x <= upper.
///
/// Invariants: at least one arm; every arm's base is the same frame F_b; sizes fixed at
/// construction (rows(), variables()). Evaluations are cached on x, so the cost and the
/// constraints at the same point share one prediction, and a new point always recomputes.
class VpcProblem {
 public:
  /// @throws vpc::InvalidArgument for bad options or inconsistent tasks, naming the field.
  VpcProblem(std::vector<ArmTask> tasks, std::vector<Obstacle> obstacles, const VpcOptions& options)
      : options_(options) {
    validate(tasks, options);
    const Index np = options.horizon;
    Index x_off = 0, q_off = 0;
    for (ArmTask& t : tasks) {
      auto slot = std::make_unique<Slot>(std::move(t), np);
      slot->x_offset = x_off;
      slot->q_offset = q_off;
      x_off += slot->task.model.dof() * np;
      q_off += slot->task.model.dof();
      slots_.push_back(std::move(slot));
    }
    nx_ = x_off;
    nq_ = q_off;
    std::vector<const ArmModel<double>*> models;
    for (const auto& s : slots_) models.push_back(&s->task.model);
    DistanceSetOptions dopt;
    dopt.inter_arm = options.arm_distances;
    dopt.obstacles = options.obstacle_distances;
    dopt.link_radius = options.link_radius;
    distances_ = std::make_unique<DistanceSet>(models, std::move(obstacles), dopt);
    build_rows();
    d_.resize(distances_->size());
    J_d_q_.resize(distances_->size(), nq_);
    c_.resize(static_cast<Index>(rows_.size()));
    J_c_.resize(static_cast<Index>(rows_.size()), nx_);
    g_.resize(nx_);
    cached_x_.resize(nx_);
    fd_x_.resize(nx_);
    fd_g_.resize(nx_);
    fd_c_.resize(c_.size());
    fd_J_.resize(c_.size(), nx_);
    fd_count_ = nx_;
    arm_cost_ = VecX::Zero(static_cast<Index>(slots_.size()));
    lower_.resize(static_cast<std::size_t>(nx_));
    upper_.resize(static_cast<std::size_t>(nx_));
    for (const auto& s : slots_) {
      const Index n = s->task.model.dof();
      for (Index j = 0; j < np; ++j) {
        const double b = j == 0 ? options.velocity_bound_first : options.velocity_bound_later;
        for (Index i = 0; i < n; ++i) {
          lower_[static_cast<std::size_t>(s->x_offset + j * n + i)] = -b;
          upper_[static_cast<std::size_t>(s->x_offset + j * n + i)] = b;
        }
      }
    }
  }

  const VpcOptions& options() const { return options_; }
  Index arms() const { return static_cast<Index>(slots_.size()); }
  Index variables() const { return nx_; }
  Index rows() const { return static_cast<Index>(rows_.size()); }
  Index total_dof() const { return nq_; }
  /// Task, offset in x and offset in q of arm a (0-based; throws InvalidArgument out of range).
  const ArmTask& task(Index a) const { return slot("VpcProblem::task", a).task; }
  Index x_offset(Index a) const { return slot("VpcProblem::x_offset", a).x_offset; }
  /// Arm a's share of x: its dof times Np inputs, from x_offset(a).
  Index arm_variables(Index a) const {
    return slot("VpcProblem::arm_variables", a).task.model.dof() * options_.horizon;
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
  /// Box bounds of eq. (13): first step and later steps.
  const std::vector<double>& lower_bounds() const { return lower_; }
  const std::vector<double>& upper_bounds() const { return upper_; }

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
    cache_valid_ = false;
    grad_valid_ = false;
  }

  /// @brief Checks the measured state itself (set_state()) against the constraints it must
  /// already meet: joint limits (eq. 14), image bounds on the measured features (eq. 15) and
  /// d_min on the current configuration (eq. 16), each to `tol`. The predictions cannot repair a
  /// state that is already outside, so the controller stops instead of solving.
  /// @return true if the state is inside; otherwise false and `why` says which constraint, by how
  /// much, and what to do (building it allocates; the inside case does not).
  bool state_inside(double tol, std::string* why) {
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      const Slot& s = *slots_[a];
      const ArmModel<double>& model = s.task.model;
      if (options_.joint_limits) {
        for (Index i = 0; i < model.dof(); ++i) {
          if (model.is_continuous(i)) continue;
          const double q = s.q0(i);
          if (q > model.upper_limits()(i) + tol || q < model.lower_limits()(i) - tol) {
            *why = "arm " + std::to_string(a + 1) + ": joint " + model.joint_name(i) + " = " +
                   detail::to_text(q) + " rad is outside its limits [" +
                   detail::to_text(model.lower_limits()(i)) + ", " +
                   detail::to_text(model.upper_limits()(i)) +
                   "]; bring the arm back inside its limits before starting the controller";
            return false;
          }
        }
      }
      if (options_.image_bounds) {
        for (Index f = 0; f < s.s0.size(); ++f) {
          const double v = s.s0(f);
          if (v > options_.image_max(f % 2) + tol || v < options_.image_min(f % 2) - tol) {
            *why = "arm " + std::to_string(a + 1) + ": measured feature " + std::to_string(f) +
                   " (" + (f % 2 == 0 ? "X" : "Y") + ") = " + detail::to_text(v) +
                   " is outside the image bounds [" + detail::to_text(options_.image_min(f % 2)) +
                   ", " + detail::to_text(options_.image_max(f % 2)) +
                   "]; the target must be in view (widen image_min/image_max if it is)";
            return false;
          }
        }
      }
    }
    const Index nd = distances_->size();
    if (nd == 0) return true;
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      forward_kinematics(slots_[a]->task.model, slots_[a]->q0, slots_[a]->step_data);
      step_data_ptrs_[a] = &slots_[a]->step_data;
    }
    distances_->compute(step_data_ptrs_, t_, d_, J_d_q_);
    cache_valid_ = false;  // d_ and the step data belong to the cached evaluation
    grad_valid_ = false;
    for (Index p = 0; p < nd; ++p) {
      if (d_(p) < options_.d_min - tol) {
        *why = "distance " + distances_->label(p) + " = " + detail::to_text(d_(p)) +
               " m is already below d_min = " + detail::to_text(options_.d_min) +
               " m; move the arms apart (or lower d_min) before starting the controller";
        return false;
      }
    }
    return true;
  }

  /// Disables (or re-enables) the terminal rows: they then evaluate to -1 with zero gradient.
  void set_terminal_active(bool active) {
    terminal_active_ = active;
    cache_valid_ = false;
    grad_valid_ = false;
  }

  /// Selects how gradients are computed (see GradientMode); invalidates the cache.
  void set_gradient_mode(GradientMode mode) {
    gradient_mode_ = mode;
    cache_valid_ = false;
    grad_valid_ = false;
  }
  GradientMode gradient_mode() const { return gradient_mode_; }

  /// @brief With GradientMode::CentralDifference, differentiates only in x[first, first + count)
  /// and leaves the other columns of the gradients zero (a solve over one arm's inputs reads only
  /// those); (0, variables()) restores every column. Invalidates the cache.
  /// @throws vpc::InvalidArgument if the range is not inside 0 .. variables().
  void set_difference_columns(Index first, Index count) {
    VPC_CHECK(first >= 0 && count >= 0 && first + count <= nx_,
              "VpcProblem::set_difference_columns",
              "columns [" + std::to_string(first) + ", " + std::to_string(first + count) +
                  "); expected a range inside 0 .. " + std::to_string(nx_));
    fd_first_ = first;
    fd_count_ = count;
    cache_valid_ = false;
    grad_valid_ = false;
  }

  /// @brief Evaluates prediction, cost, constraints (and gradients) at x; cached on x.
  /// @return false if a predicted point went behind a camera (values then finite but invalid).
  bool evaluate(const Eigen::Ref<const VecX>& x, bool with_gradients) {
    if (cache_valid_ && (!with_gradients || grad_valid_) &&
        std::memcmp(x.data(), cached_x_.data(), sizeof(double) * static_cast<std::size_t>(nx_)) ==
            0) {
      return predictions_ok_;
    }
    if (with_gradients && gradient_mode_ == GradientMode::CentralDifference) {
      return evaluate_central_difference(x);
    }
    return evaluate_at(x, with_gradients);
  }

 private:
  // Central differences of evaluate_at() for the cost and every row, then the values at x.
  bool evaluate_central_difference(const Eigen::Ref<const VecX>& x) {
    fd_x_ = x;
    fd_g_.setZero();
    fd_J_.setZero();
    for (Index i = fd_first_; i < fd_first_ + fd_count_; ++i) {
      const double h = 6e-6 * std::max(1.0, std::abs(x(i)));
      fd_x_(i) = x(i) + h;
      evaluate_at(fd_x_, false);
      const double f_plus = cost_;
      fd_c_ = c_;
      fd_x_(i) = x(i) - h;
      evaluate_at(fd_x_, false);
      fd_x_(i) = x(i);
      fd_g_(i) = (f_plus - cost_) / (2 * h);
      fd_J_.col(i) = (fd_c_ - c_) / (2 * h);
    }
    const bool ok = evaluate_at(x, false);
    g_ = fd_g_;
    J_c_ = fd_J_;
    grad_valid_ = true;
    return ok;
  }

  bool evaluate_at(const Eigen::Ref<const VecX>& x, bool with_gradients) {
    cache_valid_ = false;  // until the evaluation completes (a prediction can throw)
    grad_valid_ = false;
    cached_x_ = x;
    predictions_ok_ = true;
    const Index np = options_.horizon;
    const double dt = options_.dt;
    cost_ = 0.0;
    arm_cost_.setZero();
    if (with_gradients) {
      g_.setZero();
      J_c_.setZero();
    }
    // Predictions of every arm, and the cost (eq. 11) with its gradient.
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      Slot& s = *slots_[a];
      const Index n = s.task.model.dof();
      double& share = arm_cost_(static_cast<Index>(a));
      const auto xa = x.segment(s.x_offset, n * np);
      // An arm's prediction depends on its own inputs and state only: where they are those of
      // its last prediction (the arm held fixed while another arm is solved, or differenced in
      // another arm's columns), that prediction is reused.
      if (!(s.predicted && (s.predicted_gradients || !with_gradients) &&
            std::memcmp(xa.data(), s.predicted_x.data(),
                        sizeof(double) * static_cast<std::size_t>(n * np)) == 0)) {
        s.predicted = false;  // until predict() returns (it throws on a non-finite input)
        s.status = s.predictor.predict(options_.model, options_.depth, s.s0, s.z0, s.task.z_star,
                                       s.q0, xa, dt, with_gradients);
        s.predicted_x = xa;
        s.predicted = true;
        s.predicted_gradients = with_gradients;
      }
      if (s.status != PredictionStatus::Ok) predictions_ok_ = false;
      const VecX& S = s.predictor.features();
      const Index m = s.task.s_star.size();
      for (Index j = 0; j < np; ++j) {
        s.e = S.segment(j * m, m) - s.task.s_star;  // a plain vector: the product allocates nothing
        const double e2 = s.e.squaredNorm();
        cost_ += e2;
        share += e2;
        if (with_gradients) {
          g_.segment(s.x_offset, n * np).noalias() +=
              2.0 * s.predictor.jacobian().middleRows(j * m, m).transpose() * s.e;
        }
      }
    }
    if (options_.input_weight > 0.0) {
      cost_ += options_.input_weight * x.squaredNorm();
      for (std::size_t a = 0; a < slots_.size(); ++a) {
        const Slot& s = *slots_[a];
        arm_cost_(static_cast<Index>(a)) +=
            options_.input_weight * x.segment(s.x_offset, s.task.model.dof() * np).squaredNorm();
      }
      if (with_gradients) g_ += 2.0 * options_.input_weight * x;
    }
    if (options_.input_rate_weight > 0.0) {
      const double rho = options_.input_rate_weight;
      for (std::size_t a = 0; a < slots_.size(); ++a) {
        const auto& sp = slots_[a];
        const Index n = sp->task.model.dof();
        for (Index j = 1; j < np; ++j) {
          const auto d =
              x.segment(sp->x_offset + j * n, n) - x.segment(sp->x_offset + (j - 1) * n, n);
          const double d2 = rho * d.squaredNorm();
          cost_ += d2;
          arm_cost_(static_cast<Index>(a)) += d2;
          if (with_gradients) {
            g_.segment(sp->x_offset + j * n, n) += 2.0 * rho * d;
            g_.segment(sp->x_offset + (j - 1) * n, n) -= 2.0 * rho * d;
          }
        }
      }
    }

    // Constraint rows, in the order of build_rows().
    Index r = 0;
    for (const auto& sp : slots_) {
      Slot& s = *sp;
      const Index n = s.task.model.dof();
      const VecX& Q = s.predictor.joints();
      if (options_.joint_limits) {
        for (Index j = 0; j < np; ++j) {
          for (Index i = 0; i < n; ++i) {
            if (s.task.model.is_continuous(i)) continue;
            const double q = Q(j * n + i);
            c_(r) = q - s.task.model.upper_limits()(i);
            c_(r + 1) = s.task.model.lower_limits()(i) - q;
            if (with_gradients) {
              for (Index l = 0; l <= j; ++l) {
                J_c_(r, s.x_offset + l * n + i) = dt;
                J_c_(r + 1, s.x_offset + l * n + i) = -dt;
              }
            }
            r += 2;
          }
        }
      }
      if (options_.image_bounds) {
        const VecX& S = s.predictor.features();
        const Index m = s.task.s_star.size();
        for (Index j = 0; j < np; ++j) {
          for (Index f = 0; f < m; ++f) {
            const double v = S(j * m + f);
            c_(r) = v - options_.image_max(f % 2);
            c_(r + 1) = options_.image_min(f % 2) - v;
            if (with_gradients) {
              J_c_.row(r).segment(s.x_offset, n * np) = s.predictor.jacobian().row(j * m + f);
              J_c_.row(r + 1).segment(s.x_offset, n * np) = -s.predictor.jacobian().row(j * m + f);
            }
            r += 2;
          }
        }
      }
    }
    const Index nd = distances_->size();
    if (nd > 0) {
      for (Index j = 0; j < np; ++j) {
        for (const auto& sp : slots_) {
          Slot& s = *sp;
          const Index n = s.task.model.dof();
          forward_kinematics(s.task.model, s.predictor.joints().segment(j * n, n), s.step_data);
          step_data_ptrs_[static_cast<std::size_t>(&sp - &slots_[0])] = &s.step_data;
        }
        distances_->compute(step_data_ptrs_, t_ + static_cast<double>(j + 1) * dt, d_, J_d_q_);
        for (Index p = 0; p < nd; ++p) {
          c_(r + p) = options_.d_min - d_(p);
        }
        if (with_gradients) {
          // d q_a(k+j+1) / d dq_a(k+l) = dt I for l <= j.
          for (const auto& sp : slots_) {
            const Slot& s = *sp;
            const Index n = s.task.model.dof();
            for (Index l = 0; l <= j; ++l) {
              J_c_.block(r, s.x_offset + l * n, nd, n) = -dt * J_d_q_.middleCols(s.q_offset, n);
            }
          }
        }
        r += nd;
      }
    }
    if (options_.terminal) {
      for (const auto& sp : slots_) {
        Slot& s = *sp;
        const Index n = s.task.model.dof();
        const Index m = s.task.s_star.size();
        if (!terminal_active_) {
          c_(r) = -1.0;
          ++r;
          continue;
        }
        // Smooth form of |e| <= delta: sqrt(|e|^2 + eps^2) - sqrt(delta^2 + eps^2) <= 0, the same
        // set, differentiable at e = 0 and with a gradient bounded by the sensitivity.
        s.e = s.predictor.features().segment((np - 1) * m, m) - s.task.s_star;
        const auto& e = s.e;
        const double norm = std::sqrt(e.squaredNorm() + kTerminalEps * kTerminalEps);
        c_(r) = norm - std::sqrt(options_.terminal_tolerance * options_.terminal_tolerance +
                                 kTerminalEps * kTerminalEps);
        if (with_gradients) {
          J_c_.row(r).segment(s.x_offset, n * np).noalias() =
              (1.0 / norm) * e.transpose() * s.predictor.jacobian().middleRows((np - 1) * m, m);
        }
        ++r;
      }
    }
    VPC_ASSERT(r == rows(), "row count");
    // Very large trial inputs (long horizons at 5 rad/s) can overflow the prediction: such a
    // point is invalid like one behind a camera; its rows are made violated and finite, and the
    // non-finite derivatives zero, so that the solver's line search backs off instead of failing.
    // The Jacobian is checked through its sum, which is not finite if an entry is not (a NaN or an
    // infinity propagates; opposite infinities give a NaN): a ninth of the cost of allFinite()
    // on rows x variables entries, which was 8 % of a separated step (callgrind). Only entries
    // near 1e308 could overflow the sum of finite ones, and such a point is then invalid too.
    if (!std::isfinite(cost_) || !c_.allFinite() ||
        (with_gradients && (!g_.allFinite() || !std::isfinite(J_c_.sum())))) {
      predictions_ok_ = false;
      for (Index i = 0; i < c_.size(); ++i) {
        if (!std::isfinite(c_(i))) c_(i) = kInvalidRowValue;
      }
      if (with_gradients) {
        g_ = g_.unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; });
        J_c_ = J_c_.unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; });
      }
    }
    cache_valid_ = true;
    grad_valid_ = with_gradients;
    return predictions_ok_;
  }

 public:
  /// @brief Gauss-Newton approximation of the cost's Hessian at x: 2 sum_j J_j^T J_j over the
  /// predicted features (plus 2 lambda I for the input term), block diagonal per arm.
  /// The feature Jacobian is the analytic one in every GradientMode.
  void gauss_newton_hessian(const Eigen::Ref<const VecX>& x, MatX& H) {
    if (gradient_mode_ == GradientMode::Analytic) {
      evaluate(x, true);
    } else {
      evaluate_at(x, true);
      grad_valid_ = false;  // the solver's gradients at x must still be the differenced ones
    }
    H.setZero(nx_, nx_);
    for (const auto& sp : slots_) {
      const Index n = sp->task.model.dof() * options_.horizon;
      H.block(sp->x_offset, sp->x_offset, n, n).noalias() =
          2.0 * sp->predictor.jacobian().transpose() * sp->predictor.jacobian();
    }
    H.diagonal().array() += 2.0 * options_.input_weight;
    if (options_.input_rate_weight > 0.0) {
      // 2 rho D^T D, D the first difference of the inputs of one arm along the horizon.
      const double w2 = 2.0 * options_.input_rate_weight;
      for (const auto& sp : slots_) {
        const Index n = sp->task.model.dof();
        for (Index j = 1; j < options_.horizon; ++j) {
          const Index b = sp->x_offset + j * n, c = b - n;
          for (Index i = 0; i < n; ++i) {
            H(b + i, b + i) += w2;
            H(c + i, c + i) += w2;
            H(b + i, c + i) -= w2;
            H(c + i, b + i) -= w2;
          }
        }
      }
    }
  }

  /// Cost J (eq. 11) at the last evaluated x.
  double cost() const { return cost_; }
  /// Arm a's share of cost() (its feature errors and its terms of the input weights): the cost
  /// is their sum, and arm a's share depends on arm a's inputs only.
  double arm_cost(Index a) const {
    slot("VpcProblem::arm_cost", a);
    return arm_cost_(a);
  }
  /// Gradient of the cost at the last x evaluated with gradients.
  const VecX& cost_gradient() const { return g_; }
  /// Constraint values c(x) in natural units (rad, normalised image units, metres).
  const VecX& constraint_values() const { return c_; }
  /// Jacobian of c(x) in natural units, rows() x variables().
  const MatX& constraint_jacobian() const { return J_c_; }
  /// Predicted features of arm a at the last x: S(k+1..k+Np), 2N each.
  const VecX& predicted_features(Index a) const {
    return slots_[static_cast<std::size_t>(a)]->predictor.features();
  }
  /// Predicted joints of arm a at the last x: Q(k+1..k+Np).
  const VecX& predicted_joints(Index a) const {
    return slots_[static_cast<std::size_t>(a)]->predictor.joints();
  }
  /// Smallest predicted distances at the last x, in the order of the distance set per step.
  const VecX& last_step_distances() const { return d_; }

  /// Row index max_violation() reports when a predicted target point is behind its camera.
  static constexpr Index kPredictionRow = -3;

  /// @brief Largest violation of the constraints at x in natural units, and its row (-1: a box
  /// bound, -2: none, kPredictionRow: the prediction itself is undefined, the violation is inf).
  /// Box bounds of eq. (13) are included. Terminal rows are skipped unless `include_terminal`.
  double max_violation(const Eigen::Ref<const VecX>& x, bool include_terminal, Index* worst_row) {
    if (!evaluate(x, false)) {
      if (worst_row != nullptr) *worst_row = kPredictionRow;
      return std::numeric_limits<double>::infinity();
    }
    double worst = 0.0;
    Index where = -2;
    for (Index i = 0; i < nx_; ++i) {
      const double v = std::max(lower_[static_cast<std::size_t>(i)] - x(i),
                                x(i) - upper_[static_cast<std::size_t>(i)]);
      if (!(v <= worst)) {
        worst = std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
        where = -1;
      }
    }
    for (Index r = 0; r < rows(); ++r) {
      if (!include_terminal && rows_[static_cast<std::size_t>(r)].kind == RowKind::Terminal) {
        continue;
      }
      const double v = c_(r);
      if (!(v <= worst)) {
        worst = std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
        where = r;
      }
    }
    if (worst_row != nullptr) *worst_row = where;
    return worst;
  }

  // --- the interface NloptSolver calls (scaled rows) ---

  /// @brief Objective for the solver (the cost of eq. 11), gradient if grad != nullptr.
  ///
  /// Where a predicted target point goes behind its camera (possible with the global model or
  /// real depth, at the large trial steps of a line search) the prediction has no meaning: the
  /// objective then adds kInvalidPredictionPenalty, so that SLSQP's merit line search rejects the
  /// trial point and shortens its step, instead of the run being stopped. Such a point is never
  /// accepted by the controller: max_violation() reports it as infeasible.
  double objective(const double* x, double* grad) {
    const bool ok = evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
    if (grad != nullptr) Eigen::Map<VecX>(grad, nx_) = g_;
    return penalised(cost_, ok);
  }
  /// @brief Arm a's share of the objective: arm_cost(a), with the same penalty as objective()
  /// where a prediction is invalid; its gradient (when grad != nullptr) over arm a's inputs only
  /// (dof(a) * Np values; arm a's share depends on no other input).
  double arm_objective(Index a, const double* x, double* grad) {
    const Slot& s = slot("VpcProblem::arm_objective", a);
    const bool ok = evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
    const Index nb = arm_variables(a);
    if (grad != nullptr) Eigen::Map<VecX>(grad, nb) = g_.segment(s.x_offset, nb);
    return penalised(arm_cost_(a), ok);
  }
  /// Scaled constraint rows for the solver; grad is rows() x variables(), row-major.
  void constraints(const double* x, double* c, double* grad) {
    evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
    for (Index r = 0; r < rows(); ++r) c[r] = rows_[static_cast<std::size_t>(r)].scale * c_(r);
    if (grad != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> G(
          grad, rows(), nx_);
      G = scale_.asDiagonal() * J_c_;
    }
  }

 private:
  static constexpr double kTerminalEps = 1e-4;
  static constexpr double kInvalidPredictionPenalty = 1e8;
  static double penalised(double cost, bool ok) {
    if (ok) return cost;
    return std::isfinite(cost) ? cost + kInvalidPredictionPenalty : kInvalidPredictionPenalty;
  }
  static constexpr double kInvalidRowValue = 1e6;  // a non-finite row, made finite and violated

  struct Slot {
    Slot(ArmTask t, Index np)
        : task(std::move(t)),
          predictor(task.model, task.s_star.size() / 2, np),
          step_data(task.model),
          q0(VecX::Zero(task.model.dof())),
          s0(task.s_star),
          z0(task.z_star),
          e(task.s_star.size()),
          predicted_x(VecX::Zero(task.model.dof() * np)) {}
    ArmTask task;
    FeaturePredictor<double> predictor;
    ArmData<double> step_data;
    Index x_offset = 0, q_offset = 0;
    VecX q0, s0, z0;
    VecX e;  // feature error of one predicted step (work space)
    // The predictor's last prediction: its inputs, whether it has sensitivities, its status;
    // invalid after set_state().
    VecX predicted_x;
    bool predicted = false, predicted_gradients = false;
    PredictionStatus status = PredictionStatus::Ok;
  };

  const Slot& slot(const char* where, Index a) const {
    VPC_CHECK(a >= 0 && a < arms(), where,
              "arm " + std::to_string(a) + " out of range; expected 0 .. " +
                  std::to_string(arms() - 1) + " (the problem has " + std::to_string(arms()) +
                  " arms)");
    return *slots_[static_cast<std::size_t>(a)];
  }

  static void validate(const std::vector<ArmTask>& tasks, const VpcOptions& o) {
    const char* w = "VpcProblem";
    VPC_CHECK(!tasks.empty(), w, "no arm; expected at least one ArmTask");
    VPC_CHECK(o.horizon >= 1, w, "horizon = " + std::to_string(o.horizon) + "; expected >= 1");
    VPC_CHECK(std::isfinite(o.dt) && o.dt > 0, w,
              "dt = " + detail::to_text(o.dt) + "; expected a finite period > 0 s");
    VPC_CHECK(std::isfinite(o.velocity_bound_first) && o.velocity_bound_first > 0, w,
              "velocity_bound_first = " + detail::to_text(o.velocity_bound_first) +
                  "; expected a finite value > 0 rad/s");
    VPC_CHECK(std::isfinite(o.velocity_bound_later) && o.velocity_bound_later > 0, w,
              "velocity_bound_later = " + detail::to_text(o.velocity_bound_later) +
                  "; expected a finite value > 0 rad/s");
    VPC_CHECK(o.image_min.allFinite() && o.image_max.allFinite() &&
                  (o.image_min.array() < o.image_max.array()).all(),
              w, "image bounds: expected finite image_min < image_max in X and Y");
    VPC_CHECK(std::isfinite(o.d_min) && o.d_min >= 0, w,
              "d_min = " + detail::to_text(o.d_min) + "; expected a finite value >= 0 m");
    VPC_CHECK(std::isfinite(o.terminal_tolerance) && o.terminal_tolerance >= 0, w,
              "terminal_tolerance = " + detail::to_text(o.terminal_tolerance) +
                  "; expected a finite value >= 0");
    VPC_CHECK(
        std::isfinite(o.input_weight) && o.input_weight >= 0, w,
        "input_weight = " + detail::to_text(o.input_weight) + "; expected a finite value >= 0");
    VPC_CHECK(std::isfinite(o.input_rate_weight) && o.input_rate_weight >= 0, w,
              "input_rate_weight = " + detail::to_text(o.input_rate_weight) +
                  "; expected a finite value >= 0");
    VPC_CHECK(std::isfinite(o.link_radius) && o.link_radius >= 0, w,
              "link_radius = " + detail::to_text(o.link_radius) + "; expected a finite value >= 0");
    for (std::size_t a = 0; a < tasks.size(); ++a) {
      const ArmTask& t = tasks[a];
      const std::string arm = "arm " + std::to_string(a + 1) + ": ";
      VPC_CHECK(t.s_star.size() >= 2 && t.s_star.size() % 2 == 0, w,
                arm + "s_star has " + std::to_string(t.s_star.size()) +
                    " values; expected 2 per target point (X, Y), at least one point");
      VPC_CHECK_SIZE(w, (arm + "z_star (one depth per target point)").c_str(), t.s_star.size() / 2,
                     t.z_star.size());
      VPC_CHECK(t.s_star.allFinite(), w, arm + "s_star is not finite");
      if (o.image_bounds) {
        for (Index f = 0; f < t.s_star.size(); ++f) {
          VPC_CHECK(t.s_star(f) >= o.image_min(f % 2) && t.s_star(f) <= o.image_max(f % 2), w,
                    arm + "s_star[" + std::to_string(f) + "] = " + detail::to_text(t.s_star(f)) +
                        " is outside the image bounds [" + detail::to_text(o.image_min(f % 2)) +
                        ", " + detail::to_text(o.image_max(f % 2)) +
                        "]: the target can never be reached; move the target or widen the bounds");
        }
      }
      VPC_CHECK(t.z_star.allFinite() && (t.z_star.array() > 0).all(), w,
                arm + "z_star: expected finite depths > 0 m");
      VPC_CHECK(t.model.base_link() == tasks[0].model.base_link(), w,
                arm + "base link '" + t.model.base_link() + "' differs from arm 1's '" +
                    tasks[0].model.base_link() + "'; expected one common base frame F_b");
    }
  }

  void build_rows() {
    const Index np = options_.horizon;
    rows_.clear();
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      const ArmTask& t = slots_[a]->task;
      const Index ai = static_cast<Index>(a);
      if (options_.joint_limits) {
        for (Index j = 0; j < np; ++j) {
          for (Index i = 0; i < t.model.dof(); ++i) {
            if (t.model.is_continuous(i)) continue;
            rows_.push_back({RowKind::JointUpper, ai, j + 1, i, 1.0});
            rows_.push_back({RowKind::JointLower, ai, j + 1, i, 1.0});
          }
        }
      }
      if (options_.image_bounds) {
        const double range = (options_.image_max - options_.image_min).maxCoeff();
        for (Index j = 0; j < np; ++j) {
          for (Index f = 0; f < t.s_star.size(); ++f) {
            rows_.push_back({RowKind::ImageUpper, ai, j + 1, f, 2.0 / range});
            rows_.push_back({RowKind::ImageLower, ai, j + 1, f, 2.0 / range});
          }
        }
      }
    }
    const double dscale = options_.d_min > 0 ? 1.0 / options_.d_min : 1.0;
    for (Index j = 0; j < np; ++j) {
      for (Index p = 0; p < distances_->size(); ++p) {
        rows_.push_back({RowKind::Distance, -1, j + 1, p, dscale});
      }
    }
    if (options_.terminal) {
      const double tscale =
          options_.terminal_tolerance > 0 ? 1.0 / std::max(options_.terminal_tolerance, 1e-3) : 1.0;
      for (std::size_t a = 0; a < slots_.size(); ++a) {
        rows_.push_back({RowKind::Terminal, static_cast<Index>(a), np, 0, tscale});
      }
    }
    scale_.resize(static_cast<Index>(rows_.size()));
    for (std::size_t r = 0; r < rows_.size(); ++r) scale_(static_cast<Index>(r)) = rows_[r].scale;
    step_data_ptrs_.assign(slots_.size(), nullptr);
  }

  VpcOptions options_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::unique_ptr<DistanceSet> distances_;
  std::vector<RowInfo> rows_;
  std::vector<const ArmData<double>*> step_data_ptrs_;
  Index nx_ = 0, nq_ = 0;
  double t_ = 0.0;
  std::vector<double> lower_, upper_;
  // Cached evaluation at cached_x_.
  VecX cached_x_;
  bool cache_valid_ = false, grad_valid_ = false, predictions_ok_ = true, terminal_active_ = true;
  double cost_ = 0.0;
  VecX g_, c_, d_, scale_;
  MatX J_c_, J_d_q_;
  GradientMode gradient_mode_ = GradientMode::Analytic;
  VecX fd_x_, fd_g_, fd_c_;  // central-difference work space
  MatX fd_J_;
  Index fd_first_ = 0, fd_count_ = 0;  // the columns differentiated (every one by default)
  VecX arm_cost_;                      // each arm's share of cost_
};

}  // namespace vpc
