/// @file
/// @brief The fault keys of vpc_campaign (docs/campaigns.md): the `--faults` preset, the
/// overrides `--set faults.<key>=<value>`, and the same keys in campaign.json, where a merge
/// compares them. One table: a key added here is read, written and compared everywhere.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "campaign_run.hpp"

namespace vpc::campaign {

/// The fault keys, in the order campaign.json writes them: the FaultOptions fields,
/// `outlier_gate` (ControllerOptions::outlier_gate, normalised units; 0: no gate) and
/// `planned_joint_noise_std` (VpcOptions::joint_noise_std, the noise the controller plans for).
const std::vector<std::string>& fault_keys();

/// "occlusion_rate, occlusion_max_periods, ..." for messages.
std::string fault_key_list();

/// @brief The `--faults` preset: occlusions, losses, outliers, late frames and joint noise on, at
/// rates at which a campaign meets plenty of each, and the controller's outlier gate.
void apply_fault_preset(RunOptions& ro);

/// @brief After the preset and the overrides: the controller plans for the injected joint noise
/// (VpcOptions::joint_noise_std = faults joint_noise_std), unless `keys_set` (the keys given with
/// --set) holds planned_joint_noise_std. The result does not depend on the order of the keys.
void plan_for_joint_noise(RunOptions& ro, const std::vector<std::string>& keys_set);

/// @brief Sets fault key `key` of ro to `value` (a number; an integer for the *_periods keys).
/// @return "" on success, or why not (an unknown key naming the keys, or a value that is not a
/// number of the right kind). The values are validated together by check_faults().
std::string set_fault_key(RunOptions& ro, const std::string& key, const std::string& value);

/// The value of every fault key of ro (outlier_gate 0 when there is no gate).
std::vector<std::pair<std::string, double>> fault_values(const RunOptions& ro);

/// @brief "" if the fault options of ro are valid, else the message of the first bad one
/// (FaultOptions and ControllerOptions::outlier_gate, named as their key).
std::string check_faults(const RunOptions& ro);

}  // namespace vpc::campaign
