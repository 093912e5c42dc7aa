/// @file
/// @brief The `clearances` list of a scenario (internal to the scenario reader): per-pair
/// clearances and exclusions, mapped to vpc::PairRule with the arms by index.
#pragma once

#include <vector>

#include <yaml-cpp/yaml.h>

#include <vpc/constraints/pair_rules.hpp>

#include "scenario_types.hpp"

namespace vpc::app::detail {

class Reader;

/// @brief Reads the top-level `clearances` of `top` (if any) against the arms of `sc`: each
/// entry `{arm, link, with: {arm, link} | obstacle, d_min | exclude: true}` is one vpc::PairRule,
/// arm names mapped to their 0-based index. The link and obstacle names are checked later, by the
/// distance set (controller_size()).
/// @throws ScenarioError for an unknown key or arm name, both or neither of `with` and
///         `obstacle` or of `d_min` and `exclude`, a d_min < 0, or `exclude: false`.
std::vector<PairRule> read_clearances(const Reader& r, const YAML::Node& top, const Scenario& sc);

}  // namespace vpc::app::detail
