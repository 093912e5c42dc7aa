/// @file
/// @brief resolve(): a parsed (and overridden) YAML tree to a checked Scenario (internal to the
/// scenario reader).
#pragma once

#include <yaml-cpp/yaml.h>

#include "scenario_types.hpp"

namespace vpc::app::detail {

class Reader;

/// @brief Resolves the tree `top` into `sc` (which holds the source file and the overrides):
/// the top-level keys, the model file, the option sections, the arms, their joint vectors and
/// targets, the obstacles, and the size of the controller.
/// @throws ScenarioError for every problem.
Scenario resolve(const Reader& r, const YAML::Node& top, Scenario sc);

}  // namespace vpc::app::detail
