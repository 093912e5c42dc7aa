/// @file
/// @brief A late measurement brought forward to the step's time (internal): the features captured
/// at t_c, moved by the commands the controller applied since, through the image Jacobian L J.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <vpc/control/resolved_rate.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc::detail {

/// @brief One arm's last commands, each with the time and joints it started from, and the
/// forward prediction of a late measurement. Sized at construction: record() and advance()
/// allocate nothing. The model must outlive the object.
class CommandHistory {
 public:
  /// Commands kept: a capture may be at most this many periods old.
  static constexpr int kPeriods = 10;

  CommandHistory(const ArmModel<double>& model, Index points)
      : rate_(model, points),
        t_(kPeriods, 0.0),
        q_(kPeriods, VecX::Zero(model.dof())),
        dq_(kPeriods, VecX::Zero(model.dof())),
        q_at_(VecX::Zero(model.dof())),
        w_(VecX::Zero(2 * points)),
        ds_(VecX::Zero(2 * points)) {}

  /// Records the command dq applied from time t at joints q (the oldest one is dropped).
  void record(double t, const VecX& q, const VecX& dq) {
    head_ = (head_ + 1) % kPeriods;
    const std::size_t h = static_cast<std::size_t>(head_);
    t_[h] = t;
    q_[h] = q;
    dq_[h] = dq;
    size_ = std::min(size_ + 1, kPeriods);
  }
  /// Forgets every command.
  void clear() { size_ = 0; }
  /// @brief Records a zero command from time t of a step without a valid measurement, from the
  /// joints the last command reached (nothing if none is recorded).
  void record_stop(double t, double dt) {
    if (size_ == 0) return;
    const std::size_t last = static_cast<std::size_t>(head_);
    q_at_ = q_[last] + std::min(std::max(t - t_[last], 0.0), dt) * dq_[last];
    record(t, q_at_, dq_[last]);
    dq_[static_cast<std::size_t>(head_)].setZero();
  }

  /// @brief Moves the seen points of s (2N), captured at tc, to time t > tc: per recorded
  /// command over [tc, t), s += L(s, z) J(q(tau)) dq * (its share of the interval), the unseen
  /// points (mask, empty: none) linearised at `fill` and left as they are. False (s unchanged
  /// where it matters not) if the commands recorded do not cover [tc, t) or L J cannot be formed.
  bool advance(VecX& s,
               const std::vector<bool>& seen,
               const VecX& z,
               const VecX& fill,
               double tc,
               double t,
               double dt) {
    if (size_ == 0) return false;
    const int oldest = (head_ - size_ + 1 + kPeriods) % kPeriods;
    if (t_[static_cast<std::size_t>(oldest)] > tc + 1e-9 * dt) return false;
    if (t_[static_cast<std::size_t>(head_)] + 1.5 * dt < t) return false;  // a period missing
    const auto unseen = [&](Index p) {
      return !seen.empty() && !seen[static_cast<std::size_t>(p)];
    };
    w_ = s;
    for (Index p = 0; p < w_.size() / 2; ++p) {
      if (unseen(p)) w_.segment(2 * p, 2) = fill.segment(2 * p, 2);
    }
    try {
      for (int i = 0; i < size_; ++i) {
        const std::size_t j = static_cast<std::size_t>((oldest + i) % kPeriods);
        const double from = std::max(tc, t_[j]);
        const double to = std::min(t, t_[j] + dt);
        if (to <= from) continue;
        q_at_ = q_[j] + (from - t_[j]) * dq_[j];
        ds_.noalias() = rate_.linearize(q_at_, w_, z) * dq_[j];
        w_ += (to - from) * ds_;
      }
    } catch (const std::exception&) {
      return false;
    }
    if (!w_.allFinite()) return false;
    for (Index p = 0; p < w_.size() / 2; ++p) {
      if (!unseen(p)) s.segment(2 * p, 2) = w_.segment(2 * p, 2);
    }
    return true;
  }

 private:
  ResolvedRate rate_;
  std::vector<double> t_;
  std::vector<VecX> q_, dq_;
  VecX q_at_, w_, ds_;
  int head_ = kPeriods - 1;
  int size_ = 0;
};

}  // namespace vpc::detail
