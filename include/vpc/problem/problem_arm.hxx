/// @file
/// @brief The definitions of <vpc/problem/problem_arm.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/problem/problem_arm.hpp>

namespace vpc::detail {

VPC_INLINE Index ProblemArm::add_joint_limit_rows(const VpcOptions& o,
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

VPC_INLINE Index ProblemArm::add_image_rows(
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

VPC_INLINE void ProblemArm::set_terminal_row(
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

VPC_INLINE void ProblemArm::add_rate_term(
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

VPC_INLINE void ProblemArm::add_rate_hessian(double rho, Index nc, MatX& H) const {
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

VPC_INLINE double ProblemArm::limit_push(const LimitPush& p,
                                         const MoveBlocking& blocking,
                                         double* g) const {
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

VPC_INLINE void ProblemArm::limit_push_hessian(const LimitPush& p,
                                               const MoveBlocking& blocking,
                                               MatX& H) const {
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

VPC_INLINE double ProblemArm::push_depth(const LimitPush& p,
                                         Index i,
                                         double q,
                                         double* sign) const {
  if (task.model.is_continuous(i)) return 0.0;
  const double up = p.margin - (task.model.upper_limits()(i) - p.joint_margin - q);
  const double lo = p.margin - (q - task.model.lower_limits()(i) - p.joint_margin);
  *sign = up >= lo ? 1.0 : -1.0;
  return std::max({up, lo, 0.0});
}

}  // namespace vpc::detail
