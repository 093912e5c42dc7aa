/// @file
/// @brief The definitions of <vpc/perception/vision_faults.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/perception/vision_faults.hpp>

namespace vpc::detail {

VPC_INLINE Sight VisionFaults::fill(std::size_t k,
                                    const ArmMeasurement& m,
                                    const VecX& measured,
                                    const VecX* predicted,
                                    const std::optional<double>& gate,
                                    int reacquire,
                                    int max_lost,
                                    VecX& s,
                                    int& predicted_points,
                                    int& outliers) {
  const Index n = measured.size() / 2;
  std::vector<int>& gated = gated_[k];
  if (gated.size() != static_cast<std::size_t>(n)) gated.assign(static_cast<std::size_t>(n), 0);
  s = measured;
  int unseen = 0;
  for (Index i = 0; i < n; ++i) {
    bool use = point_seen(m, i);
    int& run = gated[static_cast<std::size_t>(i)];
    if (use && predicted != nullptr && gate) {
      const double dx = measured(2 * i) - (*predicted)(2 * i);
      const double dy = measured(2 * i + 1) - (*predicted)(2 * i + 1);
      if (std::hypot(dx, dy) > *gate && run < reacquire) {
        use = false;
        ++outliers;
        ++run;
      } else {
        run = 0;
      }
    } else if (use) {
      run = 0;
    }
    if (use) continue;
    ++unseen;
    if (predicted != nullptr) s.segment(2 * i, 2) = predicted->segment(2 * i, 2);
  }
  lost_[k] = unseen == n ? lost_[k] + 1 : 0;
  reason_[k] = HoldReason::None;
  if (unseen == 0) return Sight::Measured;
  if (predicted == nullptr) {
    reason_[k] = HoldReason::NoPrediction;
  } else if (lost_[k] > max_lost) {
    reason_[k] = HoldReason::Lost;
  }
  if (reason_[k] != HoldReason::None) return Sight::Held;
  predicted_points += unseen;
  return Sight::Predicted;
}

VPC_INLINE void VisionFaults::report(int max_lost, StepResult& res) const {
  std::string why = "[vpc] VpcController::step: ";
  for (std::size_t k = 0; k < reason_.size(); ++k) {
    if (!held(k)) continue;
    why += "arm " + std::to_string(k + 1) + " holds: ";
    why += reason_[k] == HoldReason::Lost
               ? "no usable point for " + std::to_string(lost_[k]) +
                     " periods (more than ControllerOptions::max_lost_periods = " +
                     std::to_string(max_lost) + "); "
               : std::string(
                     "a point unseen and no prediction of it (first step, new target "
                     "or after a step that stopped); ");
  }
  why += std::string("the other arms: ") + to_string(res.status);
  if (!res.message.empty()) why += " (" + res.message + ")";
  res.message = std::move(why);
  res.status = StepStatus::TargetLost;
}

}  // namespace vpc::detail
