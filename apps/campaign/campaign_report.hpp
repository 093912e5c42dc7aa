/// @file
/// @brief The reports of vpc_campaign: campaign.json (the figures of a Summary, and what a merge
/// needs to sum summaries exactly), runs.csv, targets.csv, and the scenario and step log of a
/// replayed run (--only).
#pragma once

#include <string>
#include <vector>

#include "campaign_generator.hpp"
#include "campaign_run.hpp"
#include "campaign_summary.hpp"
#include "ground_truth.hpp"

namespace vpc::campaign {

/// The key of a violation kind in campaign.json ("arm_distance", "obstacle_distance",
/// "joint_limit", "velocity_bound").
const char* violation_kind_key(app::ViolationKind k);

/// @brief campaign.json: the configuration of c (its scenarios: those of s), the figures of s,
/// and under `statistics` its samples, extremes and sums, numbers written exactly (a merge reads
/// them back, campaign_merge.hpp). wall_time_s: of the campaign (of every shard, summed, for a
/// merge).
std::string campaign_json(const Summary& s, const CampaignConfig& c, double wall_time_s);

/// The header line of runs.csv and of targets.csv.
std::string runs_csv_header();
std::string targets_csv_header();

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
