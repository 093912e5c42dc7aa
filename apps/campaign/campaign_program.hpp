/// @file
/// @brief What vpc_campaign does once its command line is read: a campaign, the replay of one
/// run, or the merge of shards, with their files and their printed figures.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign_run.hpp"

namespace vpc::campaign {

/// What vpc_campaign is asked to do (apps/vpc_campaign.cpp reads it from the command line).
struct CampaignCommand {
  int first = 0;  ///< scenarios first .. first + n - 1 (--n N, or --seed-range A:B).
  int n = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out = "results/campaign";
  RunOptions run;  ///< --duration, --deadline, --target-motion, --faults, --set.
  int only = -1;   ///< >= 0: replay this run alone.
  bool quiet = false;
  std::string model;               ///< the robot's URDF file.
  std::vector<std::string> merge;  ///< --merge: the shards' folders.
};

/// @brief Runs what `command` asks for: the merge of its shards (`merge` not empty), the replay
/// of run `only` (>= 0), or the campaign of scenarios first .. first + n - 1. Writes
/// campaign.json, runs.csv and targets.csv (or run-I.json and run-I.csv) into `out`, and prints
/// the progress (unless `quiet`) and the figures.
/// @return vpc_campaign's exit code: 0 no ground-truth violation, 1 a run failed, 2 a bad model,
/// folder or shard, 3 a violation.
int run_command(const CampaignCommand& command);

}  // namespace vpc::campaign
