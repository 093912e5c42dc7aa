/// @file
/// @brief The definitions of <vpc/problem/vpc_problem.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/problem/vpc_problem.hpp>

namespace vpc {

VPC_INLINE VpcProblem::VpcProblem(std::vector<ArmTask> tasks,
                                  std::vector<Obstacle> obstacles,
                                  const VpcOptions& options)
    : options_(options),
      blocking_((detail::validate(options), options.horizon), detail::free_inputs(options)) {
  detail::validate(tasks, options);
  Index x_off = 0, q_off = 0;
  for (ArmTask& t : tasks) {
    auto slot = std::make_unique<Slot>(std::move(t), options.horizon, blocking_.control_horizon());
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

VPC_INLINE const RowInfo& VpcProblem::row(Index r) const {
  VPC_CHECK(r >= 0 && r < rows(), "VpcProblem::row",
            "row " + std::to_string(r) + " out of range; expected 0 .. " +
                std::to_string(rows() - 1) + " (the problem has " + std::to_string(rows()) +
                " constraint rows)");
  return rows_[static_cast<std::size_t>(r)];
}

VPC_INLINE std::string VpcProblem::row_label(Index r) const {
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

VPC_INLINE void VpcProblem::set_state(const std::vector<VecX>& q,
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

VPC_INLINE void VpcProblem::set_target(Index a, const VecX& s_star, const VecX& z_star) {
  Slot& s = *slots_[checked_arm("VpcProblem::set_target", a)];
  VPC_CHECK_SIZE("VpcProblem::set_target", "s_star (the arm's target points, 2 per point)",
                 s.task.s_star.size(), s_star.size());
  detail::validate_target("VpcProblem::set_target", a, s_star, z_star, options_);
  s.task.s_star = s_star;
  s.task.z_star = z_star;
  s.predicted = false;
  invalidate();
}

VPC_INLINE void VpcProblem::set_feature_drift(Index a, const Eigen::Ref<const VecX>& d) {
  Slot& s = *slots_[checked_arm("VpcProblem::set_feature_drift", a)];
  VPC_CHECK_SIZE("VpcProblem::set_feature_drift", "d (2 per target point)", s.drift.size(),
                 d.size());
  VPC_CHECK_FINITE(d, "VpcProblem::set_feature_drift", "d", "a finite image velocity (1/s)");
  s.drift = d;
  s.moving = !d.isZero(0.0);
  s.predicted = false;
  invalidate();
}

VPC_INLINE void VpcProblem::set_limit_push(double w, double margin) {
  VPC_CHECK(std::isfinite(w) && w >= 0.0 && std::isfinite(margin) && margin >= 0.0,
            "VpcProblem::set_limit_push",
            "w = " + detail::to_text(w) + ", margin = " + detail::to_text(margin) +
                "; expected finite values >= 0 (w = 0: off)");
  limit_push_ = w;
  limit_margin_ = margin;
  invalidate();
}

VPC_INLINE void VpcProblem::set_image_weight(Index a, double w) {
  Slot& s = *slots_[checked_arm("VpcProblem::set_image_weight", a)];
  VPC_CHECK(std::isfinite(w) && w > 0.0, "VpcProblem::set_image_weight",
            "arm " + std::to_string(a) + ": w = " + detail::to_text(w) +
                "; expected a finite value > 0 (1: the paper's cost)");
  s.image_weight = w;
  invalidate();
}

VPC_INLINE void VpcProblem::set_obstacles(std::vector<Obstacle> obstacles) {
  std::vector<const ArmModel<double>*> models;
  for (const auto& s : slots_) models.push_back(&s->task.model);
  distances_ = std::make_unique<DistanceSet>(
      models, links_, std::move(obstacles), detail::distance_set_options(options_, self_disabled_));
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

VPC_INLINE bool VpcProblem::state_inside(double tol, std::string* why) {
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

VPC_INLINE const Evaluation& VpcProblem::evaluate(const Eigen::Ref<const VecX>& x,
                                                  bool with_gradients) {
  if (cache_valid_ && (!with_gradients || eval_.gradients) &&
      std::memcmp(x.data(), cached_x_.data(), sizeof(double) * static_cast<std::size_t>(nx_)) ==
          0) {
    return eval_;
  }
  evaluate_at(x, with_gradients);
  return eval_;
}

VPC_INLINE void VpcProblem::gauss_newton_hessian(const Eigen::Ref<const VecX>& x, MatX& H) {
  evaluate(x, true);
  H.setZero(nx_, nx_);
  for (const auto& sp : slots_) {
    const Index n = sp->task.model.dof() * blocking_.control_horizon();
    H.block(sp->x_offset, sp->x_offset, n, n).noalias() =
        2.0 * sp->image_weight * sp->jacobian().transpose() * sp->jacobian();
  }
  H.diagonal().array() += 2.0 * options_.input_weight;
  for (const auto& sp : slots_) {
    sp->add_rate_hessian(options_.input_rate_weight, blocking_.control_horizon(), H);
    if (limit_push_ > 0.0) sp->limit_push_hessian(push(), blocking_, H);
  }
}

VPC_INLINE Violation VpcProblem::max_violation(const Eigen::Ref<const VecX>& x,
                                               bool include_terminal) {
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

VPC_INLINE double VpcProblem::objective(const double* x, double* grad) {
  const Evaluation& e = evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
  if (grad != nullptr) Eigen::Map<VecX>(grad, nx_) = e.cost_gradient;
  return penalised(e.cost, e.valid);
}

VPC_INLINE double VpcProblem::arm_objective(Index a, const double* x, double* grad) {
  const Slot& s = slot("VpcProblem::arm_objective", a);
  const Evaluation& e = evaluate(Eigen::Map<const VecX>(x, nx_), grad != nullptr);
  const Index nb = arm_variables(a);
  if (grad != nullptr) Eigen::Map<VecX>(grad, nb) = e.cost_gradient.segment(s.x_offset, nb);
  return penalised(e.arm_cost(a), e.valid);
}

VPC_INLINE void VpcProblem::distances_at_state() {
  for (std::size_t a = 0; a < slots_.size(); ++a) {
    forward_kinematics(slots_[a]->task.model, slots_[a]->q0, slots_[a]->step_data);
    step_data_ptrs_[a] = &slots_[a]->step_data;
  }
  distances_->compute(step_data_ptrs_, t_, d_, &d_min_, J_d_q_);
  invalidate();  // d_ and the step data are work space of the evaluations
  if (options_.joint_noise_std > 0.0) {
    distance_margin_ = (detail::kNoiseSigmas * options_.joint_noise_std) * J_d_q_.rowwise().norm();
  }
  margins_current_ = true;
}

VPC_INLINE std::size_t VpcProblem::checked_arm(const char* where, Index a) const {
  VPC_CHECK(a >= 0 && a < arms(), where,
            "arm " + std::to_string(a) + " out of range; expected 0 .. " +
                std::to_string(arms() - 1) + " (the problem has " + std::to_string(arms()) +
                " arms)");
  return static_cast<std::size_t>(a);
}

VPC_INLINE void VpcProblem::predict(Slot& s,
                                    const Eigen::Ref<const VecX>& xa,
                                    bool with_gradients) {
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
  if (with_gradients && s.blocked) blocking_.compress_columns(s.predictor.jacobian(), n, s.J_free);
  s.predicted_x = xa;
  s.predicted = true;
  s.predicted_gradients = with_gradients;
}

VPC_INLINE void VpcProblem::evaluate_at(const Eigen::Ref<const VecX>& x, bool with_gradients) {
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
    const double w = s.image_weight;
    for (Index j = 0; j < np; ++j) {  // eq. (11)
      s.e = s.predictor.features().segment(j * m, m) - s.task.s_star;
      share += w * s.e.squaredNorm();
      if (with_gradients) {
        g.noalias() += (2.0 * w) * s.jacobian().middleRows(j * m, m).transpose() * s.e;
      }
    }
    share += options_.input_weight * xa.squaredNorm();
    if (with_gradients) g += 2.0 * options_.input_weight * xa;
    if (limit_push_ > 0.0) {
      share += s.limit_push(push(), blocking_, with_gradients ? g.data() : nullptr);
    }
    s.add_rate_term(xa, options_.input_rate_weight, nc, share, with_gradients ? g.data() : nullptr);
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

VPC_INLINE void VpcProblem::evaluate_rows(bool with_gradients) {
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
    distances_->compute(step_data_ptrs_, t_ + static_cast<double>(j + 1) * dt, d_, &d_min_, J_d_q_);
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

}  // namespace vpc
