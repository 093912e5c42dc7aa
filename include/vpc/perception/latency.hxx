/// @file
/// @brief The definitions of <vpc/perception/latency.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/perception/latency.hpp>

namespace vpc::detail {

VPC_INLINE void CommandHistory::record(double t, const VecX& q, const VecX& dq) {
  head_ = (head_ + 1) % kPeriods;
  const std::size_t h = static_cast<std::size_t>(head_);
  t_[h] = t;
  q_[h] = q;
  dq_[h] = dq;
  size_ = std::min(size_ + 1, kPeriods);
}

VPC_INLINE void CommandHistory::record_stop(double t, double dt) {
  if (size_ == 0) return;
  const std::size_t last = static_cast<std::size_t>(head_);
  q_at_ = q_[last] + std::min(std::max(t - t_[last], 0.0), dt) * dq_[last];
  record(t, q_at_, dq_[last]);
  dq_[static_cast<std::size_t>(head_)].setZero();
}

VPC_INLINE bool CommandHistory::advance(VecX& s,
                                        const std::vector<bool>& seen,
                                        const VecX& z,
                                        const VecX& fill,
                                        double tc,
                                        double t,
                                        double dt) {
  if (size_ == 0) return false;
  const int oldest = (head_ - size_ + 1 + kPeriods) % kPeriods;
  if (t_[static_cast<std::size_t>(oldest)] > tc + kSameInstantPeriods * dt) return false;
  if (t_[static_cast<std::size_t>(head_)] + kMissingPeriods * dt < t) return false;
  const auto unseen = [&](Index p) { return !seen.empty() && !seen[static_cast<std::size_t>(p)]; };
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

}  // namespace vpc::detail
