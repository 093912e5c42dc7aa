/// @file
/// @brief The figures of a campaign (Summary), built from its runs and mergeable: counts and sums
/// add, extremes take the extreme, the samples behind every percentile are kept (per target, and
/// the step times as a histogram), so that the summary of shards summed in the order of their
/// scenarios is the summary of one process, figure for figure.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "campaign_run.hpp"
#include "campaign_tally.hpp"
#include "ground_truth.hpp"

namespace vpc::campaign {

/// Half-open ranges [first, end) of scenario indices.
using ScenarioRanges = std::vector<std::pair<int, int>>;

/// The figures of a campaign.
struct Summary {
  ScenarioRanges scenarios;  ///< the scenarios summarised, ascending, adjacent ranges joined.
  int shards = 1;            ///< processes whose runs are summarised (1: one campaign).
  int runs = 0;
  int runs_ok = 0;  ///< completed without exception.
  int runs_succeeded = 0;
  long steps = 0;
  int targets = 0;
  int targets_reached = 0;
  int moving_targets = 0;
  int moving_reached = 0;
  std::vector<double> moving_rms_error;    ///< per swaying target: TargetOutcome::rms_error.
  std::vector<double> moving_final_error;  ///< per swaying target: TargetOutcome::final_error.
  app::GroundTruthRecord truth;            ///< every run's ground-truth violations and extremes.
  int runs_with_violations = 0;
  std::vector<double> time_to_converge;  ///< per reached target, in the order of the runs.
  StepTimes step_times;
  long deadline_overruns = 0;
  long deadline_overruns_cpu = 0;
  FaultTally faults;
  StatusCounts status_counts;
  SourceCounts source_counts;
  std::map<std::string, int> failure_causes;
  std::map<std::string, int> failure_status;  ///< dominant status of the targets not reached.
  std::map<std::string, int> errors;          ///< exceptions, by message.
  std::map<std::string, long> zero_reasons;   ///< zero-command steps, by controller message.
  long long sim_time_ns = 0;  ///< simulated time, each run's rounded to the nanosecond, summed
                              ///< (integers: the sum does not depend on the order).

  double sim_time() const { return 1e-9 * static_cast<double>(sim_time_ns); }
  double success_rate() const {
    return targets > 0 ? static_cast<double>(targets_reached) / targets : 0.0;
  }
  /// @brief Adds the summary of other scenarios, which come after these (the samples are
  /// appended, the first violation kept): the ranges must not overlap.
  Summary& operator+=(const Summary& o);
};

/// The figures of the runs of a campaign (the scenarios: the runs' indices).
Summary summarize(const std::vector<RunResult>& results);

/// The ranges `a` and `b` joined: sorted, adjacent ranges made one.
ScenarioRanges join_ranges(ScenarioRanges a, const ScenarioRanges& b);

/// Scenarios in the ranges.
int scenario_count(const ScenarioRanges& r);

/// "[0, 4), [8, 12)".
std::string ranges_text(const ScenarioRanges& r);

}  // namespace vpc::campaign
