/// @file
/// @brief The merge of vpc_campaign's shards (`--merge DIR...`, docs/campaigns.md): each
/// shard's campaign.json read back into its configuration and Summary (yaml-cpp reads the JSON),
/// the shards checked to be of one campaign (the same seed, durations, tolerances, target
/// motion, deadline and faults) over scenario ranges that do not overlap, and their summaries,
/// runs.csv and targets.csv joined in the order of their scenarios, so that the merge is the
/// campaign one process would have written, figure for figure (its step times and wall time
/// apart, which depend on the machine).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "campaign_report.hpp"
#include "campaign_run.hpp"
#include "campaign_summary.hpp"

namespace vpc::campaign {

/// A shard that cannot be read or merged; the message names the shard, the key and the problem.
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A campaign as read back from its campaign.json.
struct CampaignRecord {
  CampaignConfig config;  ///< seed, jobs, and the run options campaign.json records.
  Summary summary;
  double wall_time_s = 0.0;
};

/// @brief Reads a campaign.json document; `name` names it in the messages.
/// @throws MergeError naming the key that is missing or of the wrong kind.
CampaignRecord read_campaign_json(const std::string& text, const std::string& name);

/// A merged campaign: what its campaign.json, runs.csv and targets.csv are written from.
struct MergedCampaign {
  CampaignRecord record;  ///< wall_time_s: the shards', summed.
  std::string runs_csv;
  std::string targets_csv;
};

/// @brief Merges the campaigns in the folders `dirs` (each with campaign.json, runs.csv and
/// targets.csv), in the order of their scenarios.
/// @throws MergeError for a file that cannot be read, shards whose configurations differ (naming
/// both shards and the key) or whose scenarios overlap (naming both shards and the ranges).
MergedCampaign merge_campaigns(const std::vector<std::string>& dirs);

}  // namespace vpc::campaign
