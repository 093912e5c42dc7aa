/// @file
/// @brief The additive figures of vpc_campaign's runs that the summaries merge exactly: the step
/// times as a sparse histogram at 1 us resolution (its percentiles are those of the campaign, so
/// that a merge of shards gives the figures of one process), and the counts of the faults
/// injected and of what the controller did with them.
#pragma once

#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <map>

#include <vpc/simulation/fault_injection.hpp>
#include <vpc/solver/step_result.hpp>

namespace vpc::campaign {

/// @brief Wall times of controller steps: how many steps took each whole number of
/// microseconds (rounded to the nearest). Adds up over runs and shards (operator+=).
struct StepTimes {
  std::map<long long, long> us;  ///< microseconds -> steps.

  /// Adds one step of `seconds` of wall time.
  void add(double seconds) { ++us[std::llround(seconds * 1e6)]; }
  /// Steps counted.
  long count() const {
    long n = 0;
    for (const auto& bin : us) n += bin.second;
    return n;
  }
  /// @brief Percentile p in [0, 1] in milliseconds: app::percentile() of the sample in which each
  /// step is its bin's time (the same interpolation between order statistics); NaN if empty.
  double percentile_ms(double p) const {
    const long n = count();
    if (n == 0) return std::numeric_limits<double>::quiet_NaN();
    const double pos = p * static_cast<double>(n - 1);
    const long lo = static_cast<long>(std::floor(pos));
    const long hi = lo + 1 < n ? lo + 1 : n - 1;
    const double v_lo = 1e-3 * static_cast<double>(at(lo));
    const double v_hi = 1e-3 * static_cast<double>(at(hi));
    return v_lo + (pos - static_cast<double>(lo)) * (v_hi - v_lo);
  }
  StepTimes& operator+=(const StepTimes& o) {
    for (const auto& [t, n] : o.us) us[t] += n;
    return *this;
  }

 private:
  /// The microseconds of the k-th smallest step (0-based, k < count()).
  long long at(long k) const {
    for (const auto& [t, n] : us) {
      if (k < n) return t;
      k -= n;
    }
    return us.empty() ? 0 : std::prev(us.end())->first;
  }
};

/// What the faults did in a run (or several): those injected, and what the controller's steps
/// report about them. Adds up (operator+=).
struct FaultTally {
  FaultCounts injected;          ///< by the FaultInjector of each segment of the run.
  long steps_on_prediction = 0;  ///< steps with a point taken from the prediction.
  long predicted_points = 0;     ///< points taken from the prediction, summed over the steps.
  long outliers_rejected = 0;    ///< seen points beyond the outlier gate, summed.
  long held_arms = 0;            ///< arms held for a lost target, summed over the steps.
  long target_lost_steps = 0;    ///< steps with StepStatus::TargetLost.

  /// Counts one controller step.
  void add(const StepResult& step) {
    steps_on_prediction += step.on_prediction() ? 1 : 0;
    predicted_points += step.predicted_points;
    outliers_rejected += step.outliers;
    held_arms += step.held_arms;
    target_lost_steps += step.status == StepStatus::TargetLost ? 1 : 0;
  }
  FaultTally& operator+=(const FaultTally& o) {
    injected += o.injected;
    steps_on_prediction += o.steps_on_prediction;
    predicted_points += o.predicted_points;
    outliers_rejected += o.outliers_rejected;
    held_arms += o.held_arms;
    target_lost_steps += o.target_lost_steps;
    return *this;
  }
  bool operator==(const FaultTally& o) const {
    return injected == o.injected && steps_on_prediction == o.steps_on_prediction &&
           predicted_points == o.predicted_points && outliers_rejected == o.outliers_rejected &&
           held_arms == o.held_arms && target_lost_steps == o.target_lost_steps;
  }
};

}  // namespace vpc::campaign
