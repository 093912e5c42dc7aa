/// @file
/// @brief A late measurement brought forward to the step's time (internal): the features captured
/// at t_c, moved by the commands the controller applied since, through the image Jacobian L J.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/prediction/resolved_rate.hpp>

namespace vpc::detail {

/// Times within this fraction of a period of each other are one instant (rounding of t += dt).
inline constexpr double kSameInstantPeriods = 1e-9;
/// A step follows the last one when it comes one period after it, within this fraction of a
/// period.
inline constexpr double kNextStepPeriods = 0.5;
/// A gap of more than this many periods between two recorded commands means one is missing.
inline constexpr double kMissingPeriods = 1.5;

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
  void record(double t, const VecX& q, const VecX& dq);
  /// Forgets every command.
  void clear() { size_ = 0; }
  /// @brief Records a zero command from time t of a step without a valid measurement, from the
  /// joints the last command reached (nothing if none is recorded).
  void record_stop(double t, double dt);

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
               double dt);

 private:
  ResolvedRate rate_;
  std::vector<double> t_;
  std::vector<VecX> q_, dq_;
  VecX q_at_, w_, ds_;
  int head_ = kPeriods - 1;
  int size_ = 0;
};

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/perception/latency.hxx>
#endif
