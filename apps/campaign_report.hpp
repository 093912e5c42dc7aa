/// @file
/// @brief The reports of vpc_campaign: the campaign's figures (Summary), campaign.json, runs.csv,
/// targets.csv, and the scenario and step log of a replayed run (--only).
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "campaign_generator.hpp"
#include "campaign_run.hpp"
#include "ground_truth.hpp"

namespace vpc::campaign {

/// The figures of a campaign.
struct Summary {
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
  std::vector<double> time_to_converge;
  std::vector<double> step_ms;
  StatusCounts status_counts;
  SourceCounts source_counts;
  std::map<std::string, int> failure_causes;
  std::map<std::string, int> failure_status;  ///< dominant status of the targets not reached.
  std::map<std::string, int> errors;          ///< exceptions, by message.
  std::map<std::string, long> zero_reasons;   ///< zero-command steps, by controller message.
  double sim_time = 0.0;

  double success_rate() const {
    return targets > 0 ? static_cast<double>(targets_reached) / targets : 0.0;
  }
};

/// The figures of the runs of a campaign.
Summary summarize(const std::vector<RunResult>& results);

/// campaign.json.
std::string campaign_json(const Summary& s, const CampaignConfig& c, double wall_time_s);

/// runs.csv: one line per run.
std::string runs_csv(const std::vector<RunResult>& results);

/// targets.csv: one line per target of every run.
std::string targets_csv(const std::vector<RunResult>& results);

/// The step log of a replayed run: the header, then one line per step.
std::string log_csv_header();
std::string log_csv_line(const StepLog& l);

/// A scenario as JSON (what --only prints).
std::string scenario_json(const Scenario& sc);

}  // namespace vpc::campaign
